// LidarDatasetReader on what `legato-sim record` writes (hil_tests/sim/dataset_writer.cpp): the
// geometry of the simulator's Hokuyo, every line in order, and the lines making a cloud in the
// accumulator. Guards the format both sides follow (docs/dataset.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "legato/aicp/lidar_dataset.hpp"
#include "legato/aicp/scan_accumulator.hpp"
#include "legato/config/load_config.hpp"
#include "legato/sim/dataset_writer.hpp"
#include "legato/sim/spinning_lidar.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato::aicp {
namespace {

TEST(LidarDatasetSim, ReadsWhatTheSimulatorRecords) {
  const config::LegatoConfig cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  sim::Scenario sc;
  ASSERT_TRUE(sim::make_scenario("exp1", sim::standing_height(cfg.robot, cfg.nominal_q), 0.0, sc));
  sim::DatasetOptions o;
  o.duration_s = 4.0;
  o.seed = 5;
  o.camera = false;
  const std::string dir = ::testing::TempDir() + "legato_lidar_sim";
  std::filesystem::remove_all(dir);
  const sim::DatasetSummary s = sim::record_dataset(cfg.robot, cfg.nominal_q, sc, o, dir);
  ASSERT_EQ(s.lidar_scans, 160);

  std::string error;
  auto reader = LidarDatasetReader::open(dir, error);
  ASSERT_TRUE(reader) << error;
  const sim::SpinningLidarSpec spec;
  const LidarDatasetInfo& info = reader->info();
  EXPECT_EQ(info.geometry.beams, spec.beams);
  EXPECT_NEAR(info.geometry.fov_rad, spec.fov_rad, 1e-9);
  EXPECT_NEAR((info.geometry.t_base_spindle - spec.t_base_spindle).norm(), 0.0, 1e-4);
  EXPECT_DOUBLE_EQ(info.scan_rate_hz, spec.scan_rate_hz);
  EXPECT_NEAR(info.spindle_rpm, sc.lidar_rpm, 0.05);
  EXPECT_EQ(info.lines, 160U);

  // The lines through the accumulator, placed at the origin: half a revolution at the scenario's
  // RPM completes a cloud with the beams in the range window.
  AicpParams params;
  ScanAccumulator acc(info.geometry, params);
  const PoseLookup at_origin = [](std::int64_t, Mat3& R, Vec3& p) {
    R = Mat3::Identity();
    p = Vec3::Zero();
    return true;
  };
  LineScan line;
  std::int64_t previous = 0;
  int clouds = 0;
  std::size_t finite = 0;
  while (reader->next(line, error) == LidarRead::kLine) {
    if (previous != 0) {
      EXPECT_EQ(line.start_ns - previous, 25'000'000);  // 40 Hz
    }
    previous = line.start_ns;
    for (float r : line.ranges) finite += std::isfinite(r) && r > 0.0F ? 1 : 0;
    std::string why;
    const LineResult res = acc.add(line, at_origin, why);
    ASSERT_TRUE(res == LineResult::kAdded || res == LineResult::kCompleted) << why;
    if (res == LineResult::kCompleted) {
      ++clouds;
      EXPECT_GT(acc.take().points->size(), 10000U);
    }
  }
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_EQ(reader->lines_read(), 160U);
  EXPECT_EQ(clouds, 1);  // 3 s of 4 at 10 RPM
  EXPECT_GT(finite, 160U * 500U);
  EXPECT_EQ(acc.counters().lines_refused, 0U);
}

}  // namespace
}  // namespace legato::aicp
