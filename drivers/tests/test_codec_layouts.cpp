// The shipped layouts end to end: every device of config/hyq.yaml and
// config/examples/hyq_canopen.yaml is encoded as the simulator plays it onto its bus, passed
// through the filters of that bus's decoders, and decoded back to the joint states and IMU sample
// it came from, within one quantum.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/drivers/codecs/cia402.hpp"
#include "legato/drivers/codecs/legato_fd_imu.hpp"
#include "legato/drivers/codecs/mit_motor.hpp"
#include "legato/drivers/codecs/xsens_mti.hpp"

namespace legato::drivers {
namespace {

DriversConfig load(const std::string& relative) {
  return config::load_config(std::string(LEGATO_SOURCE_DIR "/") + relative).drivers;
}

/// A joint state that differs per joint and per step.
JointState state_of(int leg, int joint, int step) {
  const double t = 1e-3 * step;
  return {0.3 * std::sin(t + leg) + 0.1 * joint, 2.0 * std::cos(3 * t + joint), 5.0 * leg - joint};
}

struct BusDecoders {
  std::optional<MitDecoder> mit;
  std::optional<Cia402Decoder> canopen;
};

void check_joints(const DriversConfig& cfg) {
  std::vector<BusDecoders> buses(cfg.buses.size());
  for (std::size_t b = 0; b < cfg.buses.size(); ++b) {
    if (cfg.joints.protocol == JointProtocol::kMit) {
      buses[b].mit.emplace(cfg.joints.mit, static_cast<int>(b));
    } else {
      buses[b].canopen.emplace(cfg.joints.canopen, static_cast<int>(b));
    }
  }
  int checked = 0;
  for (int step = 0; step < 200; ++step) {
    for (const MitMotorConfig& m : cfg.joints.mit) {
      const JointState s = state_of(m.map.leg, m.map.joint, step);
      const MitReplyEncoder enc(m);
      const CanFrame f = enc.encode(s, 1000 * step + 1);
      MitDecoder& dec = *buses[static_cast<std::size_t>(m.map.bus)].mit;
      ASSERT_TRUE(matches_any(dec.filters(), f));
      JointReading r;
      ASSERT_EQ(dec.decode(f, r), Decoded::kReading);
      EXPECT_EQ(r.leg, m.map.leg);
      EXPECT_EQ(r.joint, m.map.joint);
      EXPECT_NEAR(r.position, s.position, enc.position_quantum());
      EXPECT_NEAR(r.velocity, s.velocity, enc.velocity_quantum());
      EXPECT_NEAR(r.torque, s.torque, enc.torque_quantum());
      ++checked;
    }
    for (const Cia402DriveConfig& c : cfg.joints.canopen) {
      const JointState s = state_of(c.map.leg, c.map.joint, step);
      const Cia402TpdoEncoder enc(c);
      Cia402Decoder& dec = *buses[static_cast<std::size_t>(c.map.bus)].canopen;
      JointReading merged;
      const auto encoded = enc.encode(s, 1000 * step + 1);
      for (const CanFrame& f : encoded.view()) {
        ASSERT_TRUE(matches_any(dec.filters(), f));
        JointReading r;
        ASSERT_EQ(dec.decode(f, r), Decoded::kReading);
        EXPECT_EQ(r.leg, c.map.leg);
        EXPECT_EQ(r.joint, c.map.joint);
        EXPECT_FALSE(r.fault);
        if (r.has_position) merged.position = r.position;
        if (r.has_velocity) merged.velocity = r.velocity;
        if (r.has_torque) merged.torque = r.torque;
      }
      EXPECT_NEAR(merged.position, s.position, enc.position_quantum());
      EXPECT_NEAR(merged.velocity, s.velocity, enc.velocity_quantum());
      EXPECT_NEAR(merged.torque, s.torque, enc.torque_quantum());
      ++checked;
    }
  }
  EXPECT_EQ(checked, 200 * 12);
  // No decoder claims a frame of another bus's devices by accident: every refusal count is 0.
  for (const BusDecoders& b : buses) {
    if (b.mit) {
      EXPECT_EQ(b.mit->counters().unknown_id + b.mit->counters().unknown_motor, 0u);
    }
    if (b.canopen) {
      EXPECT_EQ(b.canopen->counters().unknown_id, 0u);
    }
  }
}

TEST(Layouts, HyqMitDrivesRoundTrip) { check_joints(load("config/hyq.yaml")); }

TEST(Layouts, HyqCanopenDrivesRoundTrip) { check_joints(load("config/examples/hyq_canopen.yaml")); }

TEST(Layouts, HyqFdImuRoundTrip) {
  const DriversConfig cfg = load("config/hyq.yaml");
  ASSERT_EQ(cfg.imu.protocol, ImuProtocol::kLegatoFd);
  ASSERT_TRUE(cfg.buses[static_cast<std::size_t>(cfg.imu.bus)].fd);
  LegatoFdImuDecoder dec(cfg.imu.legato_fd);
  const LegatoFdImuEncoder enc(cfg.imu.legato_fd);
  for (std::uint32_t k = 0; k < 100; ++k) {
    LegatoFdImuSample s;
    s.angular_rate = {0.01 * k, -0.02, 0.5};
    s.specific_force = {0.1, 0.0, 9.81};
    s.sequence = k;
    s.sample_time_ns = 1'000'000ull * (k + 1);
    const CanFrame f = enc.encode(s, 0);
    ASSERT_TRUE(matches_any(dec.filters(), f));
    ImuReading r;
    ASSERT_EQ(dec.decode(f, r), Decoded::kReading);
    EXPECT_NEAR(r.angular_rate.x(), s.angular_rate.x(), 1e-7);
  }
}

TEST(Layouts, ExampleXsensImuRoundTrip) {
  const DriversConfig cfg = load("config/examples/hyq_canopen.yaml");
  ASSERT_EQ(cfg.imu.protocol, ImuProtocol::kXsensMti);
  XsensMtiDecoder dec(cfg.imu.xsens, cfg.imu.rate_hz);
  const XsensMtiEncoder enc(cfg.imu.xsens);
  int samples = 0;
  for (std::uint16_t k = 0; k < 100; ++k) {
    XsensMtiSample s;
    s.angular_rate = {0.01 * k, -0.02, 0.5};
    s.specific_force = {0.1, 0.0, 9.81};
    s.group_counter = k;
    s.sample_time_ticks = 10u * k;  // 10 kHz ticks, 1 kHz samples
    const XsensMtiFrames frames = enc.encode(s, k);
    EXPECT_EQ(frames.count, 5u);  // sample time, counter, status, rate, acceleration
    for (const CanFrame& f : frames.view()) {
      ASSERT_TRUE(matches_any(dec.filters(), f));
      ImuReading r;
      if (dec.decode(f, r) == Decoded::kReading) {
        ++samples;
        EXPECT_NEAR(r.specific_force.z(), 9.81, cfg.imu.xsens.acceleration_scale / 2);
        EXPECT_EQ(r.device_time_ns, 1'000'000ll * k);
      }
    }
  }
  EXPECT_EQ(samples, 100);
  EXPECT_EQ(dec.counters().period_mismatch, 0u);
  EXPECT_EQ(dec.counters().lost_samples, 0u);
}

}  // namespace
}  // namespace legato::drivers
