// DDT (paper eq. 10) and yaw drift on synthetic trajectories with known drift.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "legato/eval/ddt.hpp"

namespace legato::eval {
namespace {

// 120 s at 100 Hz along a heading `yaw0`, 0.4 m/s, with the estimate drifting by `drift_world`
// metres per metre travelled and its yaw by `yaw_rate_error` rad/s.
void make(double yaw0, const Vec3& drift_world, double yaw_rate_error, std::vector<PosePoint>& est,
          std::vector<PosePoint>& truth) {
  const Quat q0(Eigen::AngleAxisd(yaw0, Vec3::UnitZ()));
  for (int k = 0; k <= 12000; ++k) {
    const double t = 0.01 * k;
    PosePoint p;
    p.time_ns = static_cast<TimeNs>(k) * 10'000'000;
    p.position = q0 * Vec3(0.4 * t, 0.0, 0.6);
    p.orientation = q0;
    truth.push_back(p);
    p.position += drift_world * (0.4 * t);
    p.orientation = q0 * Quat(Eigen::AngleAxisd(yaw_rate_error * t, Vec3::UnitZ()));
    est.push_back(p);
  }
}

TEST(Ddt, ConstantOneCmPerMetreInZ) {
  std::vector<PosePoint> est, truth;
  make(0.3, Vec3(0, 0, 0.01), 0.0, est, truth);
  const DdtResult r = drift_per_distance_traveled(est, truth);
  EXPECT_GT(r.windows, 1000);
  EXPECT_NEAR(r.xyz, 1.00, 0.01);
  EXPECT_NEAR(r.z, 1.00, 0.01);
  EXPECT_NEAR(r.xy, 0.0, 1e-9);
  EXPECT_NEAR(r.yaw_drift_deg_per_s, 0.0, 1e-9);
}

TEST(Ddt, DriftIsBodyRelative) {
  // Heading +90 deg: the base faces world +y, so its left (+y) is world -x.
  std::vector<PosePoint> est, truth;
  make(M_PI / 2, Vec3(-0.02, 0, 0), 0.0, est, truth);
  const DdtResult r = drift_per_distance_traveled(est, truth);
  EXPECT_NEAR(r.y, 2.00, 0.01);
  EXPECT_NEAR(r.x, 0.00, 1e-6);
  EXPECT_NEAR(r.xyz, 2.00, 0.01);
}

TEST(Ddt, KnownYawRateErrorGivesItsDrift) {
  std::vector<PosePoint> est, truth;
  const double rate = 0.02 * M_PI / 180.0;  // 0.02 deg/s
  make(0.0, Vec3::Zero(), rate, est, truth);
  const DdtResult r = drift_per_distance_traveled(est, truth);
  EXPECT_NEAR(r.yaw_drift_deg_per_s, 0.02, 1e-6);
}

TEST(Ddt, StandingStillWindowsAreLeftOut) {
  std::vector<PosePoint> est(2000), truth(2000);
  for (int k = 0; k < 2000; ++k)
    est[k].time_ns = truth[k].time_ns = static_cast<TimeNs>(k) * 10'000'000;
  EXPECT_EQ(drift_per_distance_traveled(est, truth).windows, 0);
  std::vector<PosePoint> shorter(10);
  EXPECT_THROW(drift_per_distance_traveled(est, shorter), std::invalid_argument);
}

TEST(Ddt, TumExportRoundTrips) {
  std::vector<PosePoint> est, truth;
  make(0.3, Vec3::Zero(), 0.0, est, truth);
  const std::string path = ::testing::TempDir() + "legato_tum_test.txt";
  write_tum(truth, path);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "# timestamp tx ty tz qx qy qz qw");
  double t, x, y, z, qx, qy, qz, qw;
  in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
  EXPECT_NEAR(t, 0.0, 1e-12);
  EXPECT_NEAR(z, 0.6, 1e-6);
  EXPECT_NEAR(qz, std::sin(0.15), 1e-9);
  EXPECT_NEAR(qw, std::cos(0.15), 1e-9);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace legato::eval
