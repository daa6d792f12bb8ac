// legato-sim: runs a simulated HyQ through the estimator offline and reports the drift.
//
//   legato-sim run [--scenario stand-walk] [--duration S] [--imu mems|fog|both] [--seed N]
//                  [--speed M_PER_S] [--config FILE] [--json FILE] [--tum-dir DIR]
//
// The built-in scenario stands still (the estimator initialises), then trots forward at constant
// velocity. What is evaluated is the online estimate: the predicted state published at each tick.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/eval/drift.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/standing_pose.hpp"

namespace {

using namespace legato;

struct Options {
  std::string scenario = "stand-walk";
  double duration_s = 60.0;
  std::string imu = "both";
  std::uint64_t seed = 1;
  double speed = 0.4;
  std::string config = std::string(LEGATO_SOURCE_DIR) + "/config/hyq.yaml";
  std::string json;
  std::string tum_dir;
  std::string leg_errors = "all";
};

/// "all", "none", or a comma-separated list of sources: encoder, links, compliance, slips, soft.
bool leg_errors_by_name(const std::string& names, sim::LegErrors& out) {
  const sim::LegErrors all{};
  out = sim::LegErrors::none();
  if (names == "all") {
    out = all;
    return true;
  }
  if (names == "none") return true;
  std::size_t start = 0;
  while (start <= names.size()) {
    const std::size_t end = std::min(names.find(',', start), names.size());
    const std::string name = names.substr(start, end - start);
    if (name == "encoder")
      out.encoder_offset_sigma = all.encoder_offset_sigma;
    else if (name == "links")
      out.link_length_sigma = all.link_length_sigma;
    else if (name == "compliance")
      out.compliance = all.compliance;
    else if (name == "slips")
      out.slip_probability = all.slip_probability;
    else if (name == "soft")
      out.soft_fraction = all.soft_fraction;
    else
      return false;
    start = end + 1;
  }
  return true;
}

int usage(const char* why) {
  std::fprintf(
      stderr,
      "legato-sim: %s\n"
      "usage: legato-sim run [--scenario stand-walk] [--duration S] [--imu mems|fog|both]\n"
      "                      [--seed N] [--speed M_PER_S] [--config FILE] [--json FILE]\n"
      "                      [--tum-dir DIR] [--leg-errors all|none|LIST]\n",
      why);
  return 1;
}

struct RunResult {
  std::string imu;
  eval::DdtResult ddt;
  eval::DriftSummary drift;
  double velocity_rms = 0.0;
  EstimatorCounters counters;
};

double yaw_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

RunResult run_once(const config::LegatoConfig& cfg, const Options& o, const std::string& imu_name) {
  sim::SimulatorSpec s;
  s.motion.start_position = Vec3(0, 0, sim::standing_height(cfg.robot, cfg.nominal_q));
  s.motion.stand_duration_s = 3.0;
  s.motion.ramp_duration_s = 2.0;
  s.motion.forward_speed = o.speed;
  sim::imu_profile_by_name(imu_name, s.imu);
  s.joints = {1e-4, 5e-3, 0.5};  // encoder 0.1 mrad, velocity 5 mrad/s, torque 0.5 N m
  s.seed = o.seed;
  leg_errors_by_name(o.leg_errors, s.errors);
  sim::RobotSimulator simulator(cfg.robot, cfg.nominal_q, s);

  EstimatorParams p = cfg.estimator;
  p.imu.gyro_noise_density = s.imu.gyro_noise_density;
  p.imu.accel_noise_density = s.imu.accel_noise_density;
  Estimator est(cfg.robot, p);

  std::vector<eval::TrajectoryPoint> est_traj, true_traj;
  std::vector<eval::PosePoint> est_poses, true_poses;
  const long n = std::lround(o.duration_s * s.rate_hz);
  est_traj.reserve(static_cast<std::size_t>(n));
  true_traj.reserve(static_cast<std::size_t>(n));
  double sum_v2 = 0.0;
  for (long k = 0; k < n; ++k) {
    const sim::SimSample& smp = simulator.step();
    BaseStateEstimate published;
    est.tick(smp.imu, smp.joints, [&](const BaseStateEstimate& e) { published = e; });
    if (published.status != EstimatorStatus::kRunning) continue;
    est_traj.push_back({published.time_ns, published.position, yaw_of(published.orientation)});
    true_traj.push_back({smp.truth.time_ns, smp.truth.position, yaw_of(smp.truth.orientation)});
    if (k % 10 == 0) {  // 100 Hz is plenty for 10 s windows
      est_poses.push_back({published.time_ns, published.position, published.orientation});
      true_poses.push_back({smp.truth.time_ns, smp.truth.position, smp.truth.orientation});
    }
    sum_v2 += (published.velocity - smp.truth.velocity_base).squaredNorm();
  }
  RunResult r;
  r.imu = imu_name;
  r.drift = eval::drift_summary(est_traj, true_traj);
  r.ddt = eval::drift_per_distance_traveled(est_poses, true_poses);
  if (!o.tum_dir.empty()) {
    eval::write_tum(est_poses, o.tum_dir + "/estimate_" + imu_name + ".tum");
    eval::write_tum(true_poses, o.tum_dir + "/ground_truth_" + imu_name + ".tum");
  }
  r.velocity_rms = std::sqrt(sum_v2 / static_cast<double>(est_traj.size()));
  r.counters = est.counters();
  return r;
}

void write_json(const std::string& path, const std::vector<RunResult>& runs) {
  std::ofstream out(path);
  out << "{\"scenario\":\"stand-walk\",\"runs\":[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    out << (i ? "," : "") << "{\"config\":\"imu-lo\",\"imu\":\"" << r.imu << "\""
        << ",\"ddt_cm_per_m\":{\"xyz\":" << r.ddt.xyz << ",\"xy\":" << r.ddt.xy
        << ",\"x\":" << r.ddt.x << ",\"y\":" << r.ddt.y << ",\"z\":" << r.ddt.z << "}"
        << ",\"yaw_drift_deg_per_s\":" << r.ddt.yaw_drift_deg_per_s
        << ",\"ddt_windows\":" << r.ddt.windows << ",\"distance_m\":" << r.drift.distance_m
        << ",\"duration_s\":" << r.drift.duration_s
        << ",\"end_drift_cm_per_m\":" << r.drift.drift_cm_per_m
        << ",\"velocity_rms_m_per_s\":" << r.velocity_rms
        << ",\"leg_odometry_updates\":" << r.counters.lo_updates
        << ",\"leg_odometry_gated\":" << r.counters.lo_gated
        << ",\"leg_odometry_forced\":" << r.counters.lo_forced
        << ",\"feet_slip_rejected\":" << r.counters.feet_slip_rejected << "}";
  }
  out << "]}\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) != "run") return usage("the first argument must be 'run'");
  Options o;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage(("missing value for " + a).c_str());
    const std::string v = argv[++i];
    char* end = nullptr;
    if (a == "--scenario")
      o.scenario = v;
    else if (a == "--duration") {
      o.duration_s = std::strtod(v.c_str(), &end);
      if (*end || o.duration_s < 8) return usage("--duration must be a number >= 8 (seconds)");
    } else if (a == "--imu")
      o.imu = v;
    else if (a == "--seed") {
      o.seed = std::strtoull(v.c_str(), &end, 10);
      if (*end) return usage("--seed must be an integer");
    } else if (a == "--speed") {
      o.speed = std::strtod(v.c_str(), &end);
      if (*end || o.speed < 0 || o.speed > 1.0) return usage("--speed must be in [0, 1] m/s");
    } else if (a == "--config")
      o.config = v;
    else if (a == "--leg-errors")
      o.leg_errors = v;
    else if (a == "--tum-dir")
      o.tum_dir = v;
    else if (a == "--json")
      o.json = v;
    else
      return usage(("unknown option " + a).c_str());
  }
  if (o.scenario != "stand-walk") {
    return usage("only the built-in scenario 'stand-walk' exists until the simulator issue lands");
  }
  sim::LegErrors check;
  if (!leg_errors_by_name(o.leg_errors, check)) {
    return usage(
        "--leg-errors must be all, none, or a list of encoder, links, compliance, slips, soft");
  }
  std::vector<std::string> imus;
  if (o.imu == "both")
    imus = {"mems", "fog"};
  else if (o.imu == "mems" || o.imu == "fog")
    imus = {o.imu};
  else
    return usage("--imu must be mems, fog or both");

  config::LegatoConfig cfg;
  try {
    cfg = config::load_config(o.config);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "legato-sim: %s\n", e.what());
    return config::kConfigErrorExitCode;
  }

  std::vector<RunResult> runs;
  runs.reserve(imus.size());
  for (const auto& imu : imus) runs.push_back(run_once(cfg, o, imu));

  std::printf(
      "\nlegato-sim: scenario stand-walk (stand 3 s, then trot at %.2f m/s), %.0f s, seed %llu\n",
      o.speed, o.duration_s, static_cast<unsigned long long>(o.seed));
  std::printf(
      "online estimate (published predicted state) against ground truth; leg errors: %s\n\n",
      o.leg_errors.c_str());
  std::printf("DDT: paper eq. 10, 10 s windows, median; yaw drift: median absolute per second\n\n");
  std::printf(
      "| config | IMU  | DDT XYZ cm/m |    XY |     X |     Y |     Z | yaw deg/s |"
      " distance m | vel RMS cm/s |\n");
  std::printf(
      "|--------|------|-------------:|------:|------:|------:|------:|----------:|"
      "-----------:|-------------:|\n");
  for (const auto& r : runs) {
    std::printf(
        "| IMU-LO | %-4s | %12.3f | %5.3f | %5.3f | %5.3f | %5.3f | %9.5f | %10.1f | %12.3f |\n",
        r.imu.c_str(), r.ddt.xyz, r.ddt.xy, r.ddt.x, r.ddt.y, r.ddt.z, r.ddt.yaw_drift_deg_per_s,
        r.drift.distance_m, 100.0 * r.velocity_rms);
  }
  std::printf(
      "\npaper Table II (HyQ, real robot, IMU-LO): KVH 3.27 (XY 0.71, Z 3.08) cm/m, 0.019 deg/s;\n"
      "  Microstrain 3.63 (XY 0.97, Z 3.47) cm/m, 0.119 deg/s\n");
  std::printf(
      "IMU-LO-VO, IMU-LO-AICP, IMU-LO-VO-AICP: not available yet (the estimator fuses delayed "
      "corrections;\n  the VO and AICP producers and the simulated camera and LIDAR come with "
      "later issues)\n");
  std::printf(
      "note: the built-in scenario (flat floor, no arenas, no camera or LIDAR yet) with the legs'\n"
      "      error sources of docs/simulator.md; their sizes are estimates, not yet calibrated\n"
      "      against the real robot (simulator issue).\n");
  if (!o.json.empty()) {
    write_json(o.json, runs);
    std::printf("wrote %s\n", o.json.c_str());
  }
  return 0;
}
