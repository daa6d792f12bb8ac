// `legato-sim play --prepared`: a run saved and loaded back is the same to the bit, with its
// camera images; a run made under another key, a damaged file or a missing folder is not loaded
// and says why.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "legato/sim/prepared_play.hpp"

namespace legato::sim {
namespace {

namespace fs = std::filesystem;

class PreparedPlayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/legato_prepared_play_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    root_ = tmpl;
  }
  void TearDown() override { fs::remove_all(root_); }

  static PreparedPlay make_run() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    PreparedPlay run;
    run.ticks.resize(50);
    for (std::size_t k = 0; k < run.ticks.size(); ++k) {
      PlayTick& t = run.ticks[k];
      t.imu.time_ns = 1'000'000 * static_cast<TimeNs>(k) + 17;
      t.imu.angular_rate = Vec3(u(rng), u(rng), u(rng));
      t.imu.specific_force = Vec3(u(rng), u(rng), u(rng));
      t.joints.time_ns = t.imu.time_ns - 3;
      for (LegJointSample& leg : t.joints.legs) {
        for (int j = 0; j < kMaxJointsPerLeg; ++j) {
          leg.position(j) = u(rng);
          leg.velocity(j) = u(rng);
          leg.torque(j) = u(rng);
        }
        leg.valid = (rng() & 1u) != 0;
      }
      t.position = Vec3(u(rng), u(rng), u(rng));
      t.orientation = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    }
    run.frames = {{0, 0.8, 0.25}, {20, 0.7, 1.5}};
    run.lidar_lines.resize(3);
    for (std::size_t i = 0; i < run.lidar_lines.size(); ++i) {
      LidarScan& l = run.lidar_lines[i];
      l.start_time_ns = 25'000'000 * static_cast<std::int64_t>(i);
      l.beam_period_ns = 23'125;
      l.spindle_angle_start = u(rng);
      l.spindle_rate = 0.52;
      l.ranges.assign(1081, 0.0f);
      for (float& r : l.ranges) r = static_cast<float>(std::abs(u(rng)));
    }
    run.distance_m = 12.345678901234567;
    return run;
  }

  void write_file(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  static std::string read_file(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  fs::path root_;
};

TEST_F(PreparedPlayTest, ARunLoadsBackBitForBitWithItsImages) {
  const PreparedPlay run = make_run();
  const fs::path camera = root_ / "stream";
  write_file(camera / "camera/grey/000000.pgm", "grey frame 0");
  write_file(camera / "camera/depth/000000.pgm", "depth frame 0");
  save_prepared_play((root_ / "prepared").string(), "key A", run, camera.string());

  PreparedPlay back;
  std::string why;
  const fs::path camera2 = root_ / "stream2";
  ASSERT_TRUE(
      load_prepared_play((root_ / "prepared").string(), "key A", back, camera2.string(), why))
      << why;
  ASSERT_EQ(back.ticks.size(), run.ticks.size());
  for (std::size_t k = 0; k < run.ticks.size(); ++k) {
    const PlayTick& a = run.ticks[k];
    const PlayTick& b = back.ticks[k];
    EXPECT_EQ(a.imu.time_ns, b.imu.time_ns);
    EXPECT_EQ(a.joints.time_ns, b.joints.time_ns);
    EXPECT_TRUE(a.imu.angular_rate == b.imu.angular_rate);
    EXPECT_TRUE(a.imu.specific_force == b.imu.specific_force);
    for (int l = 0; l < kMaxLegs; ++l) {
      const auto ul = static_cast<std::size_t>(l);
      EXPECT_TRUE(a.joints.legs[ul].position == b.joints.legs[ul].position);
      EXPECT_TRUE(a.joints.legs[ul].velocity == b.joints.legs[ul].velocity);
      EXPECT_TRUE(a.joints.legs[ul].torque == b.joints.legs[ul].torque);
      EXPECT_EQ(a.joints.legs[ul].valid, b.joints.legs[ul].valid);
    }
    EXPECT_TRUE(a.position == b.position);
    EXPECT_TRUE(a.orientation.coeffs() == b.orientation.coeffs());
  }
  ASSERT_EQ(back.frames.size(), 2u);
  EXPECT_EQ(back.frames[1].tick, 20);
  EXPECT_EQ(back.frames[1].ambient, 0.7);
  EXPECT_EQ(back.frames[1].blur_px, 1.5);
  ASSERT_EQ(back.lidar_lines.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.lidar_lines[i].start_time_ns, run.lidar_lines[i].start_time_ns);
    EXPECT_EQ(back.lidar_lines[i].beam_period_ns, run.lidar_lines[i].beam_period_ns);
    EXPECT_EQ(back.lidar_lines[i].spindle_angle_start, run.lidar_lines[i].spindle_angle_start);
    EXPECT_EQ(back.lidar_lines[i].spindle_rate, run.lidar_lines[i].spindle_rate);
    EXPECT_EQ(back.lidar_lines[i].ranges, run.lidar_lines[i].ranges);
  }
  EXPECT_EQ(back.distance_m, run.distance_m);
  EXPECT_EQ(read_file(camera2 / "camera/grey/000000.pgm"), "grey frame 0");
  EXPECT_EQ(read_file(camera2 / "camera/depth/000000.pgm"), "depth frame 0");
}

TEST_F(PreparedPlayTest, AnotherKeyADamagedFileOrNoFolderIsNotLoaded) {
  const std::string dir = (root_ / "prepared").string();
  PreparedPlay back;
  std::string why;
  EXPECT_FALSE(load_prepared_play(dir, "key A", back, "", why));
  EXPECT_NE(why.find("no prepared run"), std::string::npos) << why;

  const PreparedPlay run = make_run();
  save_prepared_play(dir, "key A", run, "");
  EXPECT_FALSE(load_prepared_play(dir, "key B", back, "", why));
  EXPECT_NE(why.find("other options"), std::string::npos) << why;
  EXPECT_TRUE(back.ticks.empty());

  // Every length the file can be cut to is refused, none crashes or loads part of a run.
  const fs::path file = fs::path(dir) / "run.bin";
  const std::string whole = read_file(file);
  for (std::size_t len :
       {std::size_t{0}, std::size_t{5}, std::size_t{20}, whole.size() / 2, whole.size() - 1}) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << whole.substr(0, len);
    EXPECT_FALSE(load_prepared_play(dir, "key A", back, "", why)) << len;
    EXPECT_TRUE(back.ticks.empty() && back.lidar_lines.empty()) << len;
  }
  // A sample count the file cannot hold (a corrupted length: a million samples, or 2^64 - 1) is
  // refused before anything is allocated for it.
  const std::size_t count_at = 8 + 8 + std::string("key A").size();
  for (const std::uint64_t bad_count : {std::uint64_t{1'000'000}, ~std::uint64_t{0}}) {
    std::string damaged = whole;
    for (std::size_t i = 0; i < 8; ++i)
      damaged[count_at + i] = static_cast<char>((bad_count >> (8 * i)) & 0xffu);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << damaged;
    EXPECT_FALSE(load_prepared_play(dir, "key A", back, "", why)) << bad_count;
    EXPECT_NE(why.find("bad sample count"), std::string::npos) << why;
  }

  // A run with camera frames but without their images is refused when a stream wants them.
  save_prepared_play(dir, "key A", run, "");
  EXPECT_FALSE(load_prepared_play(dir, "key A", back, (root_ / "s").string(), why));
  EXPECT_NE(why.find("no camera images"), std::string::npos) << why;
}

TEST_F(PreparedPlayTest, ConfigDigestLeavesOutTheSharedMemoryName) {
  write_file(root_ / "a.yaml", "runtime:\n  shm_name: /legato_rig_1   # a\n  rate_hz: 500\n");
  write_file(root_ / "b.yaml", "runtime:\n  shm_name: /legato_rig_2\n  rate_hz: 500\n");
  write_file(root_ / "c.yaml", "runtime:\n  shm_name: /legato_rig_1\n  rate_hz: 250\n");
  EXPECT_EQ(file_digest((root_ / "a.yaml").string(), true),
            file_digest((root_ / "b.yaml").string(), true));
  EXPECT_NE(file_digest((root_ / "a.yaml").string(), true),
            file_digest((root_ / "c.yaml").string(), true));
  EXPECT_NE(file_digest((root_ / "a.yaml").string(), false),
            file_digest((root_ / "b.yaml").string(), false));
  EXPECT_THROW(file_digest((root_ / "none.yaml").string(), false), std::runtime_error);
}

}  // namespace
}  // namespace legato::sim
