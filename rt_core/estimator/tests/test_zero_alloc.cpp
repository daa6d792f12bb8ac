// Zero heap allocations in the tick after construction: operator new and malloc of this test
// binary are replaced by counting versions (support/counting_allocator.cpp).
#include <gtest/gtest.h>

#include <vector>

#include "support/counting_allocator.hpp"
#include "support/scenario.hpp"

namespace legato {
namespace {

// Keeps the optimiser from eliding an allocation whose result is never used.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

TEST(ZeroAllocation, CounterSeesAllocations) {
  // The counter itself works: a vector and a malloc are seen.
  const auto before = test::allocation_counts();
  auto* v = new std::vector<int>(100);
  escape(v);
  delete v;
  void* m = std::malloc(64);
  escape(m);
  std::free(m);
  const auto after = test::allocation_counts();
  EXPECT_GE(after.operator_new - before.operator_new, 2u);
  if (test::counts_malloc()) {
    EXPECT_GE(after.malloc_family - before.malloc_family, 1u);
  }
}

TEST(ZeroAllocation, TenThousandTicksAllocateNothing) {
  // Inputs are made beforehand (the simulator may allocate; the estimator may not).
  sim::SimulatorSpec s = test::hyq_walk(2.5, 0.4);
  s.imu = sim::mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  std::vector<sim::SimSample> samples;
  samples.reserve(12100);
  for (int k = 0; k < 12100; ++k) samples.push_back(simulator.step());
  // Bad samples in the stream exercise the refusal paths too.
  samples[6000].imu.angular_rate.x() = std::numeric_limits<double>::quiet_NaN();
  samples[7000].joints.legs[2].torque[0] = std::numeric_limits<double>::quiet_NaN();
  samples[8000].joints.legs[3].valid = false;

  Estimator est(test::hyq().robot, test::hyq().estimator);
  for (int k = 0; k < 2100; ++k)
    est.tick(samples[static_cast<std::size_t>(k)].imu, samples[static_cast<std::size_t>(k)].joints);
  ASSERT_EQ(est.status(), EstimatorStatus::kRunning);

  double checksum = 0.0;
  int attached = 0;
  const auto before = test::allocation_counts();
  for (std::size_t k = 2100; k < 12100; ++k) {
    est.tick(samples[k].imu, samples[k].joints,
             [&](const BaseStateEstimate& e) { checksum += e.position.x(); });
    Correction c;
    if (k % 1000 == 0) est.attach_correction(c);  // invalid (VO with t_start == t_end): refused
    if (k % 700 == 0) {  // AICP poses from the truth, 0.4-2 s late: re-filtering runs
      const std::size_t capture = k - 400 - (k % 1600);
      Correction a;
      a.source = CorrectionSource::kAicp;
      a.sequence = static_cast<std::uint32_t>(k);
      a.t_end_ns = samples[capture].truth.time_ns;
      a.translation = samples[capture].truth.position;
      a.rotation = samples[capture].truth.orientation;
      a.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
      attached += est.attach_correction(a) == AttachResult::kAttached ? 1 : 0;
    }
  }
  const auto after = test::allocation_counts();
  EXPECT_EQ(after.operator_new - before.operator_new, 0u);
  EXPECT_EQ(after.malloc_family - before.malloc_family, 0u);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_EQ(est.counters().imu_refused_non_finite, 1u);
  EXPECT_GT(est.counters().lo_updates, 9000u);
  EXPECT_GE(attached, 12);
  EXPECT_GE(est.counters().corrections_applied, 12u);
  EXPECT_GT(est.max_tick_filter_steps(), 1);  // re-filtering did run inside the counted window
}

}  // namespace
}  // namespace legato
