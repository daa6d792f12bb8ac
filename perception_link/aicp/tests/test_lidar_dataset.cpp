// LidarDatasetReader on hand-written files of docs/dataset.md's lidar layout: the geometry and
// every line read back bit for bit, and broken files refused with the reason, never a crash; a
// live stream followed as it grows, half-written rows waited for, its end row and its stop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>
#include <vector>

#include "legato/aicp/lidar_dataset.hpp"

namespace legato::aicp {
namespace {

namespace fs = std::filesystem;

constexpr int kBeams = 5;

void write_yaml(const std::string& dir, int beams) {
  std::ofstream y(dir + "/dataset.yaml");
  y << "scenario: test\nlidar:\n  scan_rate_hz: 40.0\n  beams: " << beams
    << "\n  fov_rad: 4.712388980\n  min_range_m: 0.10\n  max_range_m: 30.0\n"
       "  range_sigma_m: 0.010\n  spindle_rpm: 10.0\n  t_base_spindle: [0.4500, 0.0000, 0.2000]\n";
}

constexpr const char* kScansHeader =
    "index,start_ns,beam_period_ns,spindle_angle_start_rad,spindle_rate_rad_s,beams\n";

/// Replaces dir's scans.csv with the header and `rows` (ranges.f32 is left as it is).
void write_scans(const std::string& dir, const std::string& rows) {
  std::ofstream csv(dir + "/lidar/scans.csv");
  csv << kScansHeader << rows;
}

void put_f32_le(std::ofstream& f, float x) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &x, sizeof(bits));
  for (int k = 0; k < 4; ++k) f.put(static_cast<char>((bits >> (8 * k)) & 0xFFU));
}

/// `lines` lines of kBeams beams; line k's beam i has range k + 0.25 i (beam 3 of line 1: NaN).
std::string make_dataset(const std::string& name, int lines) {
  const std::string dir = ::testing::TempDir() + name;
  fs::remove_all(dir);
  fs::create_directories(dir + "/lidar");
  write_yaml(dir, kBeams);
  std::ofstream csv(dir + "/lidar/scans.csv");
  std::ofstream bin(dir + "/lidar/ranges.f32", std::ios::binary);
  csv << kScansHeader;
  for (int k = 0; k < lines; ++k) {
    csv << k << "," << 1'000'000'000LL + 25'000'000LL * k << ",23148," << 0.026 * k
        << ",1.047197551," << kBeams << "\n";
    for (int i = 0; i < kBeams; ++i) {
      const float r = (k == 1 && i == 3) ? std::numeric_limits<float>::quiet_NaN()
                                         : static_cast<float>(k) + 0.25F * static_cast<float>(i);
      put_f32_le(bin, r);
    }
  }
  return dir;
}

TEST(LidarDataset, ReadsTheGeometryAndEveryLine) {
  const std::string dir = make_dataset("legato_lidar_ok", 4);
  std::string error;
  auto reader = LidarDatasetReader::open(dir, error);
  ASSERT_TRUE(reader) << error;
  const LidarDatasetInfo& i = reader->info();
  EXPECT_EQ(i.geometry.beams, kBeams);
  EXPECT_NEAR(i.geometry.fov_rad, 4.71238898, 1e-8);
  EXPECT_DOUBLE_EQ(i.geometry.t_base_spindle.x(), 0.45);
  EXPECT_DOUBLE_EQ(i.geometry.t_base_spindle.z(), 0.2);
  EXPECT_DOUBLE_EQ(i.scan_rate_hz, 40.0);
  EXPECT_DOUBLE_EQ(i.min_range_m, 0.1);
  EXPECT_DOUBLE_EQ(i.max_range_m, 30.0);
  EXPECT_DOUBLE_EQ(i.spindle_rpm, 10.0);
  EXPECT_EQ(i.lines, 4U);
  LineScan line;
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(reader->next(line, error), LidarRead::kLine) << error;
    EXPECT_EQ(line.start_ns, 1'000'000'000LL + 25'000'000LL * k);
    EXPECT_EQ(line.beam_period_ns, 23148);
    EXPECT_DOUBLE_EQ(line.spindle_angle_start, 0.026 * k);
    EXPECT_DOUBLE_EQ(line.spindle_rate, 1.047197551);
    ASSERT_EQ(line.ranges.size(), static_cast<std::size_t>(kBeams));
    EXPECT_EQ(line.ranges[4], static_cast<float>(k) + 1.0F);
    if (k == 1) {
      EXPECT_TRUE(std::isnan(line.ranges[3]));  // left for the accumulator
    }
  }
  EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_EQ(reader->lines_read(), 4U);
}

TEST(LidarDataset, RefusesMissingAndBrokenFiles) {
  std::string error;
  // No dataset at all.
  EXPECT_FALSE(LidarDatasetReader::open(::testing::TempDir() + "legato_lidar_none", error));
  EXPECT_NE(error.find("dataset.yaml"), std::string::npos) << error;
  // Recorded without the LIDAR.
  const std::string dir = make_dataset("legato_lidar_broken", 3);
  {
    std::ofstream y(dir + "/dataset.yaml");
    y << "scenario: test\n";
  }
  EXPECT_FALSE(LidarDatasetReader::open(dir, error));
  EXPECT_NE(error.find("no lidar section"), std::string::npos) << error;
  // A geometry out of range.
  write_yaml(dir, 1);
  EXPECT_FALSE(LidarDatasetReader::open(dir, error));
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  // A missing ranges file.
  write_yaml(dir, kBeams);
  fs::remove(dir + "/lidar/ranges.f32");
  EXPECT_FALSE(LidarDatasetReader::open(dir, error));
  EXPECT_NE(error.find("ranges.f32"), std::string::npos) << error;
}

TEST(LidarDataset, EndsWithTheReasonAtATruncatedOrMalformedFile) {
  std::string error;
  LineScan line;
  {
    // ranges.f32 cut inside the third line.
    const std::string dir = make_dataset("legato_lidar_cut", 3);
    fs::resize_file(dir + "/lidar/ranges.f32", (2 * kBeams + 2) * 4);
    auto reader = LidarDatasetReader::open(dir, error);
    ASSERT_TRUE(reader) << error;
    EXPECT_EQ(reader->next(line, error), LidarRead::kLine);
    EXPECT_EQ(reader->next(line, error), LidarRead::kLine);
    EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
    EXPECT_NE(error.find("ends inside this line (8 of 20 bytes)"), std::string::npos) << error;
  }
  {
    // A malformed second row: the lines after it cannot be found in ranges.f32.
    const std::string dir = make_dataset("legato_lidar_row", 3);
    write_scans(dir,
                "0,1000000000,23148,0.0,1.047197551,5\n"
                "1,10250000x0,23148,0.026,1.047197551,5\n"
                "2,1050000000,23148,0.052,1.047197551,5\n");
    auto reader = LidarDatasetReader::open(dir, error);
    ASSERT_TRUE(reader) << error;
    EXPECT_EQ(reader->next(line, error), LidarRead::kLine);
    EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
    EXPECT_NE(error.find("row 2: malformed"), std::string::npos) << error;
  }
  {
    // A row claiming an absurd beam count.
    const std::string dir = make_dataset("legato_lidar_beams", 2);
    write_scans(dir, "0,1000000000,23148,0.0,1.047197551,2000000000\n");
    auto reader = LidarDatasetReader::open(dir, error);
    ASSERT_TRUE(reader) << error;
    EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
    EXPECT_NE(error.find("2000000000 beams"), std::string::npos) << error;
  }
}

TEST(LidarDataset, FollowsALiveStreamAsItGrows) {
  const std::string dir = ::testing::TempDir() + "legato_lidar_live";
  fs::remove_all(dir);
  fs::create_directories(dir + "/lidar");
  write_yaml(dir, kBeams);
  { std::ofstream(dir + "/dataset.yaml", std::ios::app) << "live: true\n"; }
  write_scans(dir, "");
  { std::ofstream(dir + "/lidar/ranges.f32", std::ios::binary); }
  std::string error;
  auto reader = LidarDatasetReader::open(dir, error);
  ASSERT_TRUE(reader) << error;
  EXPECT_TRUE(reader->info().live);
  EXPECT_EQ(reader->info().lines, 0U);
  reader->set_idle_timeout(5.0);
  // The writer: three lines 20 ms apart, the ranges first, each row in two halves 5 ms apart
  // (the reader must not take half a row), then the end row.
  std::thread writer([&dir] {
    std::ofstream bin(dir + "/lidar/ranges.f32", std::ios::binary | std::ios::app);
    std::ofstream csv(dir + "/lidar/scans.csv", std::ios::app);
    for (int k = 0; k < 3; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      for (int i = 0; i < kBeams; ++i) put_f32_le(bin, 10.0F * static_cast<float>(k + 1));
      bin.flush();
      csv << k << "," << 1'000'000'000LL + 25'000'000LL * k << ",23148," << std::flush;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      csv << 0.026 * k << ",1.047197551," << kBeams << "\n" << std::flush;
    }
    csv << "end\n" << std::flush;
  });
  LineScan line;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(reader->next(line, error), LidarRead::kLine) << "line " << k << ": " << error;
    EXPECT_EQ(line.start_ns, 1'000'000'000LL + 25'000'000LL * k);
    ASSERT_EQ(line.ranges.size(), static_cast<std::size_t>(kBeams));
    EXPECT_FLOAT_EQ(line.ranges[4], 10.0F * static_cast<float>(k + 1));
  }
  EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
  EXPECT_TRUE(error.empty()) << error;
  writer.join();
  EXPECT_EQ(reader->lines_read(), 3U);

  // Reopened: the same three lines, then the end row at once (no wait).
  reader = LidarDatasetReader::open(dir, error);
  ASSERT_TRUE(reader) << error;
  for (int k = 0; k < 3; ++k) ASSERT_EQ(reader->next(line, error), LidarRead::kLine);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));

  // Without the end row: waited out for the idle timeout, with the reason; a stop flag ends the
  // wait at once.
  write_scans(dir, "0,1000000000,23148,0.0,1.047197551,5\n");
  reader = LidarDatasetReader::open(dir, error);
  ASSERT_TRUE(reader) << error;
  reader->set_idle_timeout(0.2);
  ASSERT_EQ(reader->next(line, error), LidarRead::kLine);
  EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
  EXPECT_NE(error.find("no new line for 0.2 s: the stream stopped without its end row"),
            std::string::npos)
      << error;
  reader = LidarDatasetReader::open(dir, error);
  ASSERT_TRUE(reader) << error;
  reader->set_idle_timeout(60.0);
  const std::atomic<bool> stop{true};
  reader->set_stop_flag(&stop);
  ASSERT_EQ(reader->next(line, error), LidarRead::kLine);
  error.clear();
  EXPECT_EQ(reader->next(line, error), LidarRead::kEnd);
  EXPECT_TRUE(error.empty()) << error;
}

}  // namespace
}  // namespace legato::aicp
