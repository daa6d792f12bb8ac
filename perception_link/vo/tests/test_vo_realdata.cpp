// The VO on real stereo data (../shared/data, label realdata):
//   KITTI: 51 moving pairs (59.9 m, ~1.2 m per frame, car motion), depth by StereoSGBM, no state
//     stream (image rotation prior, constant velocity): end-point error against poses.txt.
//   EuRoC V1_01 start: 95 pairs of a rig at rest (2.2 mm of true motion), rectified from its
//     sensor.yaml calibration: the VO must not invent motion.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "legato/vo/frame_source.hpp"
#include "legato/vo/visual_odometry.hpp"

namespace legato::vo {
namespace {

const std::filesystem::path kData = std::filesystem::path(LEGATO_SHARED_DIR) / "data";

VoParams params_for(const SourceInfo& info) {
  VoParams p;
  p.depth_noise_k = info.depth_noise_k;
  p.max_feature_depth_m = info.max_depth_m;
  return p;
}

struct SequenceRun {
  std::vector<Eigen::Matrix4d> poses;  // camera in the VO's odometry frame, per frame
  std::vector<FrameReport> reports;
  VoCounters counters;
};

SequenceRun run_sequence(const std::string& dir, VoParams* override_params = nullptr) {
  std::string error;
  auto src = open_frame_source(dir, "", error);
  EXPECT_NE(src, nullptr) << error;
  SequenceRun r;
  if (!src) return r;
  const VoParams p = override_params ? *override_params : params_for(src->info());
  VisualOdometry vo(src->info().camera, src->info().mounting, p);
  SourceFrame f;
  for (;;) {
    const ReadResult res = src->next(f, error);
    if (res == ReadResult::kEnd) break;
    EXPECT_EQ(res, ReadResult::kFrame) << error;
    if (res != ReadResult::kFrame) continue;
    std::optional<VoMeasurement> m;
    r.reports.push_back(vo.process(f.capture_ns, f.grey, f.depth, nullptr, m));
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.block<3, 3>(0, 0) = vo.odometry_pose().R;
    T.block<3, 1>(0, 3) = vo.odometry_pose().t;
    r.poses.push_back(T);
  }
  r.counters = vo.counters();
  std::printf("%s: %llu frames, %llu key frames, %llu resets, %llu measurements\n", dir.c_str(),
              static_cast<unsigned long long>(r.counters.frames),
              static_cast<unsigned long long>(r.counters.keyframes),
              static_cast<unsigned long long>(r.counters.resets),
              static_cast<unsigned long long>(r.counters.measurements));
  return r;
}

TEST(VoRealData, KittiEndPointErrorWithinThreePercent) {
  const std::string dir = (kData / "kitti_stereo_seq1").string();
  if (!std::filesystem::exists(dir + "/poses.txt"))
    GTEST_SKIP() << "real data not found at " << dir << " (../shared/data absent): skipped";
  std::vector<Eigen::Matrix4d> truth;
  std::ifstream f(dir + "/poses.txt");
  for (std::string line; std::getline(f, line);) {
    std::istringstream s(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) s >> T(i / 4, i % 4);
    truth.push_back(T);
  }
  ASSERT_EQ(truth.size(), 51U);
  const SequenceRun r = run_sequence(dir);
  ASSERT_EQ(r.poses.size(), truth.size());
  for (std::size_t i = 1; i < r.reports.size(); ++i)
    EXPECT_EQ(r.reports[i].outcome, FrameOutcome::kTracked)
        << "frame " << i << ": " << outcome_name(r.reports[i].outcome);
  double path = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i)
    path += (truth[i].block<3, 1>(0, 3) - truth[i - 1].block<3, 1>(0, 3)).norm();
  const Eigen::Matrix4d err = truth.back().inverse() * r.poses.back();
  const double et = err.block<3, 1>(0, 3).norm();
  const double er =
      Eigen::AngleAxisd(Eigen::Matrix3d(err.block<3, 3>(0, 0))).angle() * 180.0 / M_PI;
  double inliers = 0.0;
  for (std::size_t i = 1; i < r.reports.size(); ++i) inliers += r.reports[i].inliers;
  std::printf(
      "KITTI: path %.2f m, end-point error %.3f m (%.2f %%), rotation %.3f deg, mean "
      "inliers %.0f\n",
      path, et, 100.0 * et / path, er, inliers / static_cast<double>(r.reports.size() - 1));
  EXPECT_LE(et, 0.03 * path);
  EXPECT_LE(er, 1.0);
}

TEST(VoRealData, EurocAtRestReportsNoMotion) {
  const std::string dir = (kData / "euroc_v1_01_micro").string();
  if (!std::filesystem::exists(dir + "/mav0/cam0/data.csv"))
    GTEST_SKIP() << "real data not found at " << dir << " (../shared/data absent): skipped";
  const SequenceRun r = run_sequence(dir);
  ASSERT_EQ(r.poses.size(), 95U);
  int tracked = 0;
  double max_motion = 0.0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    tracked += r.reports[i].outcome == FrameOutcome::kTracked ? 1 : 0;
    max_motion = std::max(max_motion, r.poses[i].block<3, 1>(0, 3).norm());
  }
  const double end = r.poses.back().block<3, 1>(0, 3).norm();
  std::printf(
      "EuRoC at rest: %d of %zu frames tracked, largest displacement %.4f m, at the end "
      "%.4f m\n",
      tracked, r.poses.size(), max_motion, end);
  EXPECT_GE(tracked, 90);
  EXPECT_LT(max_motion, 0.02);
}

}  // namespace
}  // namespace legato::vo
