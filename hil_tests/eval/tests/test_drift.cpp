// The drift metric on synthetic trajectories with known drift.
#include <gtest/gtest.h>

#include "legato/eval/drift.hpp"

namespace legato::eval {
namespace {

TEST(Drift, ConstantOneCmPerMetre) {
  std::vector<TrajectoryPoint> est, truth;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.1 * k;  // 100 s at 0.5 m/s: 50 m
    TrajectoryPoint p;
    p.time_ns = static_cast<TimeNs>(t * 1e9);
    p.position = Vec3(0.5 * t, 0.0, 0.0);
    truth.push_back(p);
    p.position.z() += 0.01 * 0.5 * t;  // 1 cm of Z error per metre travelled
    p.yaw = 0.001 * t;                 // 0.001 rad/s of yaw drift
    est.push_back(p);
  }
  const DriftSummary d = drift_summary(est, truth);
  EXPECT_NEAR(d.distance_m, 50.0, 1e-9);
  EXPECT_NEAR(d.drift_cm_per_m, 1.0, 1e-9);
  EXPECT_NEAR(d.drift_axis_cm_per_m.z(), 1.0, 1e-9);
  EXPECT_NEAR(d.drift_axis_cm_per_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(d.yaw_drift_deg_per_s, 0.001 * 180.0 / M_PI, 1e-9);
}

TEST(Drift, MismatchedTrajectoriesAreRefused) {
  std::vector<TrajectoryPoint> a(3), b(2);
  EXPECT_THROW(drift_summary(a, b), std::invalid_argument);
}

}  // namespace
}  // namespace legato::eval
