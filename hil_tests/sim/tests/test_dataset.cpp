// The dataset format of docs/dataset.md: every stream written with its rows, and the same seed
// giving the same bytes (a different seed different ones).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "legato/config/load_config.hpp"
#include "legato/sim/dataset_writer.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato::sim {
namespace {

namespace fs = std::filesystem;

const config::LegatoConfig& hyq() {
  static const config::LegatoConfig cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  return cfg;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

long count_lines(const fs::path& p) {
  const std::string s = read_all(p);
  return static_cast<long>(std::count(s.begin(), s.end(), '\n'));
}

DatasetSummary record(const std::string& dir, std::uint64_t seed) {
  Scenario sc;
  EXPECT_TRUE(make_scenario("log4", standing_height(hyq().robot, hyq().nominal_q), 0.0, sc));
  DatasetOptions o;
  o.duration_s = 2.0;
  o.seed = seed;
  o.imu = "mems";
  o.camera_width = 48;
  o.camera_height = 40;
  o.camera_rate_hz = 2.0;
  fs::remove_all(dir);
  return record_dataset(hyq().robot, hyq().nominal_q, sc, o, dir);
}

TEST(Dataset, WritesEveryStream) {
  const std::string dir = ::testing::TempDir() + "legato_dataset_a";
  const DatasetSummary s = record(dir, 11);
  EXPECT_EQ(s.imu_samples, 2000);
  EXPECT_EQ(s.camera_frames, 4);
  EXPECT_EQ(s.lidar_scans, 80);
  EXPECT_EQ(count_lines(dir + "/imu.csv"), 2001);
  EXPECT_EQ(count_lines(dir + "/joints.csv"), 2001);
  EXPECT_EQ(count_lines(dir + "/ground_truth.csv"), 2001);
  EXPECT_EQ(count_lines(dir + "/ground_truth.tum"), 201);
  EXPECT_EQ(count_lines(dir + "/camera/frames.csv"), 5);
  EXPECT_EQ(count_lines(dir + "/lidar/scans.csv"), 81);
  EXPECT_EQ(fs::file_size(dir + "/lidar/ranges.f32"), 80u * 1081u * 4u);
  // 12 joints x (q, qd, tau) + time.
  std::ifstream joints(dir + "/joints.csv");
  std::string header;
  std::getline(joints, header);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 36);
  EXPECT_EQ(header.substr(0, 18), "time_ns,LF_0_q,LF_");
  // PGM headers: 8-bit grey and 16-bit depth of the requested size.
  const std::string grey = read_all(dir + "/camera/grey/000000.pgm");
  const std::string depth = read_all(dir + "/camera/depth/000000.pgm");
  EXPECT_EQ(grey.substr(0, 13), "P5\n48 40\n255\n");
  EXPECT_EQ(grey.size(), 13u + 48u * 40u);
  EXPECT_EQ(depth.substr(0, 15), "P5\n48 40\n65535\n");
  EXPECT_EQ(depth.size(), 15u + 2u * 48u * 40u);
  // The frame index: capture + 125 ms = arrival.
  std::ifstream frames(dir + "/camera/frames.csv");
  std::getline(frames, header);
  long long index = 0, capture = 0, arrival = 0;
  char comma = 0;
  frames >> index >> comma >> capture >> comma >> arrival;
  EXPECT_EQ(arrival - capture, 125'000'000LL);
  const std::string meta = read_all(dir + "/dataset.yaml");
  EXPECT_NE(meta.find("scenario: log4"), std::string::npos);
  EXPECT_NE(meta.find("spindle_rpm: 10.0"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Dataset, SameSeedSameBytes) {
  const std::string a = ::testing::TempDir() + "legato_dataset_b";
  const std::string b = ::testing::TempDir() + "legato_dataset_c";
  const std::string c = ::testing::TempDir() + "legato_dataset_d";
  record(a, 5);
  record(b, 5);
  record(c, 6);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    EXPECT_EQ(read_all(entry.path()), read_all(fs::path(b) / rel)) << rel;
    ++files;
  }
  EXPECT_EQ(files, 8 + 2 * 4);  // yaml, 5 csv, tum, ranges + a grey and a depth per frame
  EXPECT_NE(read_all(fs::path(a) / "imu.csv"), read_all(fs::path(c) / "imu.csv"));
  EXPECT_NE(read_all(fs::path(a) / "lidar/ranges.f32"), read_all(fs::path(c) / "lidar/ranges.f32"));
  EXPECT_NE(read_all(fs::path(a) / "camera/grey/000003.pgm"),
            read_all(fs::path(c) / "camera/grey/000003.pgm"));
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(c);
}

}  // namespace
}  // namespace legato::sim
