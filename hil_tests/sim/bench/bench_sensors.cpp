// The simulated perception sensors (paper §III): a Multisense SL frame by ray casting (about 1M
// rays at 1024 x 1024) and one 1081-beam Hokuyo scan, in the industrial arena of Experiment 2.
#include <benchmark/benchmark.h>

#include "legato/sim/spinning_lidar.hpp"
#include "legato/sim/stereo_camera.hpp"

using legato::Mat3;
using legato::Vec3;
namespace sim = legato::sim;

static const sim::World& industrial() {
  static const sim::World world(sim::industrial_arena());
  return world;
}

/// The camera on a base standing 0.6 m high at the start of the arena, looking down the ramp
/// and the rock bed, turning at 0.3 rad/s (a little blur), in the bright phase.
static void BM_RenderFrame(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  sim::StereoCameraSpec spec;
  spec.width = spec.height = size;
  spec.fx = spec.fy = 580.0 * size / 1024.0;
  spec.cx = spec.cy = 0.5 * (size - 1);
  sim::StereoCamera cam(spec, industrial());
  const Mat3 R = spec.R_base_cam;
  const Vec3 p = Vec3(0.0, 0.0, 0.6) + spec.t_base_cam;
  const Vec3 omega = R.transpose() * Vec3(0.0, 0.0, 0.3);
  sim::CameraFrame frame;
  double t = 10.0;
  for (auto _ : state) {
    cam.render(R, p, omega, t, frame);
    benchmark::DoNotOptimize(frame.grey.data());
    benchmark::ClobberMemory();
    t += 0.1;
  }
  const double rays = static_cast<double>(size) * size;
  state.counters["rays/s"] =
      benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["blur_px"] = frame.blur_px;
}

// The full-size frame (1024 x 1024) and a quarter of it; a few iterations: a frame takes long.
BENCHMARK(BM_RenderFrame)->Arg(1024)->Arg(512)->Iterations(3)->Unit(benchmark::kMillisecond);

/// One 40 Hz scan of 1081 beams from a walking base (pose looked up per beam).
static void BM_LidarScan(benchmark::State& state) {
  sim::SpinningLidar lidar(sim::SpinningLidarSpec{}, industrial());
  const sim::BasePoseAt pose = [](double t, Mat3& R, Vec3& p) {
    R = legato::rpy_to_matrix(0.0, 0.0, 0.1 * t);
    p = Vec3(1.0 + 0.4 * t, 0.0, 0.6);
  };
  sim::LidarScan scan;
  double t = 0.0;
  for (auto _ : state) {
    lidar.scan(t, 0, pose, scan);
    benchmark::DoNotOptimize(scan.ranges.data());
    t += 1.0 / 40.0;
    if (t > 10.0) t = 0.0;
  }
  state.counters["beams/s"] = benchmark::Counter(static_cast<double>(scan.ranges.size()),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_LidarScan)->Unit(benchmark::kMicrosecond);
