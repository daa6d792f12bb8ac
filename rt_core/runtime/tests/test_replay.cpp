// The input log replays bit for bit: a simulated walk goes through the estimator as the RT loop
// drives it (records pushed through the rings to the LogWriter, a correction attached mid-run);
// `replay_run` must reproduce every published state exactly, and notice a changed input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/runtime/log_writer.hpp"
#include "legato/runtime/replay.hpp"
#include "legato/runtime/state_publisher.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/scenarios.hpp"

namespace legato::runtime {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("legato_replay_" + std::to_string(getpid()))).string();
    fs::remove_all(dir_);
    const std::string config_path = std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml");
    const std::string text = read_text(config_path);
    const config::LegatoConfig cfg = config::load_config_from_string(text, config_path);
    sim::Scenario sc;
    ASSERT_TRUE(sim::make_scenario("stand-walk", 0.6, 0.3, sc));
    sim::SimulatorSpec spec;
    spec.motion = sc.motion;
    spec.gait = sc.gait;
    sim::RobotSimulator simulator(cfg.robot, cfg.nominal_q, spec);
    Estimator est(cfg.robot, cfg.estimator);
    auto rings = std::make_unique<RuntimeRings>();
    LogWriter writer(*rings, dir_, text);
    writer.start();
    for (std::uint64_t tick = 0; tick < kTicks; ++tick) {
      const sim::SimSample& s = simulator.step();
      if (tick == kCorrectionTick) {
        // A late AICP-like fix of where the robot was 0.4 s ago, 2 cm off the estimate then.
        Correction c;
        c.source = CorrectionSource::kAicp;
        c.sequence = 1;
        c.t_start_ns = c.t_end_ns = then_.time_ns;
        c.translation = then_.position + Vec3(0.02, 0.0, 0.0);
        c.rotation = then_.orientation;
        c.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
        ASSERT_TRUE(rings->corrections.push(to_correction_input(tick, c)));
        attach_result_ = est.attach_correction(c);
      }
      StateRecord rec{};
      if (tick + 400 == kCorrectionTick + 1) then_ = est.posterior_estimate();
      est.tick(s.imu, s.joints,
               [&](const BaseStateEstimate& e) { rec = to_state_record(e, tick); });
      std::uint32_t stale = 0;
      for (int l = 0; l < cfg.robot.num_legs; ++l) {
        if (!s.joints.legs[static_cast<std::size_t>(l)].valid) stale |= 1u << l;
      }
      rec.stale_legs_mask = stale;
      rec.publish_ns = 1000 + static_cast<std::int64_t>(tick);  // runtime-only: not compared
      rec.flags |= kStateRefiltering;                           // runtime-only bit
      while (!rings->inputs.push(to_tick_input(tick, s.imu, s.joints))) std::this_thread::yield();
      while (!rings->states.push(rec)) std::this_thread::yield();
      last_ = rec;
    }
    writer.stop();
    applied_ = est.counters().corrections_applied;
    gated_ = est.counters().corrections_gated;
  }
  void TearDown() override { fs::remove_all(dir_); }

  static constexpr std::uint64_t kTicks = 6000;  // 6 s: initialised, walking, corrected
  static constexpr std::uint64_t kCorrectionTick = 4500;
  std::string dir_;
  StateRecord last_{};
  AttachResult attach_result_ = AttachResult::kInvalid;
  std::uint64_t applied_ = 0, gated_ = 0;
  BaseStateEstimate then_;
};

TEST_F(ReplayTest, ReproducesEveryStateBitForBit) {
  ASSERT_EQ(attach_result_, AttachResult::kAttached);
  EXPECT_EQ(applied_, 1u);
  EXPECT_EQ(gated_, 0u);
  const ReplayResult r = replay_run(dir_);
  EXPECT_EQ(r.ticks, kTicks);
  EXPECT_EQ(r.corrections, 1u);
  EXPECT_EQ(r.tick_gaps, 0u);
  ASSERT_TRUE(r.have_reference);
  EXPECT_EQ(r.compared, kTicks);
  EXPECT_EQ(r.first_mismatch, UINT64_MAX);
  ASSERT_EQ(r.states.size(), kTicks);
  EXPECT_EQ(r.states.back().status, kStatusRunning);
  EXPECT_EQ(r.states.back().position[0], last_.position[0]);
}

TEST_F(ReplayTest, ReplayWithoutTheCorrectionDiffersAfterIt) {
  fs::remove(dir_ + "/corrections.bin");
  const ReplayResult r = replay_run(dir_);
  EXPECT_EQ(r.corrections, 0u);
  ASSERT_NE(r.first_mismatch, UINT64_MAX);
  EXPECT_GT(r.first_mismatch, kCorrectionTick);
}

TEST_F(ReplayTest, LeavingOutASourceReplaysWithoutItsCorrections) {
  // The logged correction is AICP's: left out with `aicp` (as if the run had none), kept when
  // only the VO is left out.
  const ReplayResult without_aicp = replay_run(dir_, {.visual_odometry = true, .aicp = false});
  EXPECT_EQ(without_aicp.corrections, 0u);
  EXPECT_EQ(without_aicp.left_out, 1u);
  ASSERT_NE(without_aicp.first_mismatch, UINT64_MAX);
  EXPECT_GT(without_aicp.first_mismatch, kCorrectionTick);
  fs::remove(dir_ + "/corrections.bin");
  const ReplayResult none = replay_run(dir_);
  ASSERT_EQ(none.states.size(), without_aicp.states.size());
  EXPECT_EQ(none.states.back().position[0], without_aicp.states.back().position[0]);
}

TEST_F(ReplayTest, LeavingOutTheOtherSourceKeepsTheRunBitForBit) {
  const ReplayResult r = replay_run(dir_, {.visual_odometry = false, .aicp = true});
  EXPECT_EQ(r.corrections, 1u);
  EXPECT_EQ(r.left_out, 0u);
  EXPECT_EQ(r.first_mismatch, UINT64_MAX);
}

TEST_F(ReplayTest, StatesCsvHasTheStateReadersColumns) {
  const ReplayResult r = replay_run(dir_);
  const std::string csv = dir_ + "/replayed.csv";
  write_states_csv(r.states, csv);
  std::ifstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(header,
            "time_ns,publish_ns,tick,status,flags,x,y,z,qw,qx,qy,qz,vx,vy,vz,stale_legs,"
            "bus_faults,imu_missing");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, kTicks);
  // The last row: tick 5999, running, and its x as the run published it (9 digits).
  std::stringstream ss(last);
  std::vector<std::string> cells;
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  ASSERT_EQ(cells.size(), 18u);
  EXPECT_EQ(cells[2], std::to_string(kTicks - 1));
  EXPECT_EQ(cells[3], std::to_string(kStatusRunning));
  EXPECT_NEAR(std::stod(cells[5]), last_.position[0],
              1e-8 * std::max(1.0, std::abs(last_.position[0])));
  EXPECT_THROW(write_states_csv(r.states, dir_ + "/no/such/dir/x.csv"), std::runtime_error);
}

TEST_F(ReplayTest, AChangedInputIsNoticedAtItsTick) {
  // Flip the low bit of tick 3000's x angular rate (header + 3000 records + tick, time fields).
  const std::string path = dir_ + "/inputs.bin";
  std::FILE* f = std::fopen(path.c_str(), "r+b");
  ASSERT_NE(f, nullptr);
  LogHeader h{};
  ASSERT_EQ(std::fread(&h, sizeof h, 1, f), 1u);
  const long offset = static_cast<long>(sizeof h + h.extra_bytes + 3000 * sizeof(TickInput) +
                                        offsetof(TickInput, angular_rate));
  ASSERT_EQ(std::fseek(f, offset, SEEK_SET), 0);
  unsigned char b = 0;
  ASSERT_EQ(std::fread(&b, 1, 1, f), 1u);
  b ^= 1u;
  ASSERT_EQ(std::fseek(f, offset, SEEK_SET), 0);
  ASSERT_EQ(std::fwrite(&b, 1, 1, f), 1u);
  std::fclose(f);
  const ReplayResult r = replay_run(dir_);
  EXPECT_EQ(r.first_mismatch, 3000u);
}

TEST(Replay, MissingOrForeignLogsAreRefusedWithTheirPath) {
  EXPECT_THROW(
      {
        try {
          replay_run("/nonexistent/legato");
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/legato/inputs.bin"),
                    std::string::npos);
          throw;
        }
      },
      std::runtime_error);
  const std::string dir = (fs::temp_directory_path() / "legato_replay_foreign").string();
  fs::create_directories(dir);
  std::ofstream(dir + "/inputs.bin") << "this is not a log at all, just text";
  try {
    replay_run(dir);
    ADD_FAILURE() << "a foreign file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a legato"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace legato::runtime
