// Delayed corrections with bounded re-filtering (paper Fig. 6): the bounded path equals the
// oracle that received every correction on time; no tick does more than 1 + B filter steps;
// catch-up takes about delay / (B - 1) ticks; every refusal is counted and leaves the state alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <map>
#include <random>
#include <vector>

#include "support/corrections.hpp"
#include "support/scenario.hpp"

namespace legato {
namespace {

constexpr double kRate = 1000.0;

std::vector<sim::SimSample> trot_samples(double seconds, std::uint64_t seed) {
  sim::SimulatorSpec s = test::hyq_walk(3.0, 0.4);
  s.imu = sim::mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  s.seed = seed;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  std::vector<sim::SimSample> v;
  v.reserve(static_cast<std::size_t>(seconds * kRate));
  for (long k = 0; k < std::lround(seconds * kRate); ++k) v.push_back(simulator.step());
  return v;
}

EstimatorParams params(int budget, BiasMode mode = BiasMode::kEstimate) {
  EstimatorParams p = test::hyq().estimator;
  p.bias_mode = mode;
  p.corrections.max_refilter_steps_per_tick = budget;
  return p;
}

struct Scheduled {
  std::size_t arrival_tick;  // attached right after this tick
  Correction c;
};

/// Runs the samples, attaching each correction after its arrival tick (in the given order for
/// equal ticks). Returns the estimator for inspection.
void run(Estimator& est, const std::vector<sim::SimSample>& s, std::vector<Scheduled> plan) {
  std::stable_sort(plan.begin(), plan.end(), [](const Scheduled& a, const Scheduled& b) {
    return a.arrival_tick < b.arrival_tick;
  });
  std::size_t next = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    est.tick(s[k].imu, s[k].joints);
    while (next < plan.size() && plan[next].arrival_tick == k) {
      EXPECT_EQ(est.attach_correction(plan[next].c), AttachResult::kAttached)
          << "correction " << next;
      ++next;
    }
  }
}

double max_relative_difference(const FilterState& a, const FilterState& b) {
  auto rel = [](double x, double y) {
    const double scale = std::max({std::abs(x), std::abs(y), 1e-300});
    return x == y ? 0.0 : std::abs(x - y) / scale;
  };
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    worst =
        std::max({worst, rel(a.x.position[i], b.x.position[i]),
                  rel(a.x.velocity[i], b.x.velocity[i]), rel(a.x.accel_bias[i], b.x.accel_bias[i]),
                  rel(a.x.gyro_bias[i], b.x.gyro_bias[i]), rel(a.x.lo_bias[i], b.x.lo_bias[i])});
  }
  for (int i = 0; i < 4; ++i)
    worst = std::max(worst, rel(a.x.orientation.coeffs()[i], b.x.orientation.coeffs()[i]));
  for (int r = 0; r < kStateDim; ++r)
    for (int c = 0; c < kStateDim; ++c) worst = std::max(worst, rel(a.P(r, c), b.P(r, c)));
  return worst;
}

TEST(Refilter, BoundedPathEqualsOnTimeOracle) {
  const std::vector<sim::SimSample> s = trot_samples(24.0, 31);
  for (std::uint64_t trial = 0; trial < 4; ++trial) {
    std::mt19937_64 rng(100 + trial);
    std::uniform_int_distribution<int> n_corr(8, 20);
    std::uniform_real_distribution<double> delay_s(0.0, 5.0);
    std::uniform_int_distribution<std::size_t> capture(6000, 17500);  // running, trotting
    std::uniform_int_distribution<int> kind(0, 1);
    std::uniform_int_distribution<std::size_t> vo_span(2000, 3000);  // 2-3 s windows (eq. 6)
    std::vector<Scheduled> on_time, late;
    const int n = n_corr(rng);
    for (int i = 0; i < n; ++i) {
      const std::size_t k = capture(rng);
      Correction c =
          kind(rng) == 0
              ? test::aicp_from_truth(s, k, static_cast<std::uint32_t>(i), rng)
              : test::vo_from_truth(s, k - vo_span(rng), k, static_cast<std::uint32_t>(i), rng);
      on_time.push_back({k, c});
      late.push_back({k + static_cast<std::size_t>(std::lround(delay_s(rng) * kRate)), c});
    }
    std::shuffle(late.begin(), late.end(), rng);  // arrival order among equal ticks: random

    Estimator oracle(test::hyq().robot, params(INT_MAX));
    Estimator bounded(test::hyq().robot, params(8));
    run(oracle, s, on_time);
    run(bounded, s, late);
    ASSERT_FALSE(bounded.refiltering()) << "not caught up by the end";
    const double diff = max_relative_difference(bounded.posterior(), oracle.posterior());
    std::printf(
        "trial %llu: %d corrections, max relative difference %.3g, max filter steps per tick %d\n",
        static_cast<unsigned long long>(trial), n, diff, bounded.max_tick_filter_steps());
    EXPECT_LE(diff, 1e-9);
    EXPECT_LE(bounded.max_tick_filter_steps(), 1 + 8);
    EXPECT_EQ(bounded.counters().corrections_attached, static_cast<std::uint64_t>(n));
    EXPECT_EQ(bounded.counters().corrections_gated, 0u);
  }
}

TEST(Refilter, NoTickExceedsOnePlusBStepsAndCatchUpTakesDelayOverBMinusOne) {
  const std::vector<sim::SimSample> s = trot_samples(21.0, 32);
  for (int budget : {2, 4, 8, 32}) {
    for (std::size_t delay : {0u, 100u, 900u, 4000u}) {
      Estimator est(test::hyq().robot, params(budget));
      std::mt19937_64 rng(5);
      const std::size_t capture = 9000, arrival = capture + delay;
      long catch_up_ticks = -1;
      for (std::size_t k = 0; k < s.size(); ++k) {
        est.tick(s[k].imu, s[k].joints);
        if (k > arrival && catch_up_ticks < 0 && !est.refiltering())
          catch_up_ticks = static_cast<long>(k - arrival);
        if (k == arrival) {
          ASSERT_EQ(est.attach_correction(test::aicp_from_truth(s, capture, 1, rng)),
                    AttachResult::kAttached);
        }
        ASSERT_LE(est.last_tick_filter_steps(), 1 + budget);
      }
      EXPECT_EQ(est.max_tick_filter_steps(),
                std::min<int>(1 + budget, 1 + static_cast<int>(delay) + 2));
      // Entries to replay: delay + 1 (the capture tick to the head), plus one new per tick.
      const double expected = std::ceil(static_cast<double>(delay) / (budget - 1));
      EXPECT_NEAR(static_cast<double>(catch_up_ticks), expected, 1.0 + 1e-9)
          << "B " << budget << " delay " << delay;
    }
  }
}

// Runs 10 s, applies `c` after tick 8000 and returns the attach result; checks the state is
// bit-for-bit unchanged right after and at the end, against a control run with nothing attached.
void expect_refused(const Correction& c, AttachResult expected,
                    std::uint64_t EstimatorCounters::*counter, int max_in_flight = 64) {
  static const std::vector<sim::SimSample> s = trot_samples(10.0, 33);
  EstimatorParams p = params(8);
  p.corrections.max_in_flight = max_in_flight;
  Estimator est(test::hyq().robot, p), control(test::hyq().robot, p);
  std::mt19937_64 rng(9);
  for (std::size_t k = 0; k < s.size(); ++k) {
    est.tick(s[k].imu, s[k].joints);
    control.tick(s[k].imu, s[k].joints);
    if (k == 8000) {
      const FilterState before = est.posterior();
      EXPECT_EQ(est.attach_correction(c), expected);
      EXPECT_EQ(max_relative_difference(est.posterior(), before), 0.0);
      EXPECT_EQ(est.counters().*counter, 1u);
    }
  }
  EXPECT_EQ(max_relative_difference(est.posterior(), control.posterior()), 0.0);
}

TEST(Refilter, EveryRefusalIsCountedAndLeavesTheStateAlone) {
  const std::vector<sim::SimSample> s = trot_samples(10.0, 33);
  std::mt19937_64 rng(9);
  const Correction good = test::aicp_from_truth(s, 7000, 1, rng);

  Correction too_old = good;
  too_old.t_end_ns = s[1000].truth.time_ns;  // during initialisation, before the history
  expect_refused(too_old, AttachResult::kTooOld, &EstimatorCounters::corrections_refused_too_old);

  Correction future = good;
  future.t_end_ns = s[8000].truth.time_ns + 200'000'000;  // 200 ms ahead, tolerance 50 ms
  expect_refused(future, AttachResult::kInFuture,
                 &EstimatorCounters::corrections_refused_in_future);

  Correction nan = good;
  nan.translation.y() = std::numeric_limits<double>::quiet_NaN();
  expect_refused(nan, AttachResult::kInvalid, &EstimatorCounters::corrections_refused_invalid);

  Correction not_pd = good;
  not_pd.covariance(0, 0) = -1.0;
  expect_refused(not_pd, AttachResult::kInvalid, &EstimatorCounters::corrections_refused_invalid);

  Correction vo_backwards = test::vo_from_truth(s, 5000, 7000, 2, rng);
  std::swap(vo_backwards.t_start_ns, vo_backwards.t_end_ns);
  expect_refused(vo_backwards, AttachResult::kInvalid,
                 &EstimatorCounters::corrections_refused_invalid);

  Correction vo_too_old = test::vo_from_truth(s, 500, 7000, 3, rng);  // starts before the history
  expect_refused(vo_too_old, AttachResult::kTooOld,
                 &EstimatorCounters::corrections_refused_too_old);
}

TEST(Refilter, DuplicatesPoolFullGatedAndNotRunning) {
  const std::vector<sim::SimSample> s = trot_samples(10.0, 34);
  std::mt19937_64 rng(11);
  {  // Not running yet.
    Estimator est(test::hyq().robot, params(8));
    est.tick(s[0].imu, s[0].joints);
    EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, 0, 1, rng)),
              AttachResult::kNotRunning);
    EXPECT_EQ(est.counters().corrections_refused_not_running, 1u);
  }
  {  // The same correction twice is applied once: the result equals a single attach.
    Estimator twice(test::hyq().robot, params(8)), once(test::hyq().robot, params(8));
    const Correction c = test::aicp_from_truth(s, 6000, 7, rng);
    for (std::size_t k = 0; k < s.size(); ++k) {
      twice.tick(s[k].imu, s[k].joints);
      once.tick(s[k].imu, s[k].joints);
      if (k == 6500) {
        EXPECT_EQ(twice.attach_correction(c), AttachResult::kAttached);
        EXPECT_EQ(once.attach_correction(c), AttachResult::kAttached);
      }
      if (k == 7500) {
        EXPECT_EQ(twice.attach_correction(c), AttachResult::kDuplicate);
      }
    }
    EXPECT_EQ(twice.counters().corrections_refused_duplicate, 1u);
    EXPECT_EQ(max_relative_difference(twice.posterior(), once.posterior()), 0.0);
  }
  {  // Pool full.
    EstimatorParams p = params(8);
    p.corrections.max_in_flight = 2;
    Estimator est(test::hyq().robot, p);
    for (std::size_t k = 0; k <= 8000; ++k) est.tick(s[k].imu, s[k].joints);
    EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, 7000, 1, rng)),
              AttachResult::kAttached);
    EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, 7100, 2, rng)),
              AttachResult::kAttached);
    EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, 7200, 3, rng)),
              AttachResult::kPoolFull);
    EXPECT_EQ(est.counters().corrections_refused_pool_full, 1u);
  }
  {  // A wrong pose (2 m off) is gated in the replay: the result equals a run without it.
    Estimator gated(test::hyq().robot, params(8)), control(test::hyq().robot, params(8));
    Correction wrong = test::aicp_from_truth(s, 6000, 1, rng);
    wrong.translation.x() += 2.0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      gated.tick(s[k].imu, s[k].joints);
      control.tick(s[k].imu, s[k].joints);
      if (k == 7000) {
        EXPECT_EQ(gated.attach_correction(wrong), AttachResult::kAttached);
      }
    }
    EXPECT_EQ(gated.counters().corrections_gated, 1u);
    EXPECT_EQ(gated.counters().corrections_applied, 0u);
    EXPECT_EQ(max_relative_difference(gated.posterior(), control.posterior()), 0.0);
  }
}

TEST(Refilter, RingBoundaryAndRestartKeepThePoolHonest) {
  // A short history (0.5 s) that is full: a correction at the second-oldest entry would lose its
  // predecessor with the next push, so it is refused as too old; one entry later it is accepted
  // and applied. start_at() gives back every pool slot.
  const std::vector<sim::SimSample> s = trot_samples(8.0, 37);
  EstimatorParams p = params(8);
  p.history_span_s = 0.5;
  p.corrections.max_in_flight = 4;
  Estimator est(test::hyq().robot, p);
  std::mt19937_64 rng(14);
  for (std::size_t k = 0; k <= 6000; ++k) est.tick(s[k].imu, s[k].joints);
  const std::int64_t oldest = est.history().oldest();
  const auto index_of = [&](std::int64_t seq) {
    const TimeNs t = est.history().at(seq).time_ns;
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s[k].truth.time_ns == t) return k;
    return s.size();
  };
  EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, index_of(oldest + 1), 1, rng)),
            AttachResult::kTooOld);
  EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, index_of(oldest + 2), 2, rng)),
            AttachResult::kAttached);
  for (std::size_t k = 6001; k <= 6200; ++k) est.tick(s[k].imu, s[k].joints);
  EXPECT_EQ(est.counters().corrections_applied, 1u);
  EXPECT_EQ(est.counters().refilter_overruns, 0u);
  // Fill the pool, restart, and attach again: nothing leaked, the ids are forgotten.
  for (std::uint32_t i = 10; i < 14; ++i) {
    EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, 6100 + i, i, rng)),
              AttachResult::kAttached);
  }
  EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, 6190, 20, rng)),
            AttachResult::kPoolFull);
  est.start_at(est.posterior());
  for (std::size_t k = 6201; k <= 6800; ++k) est.tick(s[k].imu, s[k].joints);
  for (std::uint32_t i = 10; i < 14; ++i) {
    EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, 6700 + i, i, rng)),
              AttachResult::kAttached);
  }
}

TEST(Refilter, AicpGatedInARowForcesTheNext) {
  // AICP poses that agree with each other and are 0.5 m off the filter (a filter that drifted
  // past its covariance): the first is gated, the next is applied without the gate and moves the
  // estimate. With the count at 1000 both are gated and the estimate stays.
  const std::vector<sim::SimSample> s = trot_samples(10.0, 36);
  for (int limit : {1, 1000}) {
    std::mt19937_64 rng(15);
    EstimatorParams p = params(8);
    ASSERT_EQ(p.corrections.max_consecutive_aicp_gated, 1);
    p.corrections.max_consecutive_aicp_gated = limit;
    p.imu.position_random_walk = 0.01;  // a filter a few centimetres unsure of its position
    Estimator est(test::hyq().robot, p);
    Vec3 before = Vec3::Zero();
    for (std::size_t k = 0; k < s.size(); ++k) {
      est.tick(s[k].imu, s[k].joints);
      for (std::size_t at : {6000u, 6500u}) {
        if (k != at + 300) continue;
        Correction off = test::aicp_from_truth(s, at, static_cast<std::uint32_t>(at), rng);
        off.translation.z() += 0.5;
        if (at == 6500u) before = est.posterior().x.position;
        EXPECT_EQ(est.attach_correction(off), AttachResult::kAttached);
      }
    }
    const bool forced = limit == 1;
    EXPECT_EQ(est.counters().corrections_gated, forced ? 1u : 2u);
    EXPECT_EQ(est.counters().corrections_applied, forced ? 1u : 0u);
    EXPECT_EQ(est.counters().corrections_forced, forced ? 1u : 0u);
    // The forced pose pulls the filter up by more than half the 0.5 m (a Kalman update: the
    // filter's few centimetres against the pose's 2 cm).
    const double rise = est.posterior().x.position.z() - before.z();
    if (forced) {
      EXPECT_GT(rise, 0.25);
    } else {
      EXPECT_LT(std::abs(rise), 0.05);
    }
  }
}

TEST(Refilter, AicpPositionYawIgnoresRollAndPitch) {
  // A pose whose roll is 5 deg off (10 sigma) but whose position and yaw are right: fused as full
  // orientation it fails its gate; fused as position + yaw it is applied.
  const std::vector<sim::SimSample> s = trot_samples(10.0, 35);
  std::mt19937_64 rng(12);
  Correction c = test::aicp_from_truth(s, 6000, 1, rng);
  c.rotation = (c.rotation * quat_exp(Vec3(5.0 * M_PI / 180, 0.0, 0.0))).normalized();
  for (AicpFusion mode : {AicpFusion::kPositionOrientation, AicpFusion::kPositionYaw}) {
    EstimatorParams p = params(8);
    p.corrections.aicp_fusion = mode;
    Estimator est(test::hyq().robot, p);
    for (std::size_t k = 0; k < s.size(); ++k) {
      est.tick(s[k].imu, s[k].joints);
      if (k == 6500) {
        EXPECT_EQ(est.attach_correction(c), AttachResult::kAttached);
      }
    }
    const bool yaw_only = mode == AicpFusion::kPositionYaw;
    EXPECT_EQ(est.counters().corrections_applied, yaw_only ? 1u : 0u);
    EXPECT_EQ(est.counters().corrections_gated, yaw_only ? 0u : 1u);
  }
}

TEST(Refilter, AccurateCorrectionsPullTheEstimateToTheTruth) {
  // AICP poses with 2 mm / 0.05 deg noise every second, 0.5-1.5 s late: the end position error
  // is a few millimetres; without them the legs and IMU drift by centimetres.
  const std::vector<sim::SimSample> s = trot_samples(24.0, 36);
  std::mt19937_64 rng(13);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> late(500, 1500);
  std::vector<Scheduled> plan;
  for (std::size_t k = 6000; k + 1500 < s.size(); k += 1000) {
    Correction c;
    c.source = CorrectionSource::kAicp;
    c.sequence = static_cast<std::uint32_t>(k);
    c.t_end_ns = s[k].truth.time_ns;
    c.translation = s[k].truth.position + 0.002 * Vec3(n(rng), n(rng), n(rng));
    c.rotation =
        (s[k].truth.orientation * quat_exp(0.05 * M_PI / 180 * Vec3(n(rng), n(rng), n(rng))))
            .normalized();
    c.covariance.setZero();
    c.covariance.topLeftCorner<3, 3>() = Mat3::Identity() * 4e-6;
    c.covariance.bottomRightCorner<3, 3>() = Mat3::Identity() * std::pow(0.05 * M_PI / 180, 2);
    plan.push_back({k + late(rng), c});
  }
  Estimator with(test::hyq().robot, params(8)), without(test::hyq().robot, params(8));
  run(with, s, plan);
  run(without, s, {});
  // Compare at the last correction's capture tick, through the history (the re-filtered posterior).
  const std::size_t k_last = 6000 + 1000 * (plan.size() - 1);
  const std::int64_t e_with = with.history().first_at_or_after(s[k_last].truth.time_ns);
  const std::int64_t e_without = without.history().first_at_or_after(s[k_last].truth.time_ns);
  ASSERT_GE(e_with, 0);
  FilterState a, b;
  load_posterior(with.history().at(e_with), a);
  load_posterior(without.history().at(e_without), b);
  const double err_with = (a.x.position - s[k_last].truth.imu_position).norm();
  const double err_without = (b.x.position - s[k_last].truth.imu_position).norm();
  std::printf("position error at the last correction: %.4f m with AICP, %.4f m without\n", err_with,
              err_without);
  EXPECT_LT(err_with, 0.01);
  EXPECT_LT(err_with, 0.5 * err_without);
  EXPECT_EQ(with.counters().corrections_applied, plan.size());
}

TEST(Refilter, HistoryEntryFitsInTwoKilobytes) {
  std::printf("bytes per history entry: %zu (Pronto: about 3.7 KB)\n",
              Estimator::bytes_per_history_entry());
  EXPECT_LE(Estimator::bytes_per_history_entry(), 2048u);
}

}  // namespace
}  // namespace legato
