// Real data (label realdata): the EuRoC V1_01_easy ADIS16448 at 200 Hz, at rest at the start.
// Initialising from the first 4 s gives the gravity direction in the body frame within 1 degree of
// the ground truth (V1_01_easy.csv; the IMU frame is EuRoC's body frame).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "support/scenario.hpp"

namespace legato {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(LEGATO_SHARED_DIR) / "data/euroc_v1_01_micro";

std::vector<std::vector<double>> read_csv(const std::filesystem::path& file,
                                          std::vector<TimeNs>* times) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    times->push_back(std::stoll(cell));
    std::vector<double> r;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

TEST(EurocRealData, InitialTiltWithinOneDegree) {
  if (!std::filesystem::exists(kDir / "mav0/imu0/data.csv")) {
    GTEST_SKIP() << "real data not found at " << kDir << " (../shared/data absent): skipped";
  }
  std::vector<TimeNs> t_imu, t_gt;
  const auto imu = read_csv(kDir / "mav0/imu0/data.csv", &t_imu);
  const auto gt = read_csv(kDir / "V1_01_easy.csv", &t_gt);
  ASSERT_GT(imu.size(), 1000u);
  ASSERT_FALSE(gt.empty());

  // The estimator at the ADIS rate, initialising over 4 s; no legs (all stale).
  EstimatorParams p = test::hyq().estimator;
  p.nominal_dt_s = 0.005;
  p.init.stationary_duration_s = 4.0;
  // The MAV's frame vibrates the ADIS while it stands: per-sample std over the first 4 s is
  // 0.045 rad/s (gyro x) and 0.61 m/s^2 (accel y), above HyQ's defaults; the motion check is
  // widened for this platform as its config would be.
  p.init.max_gyro_std = 0.1;
  p.init.max_accel_std = 1.0;
  RobotModel model = test::hyq().robot;
  model.R_base_imu = Mat3::Identity();
  model.t_base_imu = Vec3::Zero();
  Estimator est(model, p);
  JointSample joints;
  for (auto& leg : joints.legs) leg.valid = false;
  std::size_t k = 0;
  for (; k < imu.size() && est.status() != EstimatorStatus::kRunning; ++k) {
    ImuSample s;
    s.time_ns = t_imu[k];
    s.angular_rate = Vec3(imu[k][0], imu[k][1], imu[k][2]);
    s.specific_force = Vec3(imu[k][3], imu[k][4], imu[k][5]);
    joints.time_ns = s.time_ns;
    est.tick(s, joints);
  }
  ASSERT_EQ(est.status(), EstimatorStatus::kRunning)
      << "init restarts " << est.counters().init_restarts << " after " << k << " samples";
  const double used_s = static_cast<double>(t_imu[k - 1] - t_imu[0]) * 1e-9;
  EXPECT_NEAR(used_s, 4.0, 0.01);

  // Ground truth at the start: q_WB (w, x, y, z), body to world.
  const Quat q_wb(gt[0][3], gt[0][4], gt[0][5], gt[0][6]);
  const Vec3 up_body_true = q_wb.conjugate() * Vec3::UnitZ();
  const Vec3 up_body_est = est.posterior().x.orientation.conjugate() * Vec3::UnitZ();
  const double tilt_deg =
      std::acos(std::clamp(up_body_true.dot(up_body_est), -1.0, 1.0)) * 180.0 / M_PI;
  std::printf("EuRoC V1_01: gravity direction error after 4 s of initialisation: %.3f deg\n",
              tilt_deg);
  EXPECT_LT(tilt_deg, 1.0);
  // The gyro bias found is the mean rate at rest (README: about (-0.0013, 0.0201, 0.0789) rad/s).
  EXPECT_NEAR(est.posterior().x.gyro_bias.z(), 0.0789, 0.003);
  EXPECT_EQ(est.counters().init_restarts, 0u);
}

}  // namespace
}  // namespace legato
