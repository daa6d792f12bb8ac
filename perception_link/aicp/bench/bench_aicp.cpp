// AICP cost per alignment on one core (issue target: <= 150 ms; the paper's AICP: ~600 ms): one
// 6 s Hokuyo sweep (a spindle half-revolution at 5 RPM, 240 line scans of 1081 beams) of Log 1's
// industrial area, accumulated with the true poses, aligned to the sweep before it from a guess
// 5 cm and 0.5 deg off. Reports the overlap and the ICP iterations.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <numbers>
#include <optional>

#include "legato/aicp/aicp_registrar.hpp"
#include "legato/aicp/scan_accumulator.hpp"
#include "legato/config/load_config.hpp"
#include "legato/sim/base_motion.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/spinning_lidar.hpp"
#include "legato/sim/standing_pose.hpp"
#include "legato/sim/world.hpp"

namespace {

using namespace legato;

struct Sweeps {
  aicp::LidarGeometry geometry;
  std::vector<aicp::Reading> readings;  // consecutive half-revolutions
};

const Sweeps& sweeps() {
  static std::optional<Sweeps> cache;
  if (cache) return *cache;
  cache.emplace();
  const auto cfg = config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  sim::Scenario sc;
  sim::make_scenario("log1", sim::standing_height(cfg.robot, cfg.nominal_q), 0.0, sc);
  static const sim::World world(sc.world);
  sc.motion.world = &world;
  const sim::BaseMotion motion(sc.motion);
  sim::SpinningLidarSpec spec;
  spec.spindle_rpm = sc.lidar_rpm;  // 5 RPM: a half-revolution in 6 s
  sim::SpinningLidar lidar(spec, world);
  Sweeps& s = *cache;
  s.geometry.beams = spec.beams;
  s.geometry.fov_rad = spec.fov_rad;
  s.geometry.t_base_spindle = spec.t_base_spindle;
  const sim::BasePoseAt pose_at = [&motion](double t, Mat3& R, Vec3& p) {
    const sim::BasePose bp = motion.pose(t);
    R = bp.rotation;
    p = bp.position;
  };
  const aicp::PoseLookup truth = [&motion](std::int64_t t_ns, Mat3& R, Vec3& p) {
    const sim::BasePose bp = motion.pose(static_cast<double>(t_ns) * 1e-9);
    R = bp.rotation;
    p = bp.position;
    return true;
  };
  aicp::ScanAccumulator acc(s.geometry, aicp::AicpParams{});
  sim::LidarScan scan;
  std::string why;
  for (int k = 0; s.readings.size() < 2; ++k) {
    const double t = 20.0 + k / spec.scan_rate_hz;  // walking
    lidar.scan(t, 0, pose_at, scan);
    aicp::LineScan line{scan.start_time_ns, scan.beam_period_ns, scan.spindle_angle_start,
                        scan.spindle_rate, scan.ranges};
    if (acc.add(line, truth, why) == aicp::LineResult::kCompleted) s.readings.push_back(acc.take());
  }
  // The second sweep as the estimator would place it: 5 cm and 0.5 deg off.
  aicp::Reading& r = s.readings[1];
  const Mat3 R_err =
      Eigen::AngleAxisd(0.5 * std::numbers::pi / 180.0, Vec3(0.3, 0.2, 0.9).normalized())
          .toRotationMatrix();
  const Vec3 t_err(0.03, -0.03, 0.025);
  for (auto& p : r.points->points) {
    const Vec3 q = R_err * p.getVector3fMap().cast<double>() + t_err;
    p.getVector3fMap() = q.cast<float>();
  }
  r.R_w_b = R_err * r.R_w_b;
  r.p_w_b = R_err * r.p_w_b + t_err;
  return s;
}

void run_alignment(benchmark::State& state, const aicp::AicpParams& params) {
  const Sweeps& s = sweeps();
  aicp::AicpRegistrar registrar(s.geometry, params);
  registrar.process(s.readings[0]);  // the reference
  aicp::AicpResult last;
  for (auto _ : state) {
    last = registrar.process(s.readings[1]);
    benchmark::DoNotOptimize(last);
  }
  state.counters["overlap"] = last.overlap;
  state.counters["iterations"] = last.iterations;
  state.counters["points"] = last.points;
  state.counters["aligned"] = last.outcome == aicp::AicpOutcome::kAligned ? 1 : 0;
  state.counters["beams"] = static_cast<double>(s.readings[1].points->size());
}
void BM_AicpAlignment(benchmark::State& state) { run_alignment(state, aicp::AicpParams{}); }
BENCHMARK(BM_AicpAlignment)->Unit(benchmark::kMillisecond)->MinTime(2.0);

/// The baseline of the same run: Omega by the reference's cells alone, without the facing test
/// (overlap.hpp).
void BM_AicpAlignmentOverlapByCellsAlone(benchmark::State& state) {
  aicp::AicpParams params;
  params.overlap_facing_sensor = false;
  run_alignment(state, params);
}
BENCHMARK(BM_AicpAlignmentOverlapByCellsAlone)->Unit(benchmark::kMillisecond)->MinTime(2.0);

/// The baseline of the same run for the reference's surfaces: the reference as measured
/// (AicpParams::reference_plane_max_variation 0).
void BM_AicpAlignmentReferenceAsMeasured(benchmark::State& state) {
  aicp::AicpParams params;
  params.reference_plane_max_variation = 0.0;
  run_alignment(state, params);
}
BENCHMARK(BM_AicpAlignmentReferenceAsMeasured)->Unit(benchmark::kMillisecond)->MinTime(2.0);

/// A sweep becoming the reference (a keyframe, a forced update): voxel grid, normals, the points
/// moved onto their local planes, the kd-tree and the occupancy cells. Its baseline in the same
/// run: the same without moving the points.
void run_reference(benchmark::State& state, const aicp::AicpParams& params) {
  const Sweeps& s = sweeps();
  aicp::AicpResult last;
  for (auto _ : state) {
    aicp::AicpRegistrar registrar(s.geometry, params);
    last = registrar.process(s.readings[0]);
    benchmark::DoNotOptimize(last);
  }
  state.counters["points"] = last.points;
  state.counters["set"] = last.outcome == aicp::AicpOutcome::kReferenceSet ? 1 : 0;
}
void BM_AicpReferenceSet(benchmark::State& state) { run_reference(state, aicp::AicpParams{}); }
BENCHMARK(BM_AicpReferenceSet)->Unit(benchmark::kMillisecond)->MinTime(2.0);
void BM_AicpReferenceSetAsMeasured(benchmark::State& state) {
  aicp::AicpParams params;
  params.reference_plane_max_variation = 0.0;
  run_reference(state, params);
}
BENCHMARK(BM_AicpReferenceSetAsMeasured)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
