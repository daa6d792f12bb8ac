// VO cost per frame on one core (issue target: <= 15 ms at 1024 x 1024; the paper's VO
// integration latency is 42 ms): 12 consecutive frames of Experiment 1 (trotting in the lab at
// 10 Hz), rendered once, tracked in order with the state stream's prior; the tracker restarts
// (outside the timing) when the sequence wraps.
#include <benchmark/benchmark.h>

#include <map>
#include <optional>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/sim/camera_rig.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/standing_pose.hpp"
#include "legato/sim/world.hpp"
#include "legato/vo/visual_odometry.hpp"

namespace {

using namespace legato;

struct RenderedSequence {
  sim::StereoCameraSpec spec;
  std::vector<sim::CameraFrame> frames;
  std::vector<vo::BasePosePrior> priors;
};

const RenderedSequence& sequence(int size) {
  static std::map<int, RenderedSequence> cache;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  RenderedSequence& r = cache[size];
  const auto cfg = config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  sim::Scenario sc;
  sim::make_scenario("exp1", sim::standing_height(cfg.robot, cfg.nominal_q), 0.0, sc);
  static const sim::World world(sc.world);
  sim::SimulatorSpec s;
  s.motion = sc.motion;
  s.motion.world = &world;
  s.gait = sc.gait;
  sim::imu_profile_by_name("fog", s.imu);
  sim::RobotSimulator robot(cfg.robot, cfg.nominal_q, s);
  r.spec = sim::camera_spec_for_size(size, size, 10.0);
  sim::StereoCamera camera(r.spec, world);
  for (long k = 0; r.frames.size() < 12; ++k) {
    const sim::SimSample& smp = robot.step();
    if (k < 8000 || k % 100 != 0) continue;  // walking, 10 Hz
    sim::CameraFrame f;
    sim::render_at_sample(camera, robot, cfg.robot, smp.truth, robot.time_s(), f);
    r.frames.push_back(std::move(f));
    r.priors.push_back({smp.truth.orientation, smp.truth.position});
  }
  return r;
}

void run_vo_frames(benchmark::State& state, double aperture_eigen_ratio) {
  const RenderedSequence& seq = sequence(static_cast<int>(state.range(0)));
  const vo::PinholeCamera cam{seq.spec.width, seq.spec.height, seq.spec.fx,
                              seq.spec.fy,    seq.spec.cx,     seq.spec.cy};
  vo::VoParams params;
  params.depth_noise_k = seq.spec.depth_noise_k;
  params.aperture_eigen_ratio = aperture_eigen_ratio;
  std::optional<vo::VisualOdometry> odometry;
  odometry.emplace(cam, vo::CameraMounting{seq.spec.R_base_cam, seq.spec.t_base_cam}, params);
  std::size_t i = 0;
  double inliers = 0.0, features = 0.0;
  long tracked = 0;
  std::optional<vo::VoMeasurement> m;
  for (auto _ : state) {
    if (i == seq.frames.size()) {
      state.PauseTiming();
      odometry.emplace(cam, vo::CameraMounting{seq.spec.R_base_cam, seq.spec.t_base_cam}, params);
      i = 0;
      state.ResumeTiming();
    }
    const sim::CameraFrame& f = seq.frames[i];
    const cv::Mat grey(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.grey.data()));
    const cv::Mat depth(f.height, f.width, CV_32FC1, const_cast<float*>(f.depth.data()));
    const vo::FrameReport r = odometry->process(f.capture_time_ns, grey, depth, &seq.priors[i], m);
    if (r.outcome == vo::FrameOutcome::kTracked) {
      inliers += r.inliers;
      features += r.features;
      ++tracked;
    }
    ++i;
  }
  state.counters["inliers"] = tracked > 0 ? inliers / static_cast<double>(tracked) : 0.0;
  state.counters["features"] = tracked > 0 ? features / static_cast<double>(tracked) : 0.0;
}

void BM_VoFrame(benchmark::State& state) {
  run_vo_frames(state, vo::VoParams{}.aperture_eigen_ratio);
}

/// The baseline of the same run: every match's pixel noise round (aperture_eigen_ratio 0), so
/// the detector computes no patch structure tensor.
void BM_VoFrameRoundPixelNoise(benchmark::State& state) { run_vo_frames(state, 0.0); }

}  // namespace

BENCHMARK(BM_VoFrame)->Arg(1024)->Arg(512)->MinTime(2.0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoFrameRoundPixelNoise)
    ->Arg(1024)
    ->Arg(512)
    ->MinTime(2.0)
    ->Unit(benchmark::kMillisecond);
