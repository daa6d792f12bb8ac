// Benchmarks of the 1 kHz tick and of its parts, with the plain dense forms as in-run baselines.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/estimator/ekf_update.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/estimator/imu_process_model.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato {
namespace {

const config::LegatoConfig& hyq() {
  static const config::LegatoConfig cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  return cfg;
}

struct TickInput {
  ImuSample imu;
  JointSample joints;
};

/// 30 s of HyQ standing 3 s, then trotting at 0.4 m/s (MEMS IMU, noisy encoders).
const std::vector<TickInput>& trot_inputs() {
  static const std::vector<TickInput> inputs = [] {
    sim::SimulatorSpec s;
    s.motion.start_position = Vec3(0, 0, sim::standing_height(hyq().robot, hyq().nominal_q));
    s.motion.stand_duration_s = 3.0;
    s.motion.forward_speed = 0.4;
    s.imu = sim::mems_profile();
    s.joints = {1e-4, 5e-3, 0.5};
    sim::RobotSimulator simulator(hyq().robot, hyq().nominal_q, s);
    std::vector<TickInput> v;
    v.reserve(30000);
    for (int k = 0; k < 30000; ++k) {
      const sim::SimSample& smp = simulator.step();
      v.push_back({smp.imu, smp.joints});
    }
    return v;
  }();
  return inputs;
}

constexpr std::size_t kWarmup = 3000;  // past initialisation, into the trot

// One tick: predict + publish + leg-odometry update (4 legs x 3 joints).
void BM_Tick(benchmark::State& state) {
  const auto& in = trot_inputs();
  auto est = std::make_unique<Estimator>(hyq().robot, hyq().estimator);
  std::size_t k = 0;
  auto restart = [&] {
    est = std::make_unique<Estimator>(hyq().robot, hyq().estimator);
    for (k = 0; k < kWarmup; ++k) est->tick(in[k].imu, in[k].joints);
  };
  restart();
  BaseStateEstimate published;
  for (auto _ : state) {
    if (k == in.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    est->tick(in[k].imu, in[k].joints, [&](const BaseStateEstimate& e) { published = e; });
    benchmark::DoNotOptimize(published);
    ++k;
  }
}
BENCHMARK(BM_Tick);

/// An AICP correction that agrees with the estimator's own posterior at history entry `seq`.
Correction correction_from_history(const Estimator& est, std::int64_t seq, std::uint32_t id) {
  FilterState f;
  load_posterior(est.history().at(seq), f);
  const RobotModel& m = est.model();
  Correction c;
  c.source = CorrectionSource::kAicp;
  c.sequence = id;
  c.t_end_ns = f.time_ns;
  c.rotation = (f.x.orientation * Quat(m.R_base_imu).conjugate()).normalized();
  c.translation = f.x.position - c.rotation * m.t_base_imu + Vec3(0.01, -0.01, 0.005);
  c.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 4e-4;
  return c;
}

// A tick while a correction 4 s old is being caught up with B = 8: 1 + 8 filter steps.
void BM_TickDuringCatchUp(benchmark::State& state) {
  const auto& in = trot_inputs();
  EstimatorParams p = hyq().estimator;
  p.corrections.max_refilter_steps_per_tick = 8;
  constexpr std::size_t kStart = 8000;
  constexpr std::int64_t kDelay = 4000;
  auto est = std::make_unique<Estimator>(hyq().robot, p);
  std::size_t k = 0;
  std::uint32_t id = 0;
  auto restart = [&] {
    est = std::make_unique<Estimator>(hyq().robot, p);
    for (k = 0; k < kStart; ++k) est->tick(in[k].imu, in[k].joints);
  };
  restart();
  std::int64_t catch_up_ticks = 0;
  for (auto _ : state) {
    if (k == in.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    if (!est->refiltering()) {
      est->attach_correction(correction_from_history(*est, est->history().head() - kDelay, ++id));
    }
    est->tick(in[k].imu, in[k].joints);
    benchmark::DoNotOptimize(est->predicted());
    catch_up_ticks += est->refiltering() ? 1 : 0;
    ++k;
  }
  state.counters["bytes_per_entry"] = static_cast<double>(Estimator::bytes_per_history_entry());
  state.counters["max_steps_per_tick"] = est->max_tick_filter_steps();
  state.counters["share_catching_up"] =
      static_cast<double>(catch_up_ticks) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TickDuringCatchUp);

// The Pronto way: a correction N ticks old re-filtered synchronously in one call (unlimited B).
void BM_SynchronousRefilter(benchmark::State& state) {
  const auto& in = trot_inputs();
  EstimatorParams p = hyq().estimator;
  p.corrections.max_refilter_steps_per_tick = 1 << 30;
  p.corrections.max_in_flight = 4096;  // one correction per iteration, held for the history span
  const auto depth = static_cast<std::int64_t>(state.range(0));
  auto est = std::make_unique<Estimator>(hyq().robot, p);
  std::size_t k = 0;
  for (; k < 8000; ++k) est->tick(in[k].imu, in[k].joints);
  std::uint32_t id = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (k == 8000 + 4000) {
      est = std::make_unique<Estimator>(hyq().robot, p);
      for (k = 0; k < 8000; ++k) est->tick(in[k].imu, in[k].joints);
    }
    const AttachResult r = est->attach_correction(
        correction_from_history(*est, est->history().head() - depth + 1, ++id));
    if (r != AttachResult::kAttached) state.SkipWithError("correction refused");
    state.ResumeTiming();
    est->tick(in[k].imu, in[k].joints);  // live step + `depth` re-filtered entries
    benchmark::DoNotOptimize(est->predicted());
    ++k;
  }
  state.SetItemsProcessed(state.iterations() * depth);
  state.counters["steps_last_tick"] = est->last_tick_filter_steps();
}
BENCHMARK(BM_SynchronousRefilter)->Arg(2000);

struct PropagationInput {
  NominalState x;
  ImuStepInput u;
  Covariance P;
};

PropagationInput propagation_input() {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  PropagationInput in;
  in.x.velocity = Vec3(0.4, 0.01, -0.02);
  in.x.orientation = quat_exp(Vec3(0.02, -0.01, 0.5));
  in.u.angular_rate = Vec3(0.05, -0.1, 0.3);
  in.u.specific_force = Vec3(0.3, -0.2, 9.9);
  in.u.dt = 0.001;
  Covariance A;
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j) A(i, j) = n(rng);
  in.P = A * A.transpose() * 1e-4;
  return in;
}

using PropagateFn = void (*)(Covariance&, const NominalState&, const ImuStepInput&, const Vec3&,
                             const ImuNoiseParams&, bool, bool);

void run_propagation(benchmark::State& state, PropagateFn propagate) {
  PropagationInput in = propagation_input();
  const Covariance P0 = in.P;
  ImuNoiseParams noise;
  noise.lo_bias_random_walk_vertical = 5e-3;
  const Vec3 g(0, 0, -9.80665);
  for (auto _ : state) {
    in.P = P0;
    propagate(in.P, in.x, in.u, g, noise, true, true);
    benchmark::DoNotOptimize(in.P.data());
  }
}

// Baseline: a plain dense 18x18 Phi P Phi^T + Q.
void BM_DenseCovariancePropagation(benchmark::State& state) {
  run_propagation(state, &propagate_covariance_dense);
}
BENCHMARK(BM_DenseCovariancePropagation);

// What the tick uses: the block-sparse propagation.
void BM_BlockSparseCovariancePropagation(benchmark::State& state) {
  run_propagation(state, &propagate_covariance);
}
BENCHMARK(BM_BlockSparseCovariancePropagation);

// A 3-dim Joseph-form update written naively with a dense H, and with the selection structure.
void BM_JosephUpdateDense(benchmark::State& state) {
  PropagationInput in = propagation_input();
  Eigen::Matrix<double, 3, kStateDim> H = Eigen::Matrix<double, 3, kStateDim>::Zero();
  H.block<3, 3>(0, kVel).setIdentity();
  const Mat3 R = Mat3::Identity() * 4e-4;
  const Vec3 r(0.01, -0.005, 0.002);
  for (auto _ : state) {
    NominalState x = in.x;
    Covariance P = in.P;
    benchmark::DoNotOptimize(update_dense<3>(x, P, r, H, R, 1e9, false));
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_JosephUpdateDense);

void BM_JosephUpdateSelected(benchmark::State& state) {
  PropagationInput in = propagation_input();
  const Mat3 R = Mat3::Identity() * 4e-4;
  const Vec3 r(0.01, -0.005, 0.002);
  for (auto _ : state) {
    NominalState x = in.x;
    Covariance P = in.P;
    benchmark::DoNotOptimize(update_selected_block<3>(x, P, r, R, kVel, 1e9, false));
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_JosephUpdateSelected);

}  // namespace
}  // namespace legato
