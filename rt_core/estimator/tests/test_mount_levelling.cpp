// The IMU mount's roll and pitch levelled from the standing feet (mount_levelling.hpp): the
// plane of the stance feet, seen through the configured mounting, against gravity's up.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "legato/estimator/mount_levelling.hpp"
#include "support/scenario.hpp"

namespace legato {
namespace {

constexpr double kDeg = M_PI / 180.0;

InitParams levelling_on() {
  InitParams p;
  p.level_mount_from_feet = true;
  return p;
}

/// HyQ-like stance feet (base frame, 0.55 m below the base on a level floor) seen in the IMU
/// frame through a configured mounting of identity, an IMU at t_base_imu, all in contact.
std::array<FootObservation, kMaxLegs> feet_in_imu_frame(const Vec3& t_base_imu, int legs = 4) {
  const Vec3 feet_b[4] = {
      {0.37, 0.33, -0.55}, {0.37, -0.33, -0.55}, {-0.37, 0.33, -0.55}, {-0.37, -0.33, -0.55}};
  std::array<FootObservation, kMaxLegs> feet{};
  for (int l = 0; l < legs; ++l) {
    FootObservation& f = feet[static_cast<std::size_t>(l)];
    f.valid = true;
    f.contact.probability = 1.0;
    f.position = feet_b[l] - t_base_imu;
  }
  return feet;
}

/// The specific force at rest, in the frame of an IMU whose true mounting differs from the
/// configured identity by roll, pitch, yaw (base <- IMU), the base level.
Vec3 specific_force_at_rest(double roll, double pitch, double yaw) {
  const Mat3 R_base_imu_true = rpy_to_matrix(roll, pitch, yaw);
  return R_base_imu_true.transpose() * Vec3(0.0, 0.0, 9.81);
}

TEST(MountLevelling, TakesTheFeetPlaneOntoGravityWithoutTurningYaw) {
  const Vec3 t(0.1, 0.0, 0.05);
  const double roll = 0.23 * kDeg, pitch = 0.86 * kDeg, yaw = 0.23 * kDeg;
  const Vec3 f = specific_force_at_rest(roll, pitch, yaw);
  const MountLevelling m = level_mount_from_feet(feet_in_imu_frame(t), 4, f, levelling_on());
  ASSERT_EQ(m.outcome, MountLevellingOutcome::kApplied) << mount_levelling_name(m.outcome);
  EXPECT_EQ(m.feet, 4);
  // The tilt between the configured and the true mounting: acos of the z axes' dot product.
  const Mat3 R_true = rpy_to_matrix(roll, pitch, yaw);
  const double tilt = std::acos(R_true.col(2).dot(Vec3::UnitZ()));
  EXPECT_NEAR(m.angle_rad, tilt, 1e-9);
  EXPECT_NEAR(m.angle_rad / kDeg, 0.89, 0.01);
  // The levelled mounting R_base_imu = E^T (config identity) sees gravity along the base's z,
  // as the true one does...
  const Mat3 R_base_imu = m.correction.transpose();
  EXPECT_LT((R_base_imu * f.normalized() - Vec3::UnitZ()).norm(), 1e-9);
  // ... and turns about a horizontal axis only: no yaw of its own.
  const Eigen::AngleAxisd aa(m.correction);
  EXPECT_LT(std::abs(aa.axis().dot(f.normalized())), 1e-9);
  // A level mounting is left alone.
  const MountLevelling level =
      level_mount_from_feet(feet_in_imu_frame(t), 4, Vec3(0, 0, 9.81), levelling_on());
  EXPECT_EQ(level.outcome, MountLevellingOutcome::kApplied);
  EXPECT_LT(level.angle_rad, 1e-12);
}

TEST(MountLevelling, ThreeFeetAreEnoughAndLiftedFeetDoNotCount) {
  const Vec3 f = specific_force_at_rest(0.0, 1.0 * kDeg, 0.0);
  std::array<FootObservation, kMaxLegs> feet = feet_in_imu_frame(Vec3::Zero());
  feet[3].position.z() += 0.12;       // a foot in the air, off the floor's plane...
  feet[3].contact.probability = 0.1;  // ... and not in contact: left out
  const MountLevelling m = level_mount_from_feet(feet, 4, f, levelling_on());
  ASSERT_EQ(m.outcome, MountLevellingOutcome::kApplied);
  EXPECT_EQ(m.feet, 3);
  EXPECT_NEAR(m.angle_rad / kDeg, 1.0, 1e-9);
}

TEST(MountLevelling, TwoFlatSolesLevelABiped) {
  // Two soles span no plane of points, but each is the ground's plane: their mean normal (IMU
  // frame) against gravity's up gives the mount's roll and pitch, as three point feet do.
  const double roll = 1.5 * kDeg, pitch = -2.0 * kDeg;
  const Vec3 f = specific_force_at_rest(roll, pitch, 0.0);
  std::array<FootObservation, kMaxLegs> feet = feet_in_imu_frame(Vec3::Zero(), 2);
  for (int l = 0; l < 2; ++l) {
    feet[static_cast<std::size_t>(l)].flat = true;
    feet[static_cast<std::size_t>(l)].sole_normal = Vec3::UnitZ();  // level soles, base frame
  }
  const MountLevelling m = level_mount_from_feet(feet, 2, f, levelling_on());
  ASSERT_EQ(m.outcome, MountLevellingOutcome::kApplied);
  EXPECT_EQ(m.feet, 2);
  EXPECT_NEAR(m.angle_rad, std::hypot(roll, pitch), 1e-4);
  // The corrected mounting sees gravity along the base's z axis.
  EXPECT_LT((m.correction * Vec3::UnitZ() - f.normalized()).norm(), 1e-12);
  // Two point feet cannot level; one sole lifted leaves the other to do it.
  for (auto& foot : feet) foot.flat = false;
  EXPECT_EQ(level_mount_from_feet(feet, 2, f, levelling_on()).outcome,
            MountLevellingOutcome::kTooFewFeet);
  feet[0].flat = true;
  feet[1].contact.probability = 0.0;
  EXPECT_EQ(level_mount_from_feet(feet, 2, f, levelling_on()).outcome,
            MountLevellingOutcome::kApplied);
}

TEST(MountLevelling, RefusesWhatItCannotLevelAndSaysWhy) {
  const Vec3 level(0.0, 0.0, 9.81);
  std::array<FootObservation, kMaxLegs> two = feet_in_imu_frame(Vec3::Zero(), 2);
  MountLevelling m = level_mount_from_feet(two, 4, level, levelling_on());
  EXPECT_EQ(m.outcome, MountLevellingOutcome::kTooFewFeet);
  EXPECT_STREQ(mount_levelling_name(m.outcome),
               "too few feet in contact (three points or a flat sole)");

  std::array<FootObservation, kMaxLegs> line = feet_in_imu_frame(Vec3::Zero());
  for (FootObservation& f : line) f.position.y() = 0.0;  // all four along the body's axis
  m = level_mount_from_feet(line, 4, level, levelling_on());
  EXPECT_EQ(m.outcome, MountLevellingOutcome::kFeetInALine);

  // Standing on a 5 deg slope (or a mounting wrong by more than a residual): not applied.
  m = level_mount_from_feet(feet_in_imu_frame(Vec3::Zero()), 4,
                            specific_force_at_rest(0.0, 5.0 * kDeg, 0.0), levelling_on());
  EXPECT_EQ(m.outcome, MountLevellingOutcome::kTooLarge);
  EXPECT_NEAR(m.angle_rad / kDeg, 5.0, 1e-9);
  EXPECT_TRUE(m.correction.isIdentity());

  m = level_mount_from_feet(feet_in_imu_frame(Vec3::Zero()), 4,
                            specific_force_at_rest(0.0, 1.0 * kDeg, 0.0), InitParams{});
  EXPECT_EQ(m.outcome, MountLevellingOutcome::kOff);
  EXPECT_TRUE(m.correction.isIdentity());
}

/// The simulated HyQ with the IMU mount residual of sim::LegErrors (0.23, 0.86, 0.23 deg) and
/// its encoder and link errors (2 mm per link: the feet's plane is off by as much), standing 3 s
/// and trotting 0.5 m/s: the base tilt error after the start-up and the height drift at the end.
struct Walk {
  double tilt_after_init_deg, height_drift_m, distance_m;
  MountLevelling levelling;
};

Walk walk(bool level, std::uint64_t seed) {
  sim::SimulatorSpec s = test::hyq_walk(3.0, 0.5);
  s.imu = sim::fog_profile();
  s.seed = seed;
  const sim::LegErrors all;
  s.errors.imu_mount_rpy = all.imu_mount_rpy;
  s.errors.encoder_offset_sigma = all.encoder_offset_sigma;
  s.errors.link_length_sigma = all.link_length_sigma;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  EstimatorParams p = test::hyq().estimator;
  p.init.level_mount_from_feet = level;
  Estimator est(test::hyq().robot, p);
  Walk w{-1.0, 0.0, 0.0, {}};
  const test::RunErrors e = test::run_scenario(
      est, simulator, 16.0, 0.0, [&](const sim::SimSample& smp, const Estimator& x) {
        if (w.tilt_after_init_deg >= 0.0 || x.status() != EstimatorStatus::kRunning) return;
        const Vec3 err =
            quat_log(smp.truth.orientation.conjugate() * x.posterior_estimate().orientation);
        w.tilt_after_init_deg = std::hypot(err.x(), err.y()) / kDeg;
      });
  w.height_drift_m = e.position_drift.z();
  w.distance_m = e.distance;
  w.levelling = est.mount_levelling();
  return w;
}

TEST(MountLevelling, LevelsTheSimulatedRobotsBaseAndStopsMostOfTheHeightDrift) {
  // Three robots (seeds): each one's link errors tilt its feet's plane differently.
  double sum_off = 0.0, sum_on = 0.0;
  for (std::uint64_t seed : {21U, 22U, 23U}) {
    const Walk off = walk(false, seed), on = walk(true, seed);
    std::printf(
        "seed %d: configured mounting: tilt %.3f deg, height drift %.3f m in %.1f m; "
        "levelled by %.3f deg: tilt %.3f deg, height drift %.3f m\n",
        static_cast<int>(seed), off.tilt_after_init_deg, off.height_drift_m, off.distance_m,
        on.levelling.angle_rad / kDeg, on.tilt_after_init_deg, on.height_drift_m);
    SCOPED_TRACE(seed);
    EXPECT_EQ(off.levelling.outcome, MountLevellingOutcome::kOff);
    ASSERT_EQ(on.levelling.outcome, MountLevellingOutcome::kApplied);
    EXPECT_EQ(on.levelling.feet, 4);
    EXPECT_GT(off.tilt_after_init_deg, 0.8);  // the residual's 0.89 deg
    EXPECT_LT(on.tilt_after_init_deg, off.tilt_after_init_deg);
    EXPECT_GT(on.distance_m, 4.5);
    // Leg odometry through a base pitched by 0.86 deg sinks or climbs 1.5 cm per metre.
    EXPECT_GT(std::abs(off.height_drift_m), 0.01 * off.distance_m);
    EXPECT_LT(std::abs(on.height_drift_m), 0.4 * std::abs(off.height_drift_m));
    sum_off += off.tilt_after_init_deg;
    sum_on += on.tilt_after_init_deg;
  }
  EXPECT_LT(sum_on, 0.6 * sum_off);
}

}  // namespace
}  // namespace legato
