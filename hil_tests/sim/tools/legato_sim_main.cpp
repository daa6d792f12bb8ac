// legato-sim: the simulated HyQ of the paper's experiments, through the estimator offline.
//
//   legato-sim list
//   legato-sim run    --scenario S [--duration S] [--imu mems|fog|both] [--seed N] [--speed M/S]
//                     [--config FILE] [--json FILE] [--out DIR] [--leg-errors all|none|LIST]
//                     [--no-vibration] [--configs imu-lo,imu-lo-vo] [--camera-size WxH]
//                     [--camera-rate HZ]
//   legato-sim record --scenario S --out DIR [--duration S] [--imu mems|fog] [--seed N]
//                     [--camera-size WxH] [--camera-rate HZ] [--no-camera] [--no-lidar]
//   legato-sim play   --scenario S --config FILE [--duration S] [--imu mems|fog] [--seed N]
//                     [--truth FILE] [--start-delay S] [--fault F]... [--no-vibration]
//                     [--rate HZ] [--camera-stream DIR [--camera-size WxH] [--camera-rate HZ]]
//                     [--lidar-stream DIR] [--stream-tail S] [--prepared DIR [--prepare-only]]
// (`run` and `play` take --rate HZ: the IMU and joint sample rate, 1000 by default.)
//   legato-sim hil-compare --truth FILE --estimate FILE [--json FILE]
//
// `play` puts the simulated robot on the CAN interfaces of the config's drivers: section, in real
// time and in the device protocols (the HIL rig), and with --camera-stream the camera as a live
// stream for legato-perception (legato/sim/camera_stream.hpp), with --lidar-stream the spinning
// LIDAR (legato/sim/lidar_stream.hpp) for its AICP; `hil-compare` scores what a
// controller read from legato's shared memory against that run's ground truth. `run` evaluates the
// online estimate (the state published at each tick, paper Fig. 6 right) with the paper's metrics;
// `record` writes the dataset format of docs/dataset.md.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "compare_hil.hpp"
#include "legato/config/load_config.hpp"
#include "legato/sim/dataset_writer.hpp"
#include "legato/sim/prepared_play.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/standing_pose.hpp"
#include "play_can.hpp"
#include "run_report.hpp"
#include "run_scenario.hpp"

namespace {

using namespace legato;

struct Options {
  std::string command;
  std::string scenario = "exp1";
  double duration_s = 0.0;
  std::string imu = "both";
  std::uint64_t seed = 1;
  double speed = 0.0;
  std::string config = std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml");
  std::string json;
  std::string out;
  std::string leg_errors = "all";
  bool vibration = true;
  int camera_width = 1024, camera_height = 1024;  // record; run's VO defaults to 512 x 512
  bool camera_size_given = false;
  double camera_rate = 10.0;
  std::string configs = "imu-lo,imu-lo-vo,imu-lo-aicp,imu-lo-vo-aicp";
  bool camera = true, lidar = true;
  std::string truth, estimate, camera_stream, lidar_stream, prepared;
  bool prepare_only = false;
  double start_delay_s = 0.5;
  double stream_tail_s = 0.0;
  std::vector<std::string> faults;
  double rate_hz = 1000.0;
};

/// "all", "none", or a comma-separated list of sources.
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
    if (name == "encoder") {
      out.encoder_offset_sigma = all.encoder_offset_sigma;
    } else if (name == "links") {
      out.link_length_sigma = all.link_length_sigma;
    } else if (name == "compliance") {
      out.compliance = all.compliance;
    } else if (name == "slips") {
      out.slip_probability = all.slip_probability;
    } else if (name == "soft") {
      out.soft_fraction = all.soft_fraction;
    } else if (name == "settle") {
      out.stance_settle = all.stance_settle;
    } else if (name == "imu-mount") {
      out.imu_mount_rpy = all.imu_mount_rpy;
    } else if (name == "dynamics") {
      out.joint_inertia = all.joint_inertia;
      out.joint_viscous = all.joint_viscous;
      out.joint_coulomb = all.joint_coulomb;
    } else {
      return false;
    }
    start = end + 1;
  }
  return true;
}

int usage(const std::string& why) {
  std::fprintf(
      stderr,
      "legato-sim: %s\n"
      "usage: legato-sim list\n"
      "       legato-sim run --scenario S [--duration S] [--imu mems|fog|both] [--seed N]\n"
      "                      [--speed M_PER_S] [--config FILE] [--json FILE] [--out DIR]\n"
      "                      [--leg-errors all|none|LIST] [--no-vibration]\n"
      "                      [--configs imu-lo,imu-lo-vo,imu-lo-aicp,imu-lo-vo-aicp (all)]\n"
      "                      [--camera-size WxH (512x512)]\n"
      "                      [--camera-rate HZ]\n"
      "       legato-sim record --scenario S --out DIR [--duration S] [--imu mems|fog]\n"
      "                      [--seed N] [--camera-size WxH] [--camera-rate HZ] [--no-camera]\n"
      "                      [--no-lidar]\n"
      "       legato-sim play --scenario S --config FILE [--duration S] [--imu mems|fog]\n"
      "                      [--seed N] [--truth FILE] [--start-delay S] [--fault F]...\n"
      "                      [--rate HZ]   (run takes --rate too; default 1000)\n"
      "                      [--camera-stream DIR [--camera-size WxH (512x512)]\n"
      "                      [--camera-rate HZ]] [--lidar-stream DIR] [--stream-tail S]\n"
      "                      [--prepared DIR [--prepare-only]]\n"
      "       legato-sim hil-compare --truth FILE --estimate FILE [--json FILE]\n"
      "F: imu-gap@T:D, bus-silent@T:D:BUS, bus-off@T:D:BUS, garbage@T:D:HZ, error-passive@T:D:BUS\n"
      "LIST: comma-separated of encoder, links, compliance, slips, soft, settle,\n      imu-mount, "
      "dynamics\n",
      why.c_str());
  return 1;
}

bool parse_number(const std::string& v, double& out) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return end != v.c_str() && *end == '\0' && std::isfinite(out);
}

/// Returns an error message, empty on success.
std::string parse(int argc, char** argv, Options& o) {
  if (argc < 2) return "missing command (list, run, record, play or hil-compare)";
  o.command = argv[1];
  if (o.command != "list" && o.command != "run" && o.command != "record" && o.command != "play" &&
      o.command != "hil-compare")
    return "unknown command '" + o.command + "' (list, run, record, play or hil-compare)";
  bool imu_given = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-vibration") {
      o.vibration = false;
      continue;
    }
    if (a == "--no-camera") {
      o.camera = false;
      continue;
    }
    if (a == "--no-lidar") {
      o.lidar = false;
      continue;
    }
    if (a == "--prepare-only") {
      o.prepare_only = true;
      continue;
    }
    if (i + 1 >= argc) return "missing value for " + a;
    const std::string v = argv[++i];
    double x = 0.0;
    if (a == "--scenario") {
      o.scenario = v;
    } else if (a == "--duration") {
      if (!parse_number(v, x) || x < 12.0) return "--duration must be a number >= 12 (seconds)";
      o.duration_s = x;
    } else if (a == "--imu") {
      o.imu = v;
      imu_given = true;
    } else if (a == "--seed") {
      char* end = nullptr;
      o.seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end) return "--seed must be a non-negative integer";
    } else if (a == "--speed") {
      if (!parse_number(v, x) || x <= 0 || x > 1.0) return "--speed must be in (0, 1] m/s";
      o.speed = x;
    } else if (a == "--config") {
      o.config = v;
    } else if (a == "--leg-errors") {
      o.leg_errors = v;
    } else if (a == "--rate") {
      if (!parse_number(v, x) || x < 100 || x > 4000) return "--rate must be in [100, 4000] Hz";
      o.rate_hz = x;
    } else if (a == "--truth") {
      o.truth = v;
    } else if (a == "--camera-stream") {
      o.camera_stream = v;
    } else if (a == "--lidar-stream") {
      o.lidar_stream = v;
    } else if (a == "--prepared") {
      o.prepared = v;
    } else if (a == "--stream-tail") {
      if (!parse_number(v, x) || x < 0 || x > 60) return "--stream-tail must be in [0, 60] s";
      o.stream_tail_s = x;
    } else if (a == "--estimate") {
      o.estimate = v;
    } else if (a == "--fault") {
      o.faults.push_back(v);
    } else if (a == "--start-delay") {
      if (!parse_number(v, x) || x < 0 || x > 60) return "--start-delay must be in [0, 60] s";
      o.start_delay_s = x;
    } else if (a == "--out") {
      o.out = v;
    } else if (a == "--json") {
      o.json = v;
    } else if (a == "--camera-rate") {
      if (!parse_number(v, x) || x <= 0 || x > 100) return "--camera-rate must be in (0, 100] Hz";
      o.camera_rate = x;
    } else if (a == "--camera-size") {
      int w = 0, h = 0;
      char tail = 0;
      if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 4096 ||
          h > 4096)
        return "--camera-size must be WxH with 16 <= W, H <= 4096";
      o.camera_width = w;
      o.camera_height = h;
      o.camera_size_given = true;
    } else if (a == "--configs") {
      o.configs = v;
    } else {
      return "unknown option " + a;
    }
  }
  if ((o.command == "record" || o.command == "play") && !imu_given) {
    o.imu = o.command == "play" ? "mems" : "fog";  // one IMU
  }
  return {};
}

int list_scenarios() {
  for (const auto& name : sim::scenario_names()) {
    sim::Scenario s;
    sim::make_scenario(name, 0.6, 0.0, s);
    std::printf("%-10s %s\n", name.c_str(), s.description.c_str());
  }
  return 0;
}

int hil_compare(const Options& o) {
  if (o.truth.empty() || o.estimate.empty())
    return usage("hil-compare needs --truth and --estimate");
  try {
    const tools::HilComparison c = tools::compare_hil(o.truth, o.estimate);
    std::printf(
        "hil-compare: %ld states matched of %ld (%ld while the IMU was missing), %.2f m "
        "walked\n  DDT XYZ %.3f  XY %.3f  Z %.3f cm/m, yaw drift %.5f deg/s, final error "
        "%.3f m, %d windows\n",
        c.matched, c.estimate_rows, c.imu_missing_rows, c.distance_m, c.ddt.xyz, c.ddt.xy, c.ddt.z,
        c.ddt.yaw_drift_deg_per_s, c.final_error_m, c.ddt.windows);
    if (!o.json.empty()) {
      std::FILE* f = std::fopen(o.json.c_str(), "w");
      if (f == nullptr) throw std::runtime_error("cannot write " + o.json);
      std::fprintf(f,
                   "{\"matched\": %ld, \"estimate_rows\": %ld, \"imu_missing_rows\": %ld, "
                   "\"distance_m\": %.4f, \"ddt_xyz\": %.4f, \"ddt_z\": %.4f, "
                   "\"yaw_drift_deg_per_s\": %.6f, \"final_error_m\": %.4f, \"windows\": %d}\n",
                   c.matched, c.estimate_rows, c.imu_missing_rows, c.distance_m, c.ddt.xyz, c.ddt.z,
                   c.ddt.yaw_drift_deg_per_s, c.final_error_m, c.ddt.windows);
      std::fclose(f);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legato-sim hil-compare: %s\n", e.what());
    return 1;
  }
}

int play(const config::LegatoConfig& cfg, const sim::Scenario& scenario, double duration,
         const Options& o) {
  tools::PlayOptions po;
  po.duration_s = duration;
  po.imu = o.imu;
  po.seed = o.seed;
  po.start_delay_s = o.start_delay_s;
  po.truth_csv = o.truth;
  po.vibration = o.vibration;
  po.rate_hz = o.rate_hz;
  po.camera_stream_dir = o.camera_stream;
  po.camera_width = o.camera_size_given ? o.camera_width : 512;
  po.camera_height = o.camera_size_given ? o.camera_height : 512;
  po.camera_rate_hz = o.camera_rate;
  po.lidar_stream_dir = o.lidar_stream;
  po.stream_tail_s = o.stream_tail_s;
  if (!po.lidar_stream_dir.empty() && po.lidar_stream_dir == po.camera_stream_dir)
    return usage("--lidar-stream and --camera-stream need folders of their own");
  if (o.prepare_only && o.prepared.empty()) return usage("--prepare-only needs --prepared DIR");
  for (const std::string& text : o.faults) {
    tools::PlayFault f{};
    if (const std::string why = tools::parse_play_fault(text, cfg, f); !why.empty())
      return usage(why);
    po.faults.push_back(f);
  }
  if (!o.prepared.empty()) {
    // Everything the simulated run depends on: a run prepared with any other is simulated anew.
    char key[1024];
    const int len = std::snprintf(
        key, sizeof key,
        "scenario %s speed %.17g imu %s seed %llu rate %.17g duration %.17g vibration %d "
        "camera %d %dx%d %.17g lidar %d tail %.17g config %s program %s",
        scenario.name.c_str(), o.speed, po.imu.c_str(), static_cast<unsigned long long>(po.seed),
        po.rate_hz, po.duration_s, po.vibration ? 1 : 0, po.camera_stream_dir.empty() ? 0 : 1,
        po.camera_width, po.camera_height, po.camera_rate_hz, po.lidar_stream_dir.empty() ? 0 : 1,
        po.stream_tail_s, sim::file_digest(o.config, true).c_str(),
        sim::file_digest("/proc/self/exe", false).c_str());
    if (len < 0 || static_cast<std::size_t>(len) >= sizeof key)
      return usage("--prepared: the scenario's name is too long for the key");
    po.prepared_dir = o.prepared;
    po.prepared_key = key;
    po.prepare_only = o.prepare_only;
  }
  const tools::PlayResult r = tools::play_can(cfg, scenario, po);
  if (!po.prepared_dir.empty()) {
    if (r.prepared_loaded)
      std::printf("legato-sim play: the run prepared in %s loaded\n", po.prepared_dir.c_str());
    else
      std::printf("legato-sim play: %s; simulated (%.1f s) and saved there\n",
                  r.prepared_why.c_str(), r.render_s);
  }
  if (po.prepare_only) return 0;
  std::printf(
      "legato-sim play: %s %.0f s (%.2f m), %ld samples, %ld frames sent (%ld garbage), "
      "%ld send failures, %ld late ticks (max %.2f ms)\n",
      scenario.name.c_str(), duration, r.distance_m, r.samples, r.frames_sent, r.garbage_sent,
      r.send_failures, r.late_ticks, r.max_lateness_ms);
  if (!po.camera_stream_dir.empty())
    std::printf("legato-sim play: camera stream %s: %ld frames published (%s ahead in %.1f s)\n",
                po.camera_stream_dir.c_str(), r.camera_frames,
                r.prepared_loaded ? "loaded" : "simulated and rendered", r.render_s);
  if (!po.lidar_stream_dir.empty())
    std::printf("legato-sim play: LIDAR stream %s: %ld lines published\n",
                po.lidar_stream_dir.c_str(), r.lidar_lines);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const std::string why = parse(argc, argv, o); !why.empty()) return usage(why);
  if (o.command == "list") return list_scenarios();
  if (o.command == "hil-compare") return hil_compare(o);

  sim::LegErrors errors;
  if (!leg_errors_by_name(o.leg_errors, errors))
    return usage("--leg-errors must be all, none, or a list of known sources");
  if (o.command == "play" && o.duration_s == 0.0) o.duration_s = 30.0;
  std::vector<std::string> imus;
  if (o.imu == "both" && o.command == "run")
    imus = {"mems", "fog"};
  else if (o.imu == "mems" || o.imu == "fog")
    imus = {o.imu};
  else
    return usage("--imu must be mems, fog" + std::string(o.command == "run" ? " or both" : ""));

  config::LegatoConfig cfg;
  try {
    cfg = config::load_config(o.config);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "legato-sim: %s\n", e.what());
    return config::kConfigErrorExitCode;
  }
  sim::Scenario scenario;
  const double height = sim::standing_height(cfg.robot, cfg.nominal_q);
  if (!sim::make_scenario(o.scenario, height, o.speed, scenario)) {
    std::string names;
    for (const auto& n : sim::scenario_names()) names += (names.empty() ? "" : ", ") + n;
    return usage("unknown scenario '" + o.scenario + "' (" + names + ")");
  }
  const double duration =
      o.duration_s > 0.0 ? std::min(o.duration_s, scenario.duration_s) : scenario.duration_s;

  try {
    if (o.command == "record") {
      if (o.out.empty()) return usage("record needs --out DIR");
      sim::DatasetOptions d;
      d.duration_s = duration;
      d.seed = o.seed;
      d.imu = imus.front();
      d.errors = errors;
      d.vibration = o.vibration;
      d.camera = o.camera;
      d.lidar = o.lidar;
      d.camera_width = o.camera_width;
      d.camera_height = o.camera_height;
      d.camera_rate_hz = o.camera_rate;
      const sim::DatasetSummary s =
          sim::record_dataset(cfg.robot, cfg.nominal_q, scenario, d, o.out);
      std::printf(
          "legato-sim: recorded %s (%.0f s) to %s: %ld IMU/joint samples, %ld camera frames "
          "(%.2f s each), %ld LIDAR scans (%.2f ms each); %.1f s wall\n",
          scenario.name.c_str(), duration, o.out.c_str(), s.imu_samples, s.camera_frames,
          s.camera_frames ? s.render_s / static_cast<double>(s.camera_frames) : 0.0, s.lidar_scans,
          s.lidar_scans ? 1e3 * s.lidar_s / static_cast<double>(s.lidar_scans) : 0.0, s.wall_s);
      return 0;
    }

    if (o.command == "play") return play(cfg, scenario, duration, o);

    tools::RunOptions ro;
    ro.duration_s = duration;
    ro.seed = o.seed;
    ro.errors = errors;
    ro.vibration = o.vibration;
    ro.rate_hz = o.rate_hz;
    ro.camera_width = o.camera_size_given ? o.camera_width : 512;
    ro.camera_height = o.camera_size_given ? o.camera_height : 512;
    ro.camera_rate_hz = o.camera_rate;
    std::vector<tools::RunSpec> specs;
    for (std::size_t start = 0; start <= o.configs.size();) {
      const std::size_t end = std::min(o.configs.find(',', start), o.configs.size());
      const std::string c = o.configs.substr(start, end - start);
      if (!tools::is_known_config(c))
        return usage("--configs takes imu-lo, imu-lo-vo, imu-lo-aicp and imu-lo-vo-aicp, got '" +
                     c + "'");
      for (const auto& imu : imus) specs.push_back({imu, c});
      start = end + 1;
    }
    const std::vector<tools::RunResult> runs = tools::run_scenarios(cfg, scenario, specs, ro);
    tools::ReportContext ctx{&scenario, duration, o.seed, o.leg_errors};
    std::printf("\n");
    tools::print_tables(stdout, ctx, runs);
    if (!o.out.empty()) {
      std::filesystem::create_directories(o.out);
      for (const auto& r : runs) tools::write_run_files(o.out, ctx, r);
      tools::write_json(o.out + "/results.json", ctx, runs);
      tools::write_report_md(o.out, ctx, runs);
      std::printf("\nwrote %s/results.json, %s/report.md and per-IMU trajectories\n", o.out.c_str(),
                  o.out.c_str());
    }
    if (!o.json.empty()) {
      tools::write_json(o.json, ctx, runs);
      std::printf("wrote %s\n", o.json.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legato-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
