// legato-estimate: a recorded robot log (docs/dataset.md) through the estimator, offline.
//
//   legato-estimate --config ROBOT.yaml --dataset DIR --out OUT [--truth FILE | --no-truth]
//                   [--max-joint-age S] [--refilter-budget B] [--no-plots] [--quiet]
//
// The same Estimator as the `legato` binary, ticked by the log's IMU samples with the config's
// re-filtering budget. Writes OUT/estimate.tum (the online estimate at every tick) and, with a
// truth, OUT/report.md, OUT/results.json, the run folder and PNG plots (docs/offline.md).
// Exit codes: 0 done, 1 usage, 2 config or dataset error, 3 no estimate (the estimator never
// started), 4 output not written.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "estimate_report.hpp"
#include "legato/config/robot_config.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/offline/offline_estimate.hpp"

namespace {

void usage(std::FILE* f) {
  std::fprintf(
      f,
      "usage: legato-estimate --config ROBOT.yaml --dataset DIR --out OUT\n"
      "                       [--truth FILE | --no-truth] [--max-joint-age S]\n"
      "                       [--refilter-budget B] [--no-plots] [--quiet]\n"
      "  --dataset DIR   a legato dataset (docs/dataset.md; legato-import makes one from a ROS\n"
      "                  bag or a CSV)\n"
      "  --truth FILE    TUM or CSV ground truth (default: the dataset's ground_truth.tum/.csv)\n"
      "  --max-joint-age S  a joint row older than S at an IMU sample makes the legs stale\n"
      "                  (default 2.5 joint periods)\n"
      "  --refilter-budget B  re-filtering steps per tick (default: the config's B)\n"
      "  --no-plots      skip the PNG plots (python3 with matplotlib draws them)\n"
      "  --quiet         no refusal messages and no progress, only the summary\n"
      "exit: 0 done, 1 usage, 2 config or dataset error, 3 no estimate, 4 output error\n");
}

/// plot_run.py beside the build's sources or in the installed share folder.
std::string plot_script() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/legato/plot_run.py";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
#ifdef LEGATO_PLOT_SCRIPT
  if (fs::is_regular_file(LEGATO_PLOT_SCRIPT, ec)) return LEGATO_PLOT_SCRIPT;
#endif
  return {};
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legato;
  std::string config_path, dataset, out_dir, truth;
  bool no_truth = false, plots = true, quiet = false;
  offline::EstimateOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "legato-estimate: %s needs a value\n", name);
        usage(stderr);
        std::exit(1);
      }
      return argv[++i];
    };
    auto number = [&](const char* name) {
      const std::string v = value(name);
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(d > 0.0 && d < 1e6)) {
        std::fprintf(stderr, "legato-estimate: %s: '%s' is not a positive number\n", name,
                     v.c_str());
        std::exit(1);
      }
      return d;
    };
    if (a == "--config") {
      config_path = value("--config");
    } else if (a == "--dataset") {
      dataset = value("--dataset");
    } else if (a == "--out") {
      out_dir = value("--out");
    } else if (a == "--truth") {
      truth = value("--truth");
    } else if (a == "--no-truth") {
      no_truth = true;
    } else if (a == "--max-joint-age") {
      options.assembly.max_joint_age_s = number("--max-joint-age");
    } else if (a == "--refilter-budget") {
      // As corrections.max_refilter_steps_per_tick: a whole number of steps, at least 2.
      const double b = number("--refilter-budget");
      if (b != std::floor(b) || b < 2.0) {
        std::fprintf(stderr, "legato-estimate: --refilter-budget: a whole number >= 2\n");
        return 1;
      }
      options.refilter_budget = static_cast<int>(b);
    } else if (a == "--no-plots") {
      plots = false;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else {
      std::fprintf(stderr, "legato-estimate: unknown argument '%s'\n", a.c_str());
      usage(stderr);
      return 1;
    }
  }
  if (config_path.empty() || dataset.empty() || out_dir.empty()) {
    std::fprintf(stderr, "legato-estimate: --config, --dataset and --out are required\n");
    usage(stderr);
    return 1;
  }
  if (no_truth && !truth.empty()) {
    std::fprintf(stderr, "legato-estimate: --truth and --no-truth exclude each other\n");
    return 1;
  }

  config::RobotConfig robot;
  try {
    robot = config::load_robot_config(config_path);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "legato-estimate: %s\n", e.what());
    return config::kConfigErrorExitCode;
  }
  offline::ReportNames names;
  names.dataset = dataset;
  names.config = config_path;
  names.robot = robot.robot_name;
  try {
    const offline::DatasetInfo info = offline::read_dataset_info(dataset);
    if (truth.empty() && !no_truth) truth = info.truth_file;
  } catch (const offline::DatasetError& e) {
    std::fprintf(stderr, "legato-estimate: %s\n", e.what());
    return 2;
  }
  names.truth_file = truth;
  options.truth_file = truth;

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "legato-estimate: cannot create %s: %s\n", out_dir.c_str(),
                 ec.message().c_str());
    return 4;
  }
  const bool terminal = isatty(STDERR_FILENO) == 1 && !quiet;
  bool progress_shown = false;
  long refusals_printed = 0;
  if (!quiet) {
    options.on_refusal = [&](const std::string& m) {
      if (++refusals_printed <= 20) {
        std::fprintf(stderr, "%slegato-estimate: refused: %s\n", progress_shown ? "\n" : "",
                     m.c_str());
        progress_shown = false;
      } else if (refusals_printed == 21) {
        std::fprintf(stderr, "legato-estimate: further refusals are counted, not printed\n");
      }
    };
  }
  if (terminal) {
    options.on_progress = [&](double f) {
      std::fprintf(stderr, "\rlegato-estimate: %3.0f %% of the IMU stream", 100.0 * f);
      progress_shown = true;
    };
  }
  std::unique_ptr<eval::TumWriter> tum;
  offline::EstimateResult result;
  try {
    tum = std::make_unique<eval::TumWriter>(out_dir + "/estimate.tum");
    options.on_published = [&](const BaseStateEstimate& e) {
      if (e.status == EstimatorStatus::kRunning) tum->write(e.time_ns, e.position, e.orientation);
    };
    result = offline::run_estimate(robot, dataset, options);
    tum->close();
  } catch (const offline::DatasetError& e) {
    std::fprintf(stderr, "%slegato-estimate: %s\n", progress_shown ? "\n" : "", e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%slegato-estimate: %s\n", progress_shown ? "\n" : "", e.what());
    return 4;
  }
  if (progress_shown) std::fprintf(stderr, "\n");
  // The configuration's name as legato-sim run gives it (imu-lo, imu-lo-vo, imu-lo-aicp, ...).
  names.run_config = std::string("imu-lo") + (result.corrections.vo > 0 ? "-vo" : "") +
                     (result.corrections.aicp > 0 ? "-aicp" : "");
  offline::print_summary(stdout, names, result);
  if (result.running_since_ns == 0) {
    std::fprintf(stderr,
                 "legato-estimate: no estimate: the estimator never started (%ld IMU samples "
                 "used; see start-up above)\n",
                 result.imu.used);
    return 3;
  }
  if (!truth.empty() && !result.has_truth) {
    std::fprintf(stderr,
                 "legato-estimate: warning: the truth %s does not overlap the estimate in time; "
                 "no report\n",
                 truth.c_str());
  }
  if (result.has_truth) {
    try {
      offline::write_report(out_dir, names, result);
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "legato-estimate: %s\n", e.what());
      return 4;
    }
    std::printf("report: %s/report.md\n", out_dir.c_str());
    const std::string script = plot_script();
    const char* python = std::getenv("LEGATO_PYTHON");
    if (plots && !script.empty()) {
      const std::string cmd = shell_quote(python ? python : "/usr/bin/python3") + " " +
                              shell_quote(script) + " " + shell_quote(out_dir) + " >/dev/null";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "legato-estimate: warning: the plots were not drawn (%s)\n",
                     cmd.c_str());
      else
        std::printf(
            "plots: %s/top_view.png, height_over_time.png, error_over_time.png, "
            "ddt_histogram.png\n",
            out_dir.c_str());
    } else if (plots) {
      std::fprintf(stderr, "legato-estimate: warning: plot_run.py not found; no plots\n");
    }
  }
  return 0;
}
