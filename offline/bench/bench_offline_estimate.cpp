// legato-estimate's speed on a recorded 1 kHz HyQ minute (exp1, IMU-LO): the whole offline run
// (reading the CSV streams, assembling the samples, ticking the estimator), against the reading
// alone in the same run. The real-time factor is 60 s over the run's time.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "legato/config/load_config.hpp"
#include "legato/offline/offline_estimate.hpp"
#include "legato/sim/dataset_writer.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato {
namespace {

const config::LegatoConfig& hyq() {
  static const config::LegatoConfig cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  return cfg;
}

/// exp1's first minute, recorded once per process (IMU, joints and truth; no camera or LIDAR).
const std::string& exp1_minute() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() /
                           ("legato_bench_exp1_" + std::to_string(::getpid())))
                              .string();
    sim::Scenario sc;
    sim::make_scenario("exp1", sim::standing_height(hyq().robot, hyq().nominal_q), 0.0, sc);
    sim::DatasetOptions o;
    o.duration_s = 60.0;
    o.camera = false;
    o.lidar = false;
    sim::record_dataset(hyq().robot, hyq().nominal_q, sc, o, d);
    std::atexit([] { std::filesystem::remove_all(exp1_minute()); });
    return d;
  }();
  return dir;
}

void BM_OfflineEstimateExp1Minute(benchmark::State& state) {
  const std::string& dir = exp1_minute();
  offline::EstimateOptions o;
  o.truth_file = dir + "/ground_truth.tum";  // what legato-estimate takes by default
  double data_s = 0.0;
  for (auto _ : state) {
    const offline::EstimateResult r = offline::run_estimate(hyq(), dir, o);
    data_s = r.data_duration_s;
    benchmark::DoNotOptimize(r.metrics.ddt.xyz);
  }
  state.counters["data_s"] = data_s;
  state.counters["realtime_factor"] = benchmark::Counter(
      data_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OfflineEstimateExp1Minute)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// Baseline: the streams alone (parsing and assembly, no estimator).
void BM_OfflineReadExp1Minute(benchmark::State& state) {
  const std::string& dir = exp1_minute();
  const offline::DatasetInfo info = offline::read_dataset_info(dir);
  long n = 0;
  for (auto _ : state) {
    offline::RefusalLog log;
    offline::SampleAssembly a(hyq(), info, {}, log);
    ImuSample imu;
    JointSample joints;
    while (a.next(imu, joints)) ++n;
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_OfflineReadExp1Minute)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
}  // namespace legato
