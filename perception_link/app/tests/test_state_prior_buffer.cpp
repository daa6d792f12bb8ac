// The VO's prior from the state stream: interpolation between the states around a capture time,
// and no prior where the stream does not cover it.
#include <gtest/gtest.h>

#include "legato/perception/state_prior_buffer.hpp"

namespace legato::perception {
namespace {

wire::StateStream state(std::int64_t t_ns, double x, double yaw) {
  wire::StateStream s;
  s.time_ns = t_ns;
  s.status = 1;
  s.position = {x, 0.0, 0.5};
  s.rotation = {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
  return s;
}

TEST(StatePriorBuffer, InterpolatesBetweenTheStatesAround) {
  StatePriorBuffer b;
  for (int i = 0; i <= 100; ++i) b.push(state(1'000'000'000 + i * 5'000'000, 0.001 * i, 0.002 * i));
  vo::BasePosePrior p;
  ASSERT_TRUE(b.pose_at(1'000'000'000 + 52 * 5'000'000 + 2'500'000, p));
  EXPECT_NEAR(p.p_w_b.x(), 0.0525, 1e-12);
  EXPECT_NEAR(2.0 * std::atan2(p.q_w_b.z(), p.q_w_b.w()), 0.105, 1e-9);
  EXPECT_FALSE(b.pose_at(999'000'000, p));                  // before the stream
  EXPECT_FALSE(b.pose_at(1'000'000'000 + 501'000'000, p));  // after its last state
  EXPECT_EQ(b.received(), 101U);
}

TEST(StatePriorBuffer, RefusesGapsInitialisingStatesAndReordering) {
  StatePriorBuffer b;
  wire::StateStream init = state(900'000'000, 0.0, 0.0);
  init.status = 0;  // initialising: no pose yet
  b.push(init);
  vo::BasePosePrior p;
  EXPECT_FALSE(b.pose_at(900'000'000, p));
  EXPECT_EQ(b.running_since_ns(), 0);  // a VO window now would begin before legato ran
  b.push(state(1'000'000'000, 0.0, 0.0));
  EXPECT_EQ(b.running_since_ns(), 1'000'000'000);
  b.push(state(1'100'000'000, 0.1, 0.0));  // 100 ms later: a gap
  EXPECT_FALSE(b.pose_at(1'050'000'000, p));
  b.push(state(1'090'000'000, 9.0, 0.0));  // older than the newest: ignored
  b.push(state(1'120'000'000, 0.12, 0.0));
  ASSERT_TRUE(b.pose_at(1'110'000'000, p));
  EXPECT_NEAR(p.p_w_b.x(), 0.11, 1e-12);
  EXPECT_EQ(b.latest_ns(), 1'120'000'000);
  EXPECT_EQ(b.running_since_ns(), 1'000'000'000);  // the first running state's, kept
}

}  // namespace
}  // namespace legato::perception
