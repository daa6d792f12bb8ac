// Eq. 11 pose errors, ATE and RPE on synthetic trajectories with known errors.
#include <gtest/gtest.h>

#include <cmath>

#include "legato/eval/trajectory_errors.hpp"

namespace legato::eval {
namespace {

Quat yaw_quat(double a) { return Quat(Eigen::AngleAxisd(a, Vec3::UnitZ())); }

// A 60 s circle of radius 3 m at 100 Hz, heading tangent to it.
std::vector<PosePoint> circle() {
  std::vector<PosePoint> v;
  for (int k = 0; k <= 6000; ++k) {
    const double t = 0.01 * k, a = 0.1 * t;
    PosePoint p;
    p.time_ns = static_cast<TimeNs>(k) * 10'000'000;
    p.position = Vec3(3 * std::cos(a), 3 * std::sin(a), 0.6);
    p.orientation = yaw_quat(a + M_PI / 2);
    v.push_back(p);
  }
  return v;
}

TEST(PoseErrorEq11, TranslationAndGeodesicAngle) {
  PosePoint c, e;
  c.position = Vec3(1, 2, 3);
  c.orientation = yaw_quat(0.3);
  e = c;
  e.position += Vec3(0.03, -0.04, 0.0);  // 5 cm
  PoseError err = pose_error_eq11(e, c);
  EXPECT_NEAR(err.translation_m, 0.05, 1e-12);
  EXPECT_NEAR(err.rotation_deg, 0.0, 1e-6);
  // A rotation error of 2 deg about an oblique axis, 20 m from the origin: the rotation error
  // is 2 deg and the position error stays the position's, not the lever arm of the origin.
  c.position = Vec3(20.0, -3.0, 0.6);
  e = c;
  const Quat dq(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Vec3(1, 1, 0).normalized()));
  e.orientation = dq * c.orientation;
  e.position += Vec3(0.0, 0.0, 0.03);
  err = pose_error_eq11(e, c);
  EXPECT_NEAR(err.rotation_deg, 2.0, 1e-9);
  EXPECT_NEAR(err.translation_m, 0.03, 1e-12);
}

TEST(PoseErrorEq11, OneEvaluationPerSweep) {
  const auto truth = circle();
  auto est = truth;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].position.z() += 0.001 * 0.01 * i;  // 1 mm/s
  const PoseErrorSummary s =
      pose_errors_eq11(est, truth, 4.0, Eq11Frame::kTruthWorld);  // 7.5 RPM: a sweep every 4 s
  EXPECT_EQ(s.count, 15);
  EXPECT_NEAR(s.translation_final_m, 0.060, 1e-9);
  EXPECT_NEAR(s.translation_max_m, 0.060, 1e-9);
  EXPECT_NEAR(s.translation_median_m, 0.032, 1e-9);  // the 8th of 4, 8, ..., 60 mm
}

TEST(PoseErrorEq11, TheFirstSweepFixesTheMapFrame) {
  // The estimate's world is the truth's turned by 1 deg about a horizontal axis and moved, and
  // its position drifts up by 1 mm/s. In the truth's world eq. 11 counts the tilt at every
  // sweep; in the first sweep's frame only the drift since that sweep (4 s) remains.
  const auto truth = circle();
  const Quat tilt(Eigen::AngleAxisd(M_PI / 180.0, Vec3(1, 1, 0).normalized()));
  const Vec3 moved(0.5, -0.2, 0.1);
  auto est = truth;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Vec3 drifted = truth[i].position + Vec3(0.0, 0.0, 0.001 * 0.01 * static_cast<double>(i));
    est[i].position = tilt * drifted + moved;
    est[i].orientation = tilt * truth[i].orientation;
  }
  const PoseErrorSummary world = pose_errors_eq11(est, truth, 4.0, Eq11Frame::kTruthWorld);
  EXPECT_EQ(world.count, 15);
  EXPECT_NEAR(world.rotation_median_deg, 1.0, 1e-6);
  EXPECT_GT(world.translation_median_m, 0.5);
  const PoseErrorSummary map = pose_errors_eq11(est, truth, 4.0, Eq11Frame::kFirstSweep);
  EXPECT_EQ(map.count, 14);  // 8, 12, ..., 60 s: the first sweep is the anchor
  EXPECT_NEAR(map.times_s.front(), 8.0, 1e-9);
  EXPECT_NEAR(map.rotation_max_deg, 0.0, 1e-6);
  EXPECT_NEAR(map.translation_final_m, 0.056, 1e-9);   // 56 s of drift since the anchor
  EXPECT_NEAR(map.translation_median_m, 0.030, 1e-9);  // between 28 and 32 mm
}

TEST(Ate, RigidOffsetIsAlignedAway) {
  const auto truth = circle();
  auto est = truth;
  const Quat q = yaw_quat(0.2);
  for (auto& p : est) p.position = q * p.position + Vec3(1.0, -2.0, 0.3);
  const AbsoluteTrajectoryError a = absolute_trajectory_error(est, truth);
  EXPECT_LT(a.rmse_m, 1e-9);
  // A 2 cm vertical sine is not a rigid motion: it stays (RMSE of a sine = amplitude / sqrt 2).
  est = truth;
  for (std::size_t i = 0; i < est.size(); ++i)
    est[i].position.z() += 0.02 * std::sin(0.1 * 0.01 * static_cast<double>(i) * 4.0);
  EXPECT_NEAR(absolute_trajectory_error(est, truth).rmse_m, 0.02 / std::sqrt(2.0), 1e-3);
}

TEST(Rpe, ConstantVelocityErrorGivesItsStep) {
  const auto truth = circle();
  auto est = truth;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].position.z() += 0.01 * 0.01 * i;  // 1 cm/s
  const RelativePoseError r = relative_pose_error(est, truth, 1.0);
  EXPECT_GT(r.pairs, 5000);
  EXPECT_NEAR(r.translation_rmse_m, 0.01, 1e-9);
  EXPECT_NEAR(r.rotation_rmse_deg, 0.0, 1e-6);
  // A yaw rate error of 0.1 deg/s gives 0.1 deg per 1 s step.
  est = truth;
  for (std::size_t i = 0; i < est.size(); ++i)
    est[i].orientation = est[i].orientation * yaw_quat(0.1 * M_PI / 180.0 * 0.01 * i);
  EXPECT_NEAR(relative_pose_error(est, truth, 1.0).rotation_rmse_deg, 0.1, 1e-6);
}

}  // namespace
}  // namespace legato::eval
