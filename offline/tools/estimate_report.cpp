#include "estimate_report.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "legato/eval/run_output.hpp"

namespace legato::offline {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string json_escape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
    } else {
      o += c;
    }
  }
  return o;
}

/// One metrics column: the estimator's or the baseline's.
std::array<std::string, 8> metric_cells(const TrajectoryMetrics& m) {
  char b[8][64];
  std::snprintf(b[0], sizeof b[0], "%.3f cm/m (%d windows)", m.ddt.xyz, m.ddt.windows);
  std::snprintf(b[1], sizeof b[1], "%.3f / %.3f cm/m", m.ddt.xy, m.ddt.z);
  std::snprintf(b[2], sizeof b[2], "%.4f deg/s", m.ddt.yaw_drift_deg_per_s);
  std::snprintf(b[3], sizeof b[3], "%.3f cm/m", m.end_point_drift_cm_per_m);
  std::snprintf(b[4], sizeof b[4], "%.2f / %.2f cm", 100.0 * m.ate.rmse_m, 100.0 * m.ate.max_m);
  std::snprintf(b[5], sizeof b[5], "%.2f / %.2f cm", 100.0 * m.ate_yaw.rmse_m,
                100.0 * m.ate_yaw.max_m);
  std::snprintf(b[6], sizeof b[6], "%.2f cm / %.3f deg", 100.0 * m.rpe.translation_rmse_m,
                m.rpe.rotation_rmse_deg);
  std::snprintf(b[7], sizeof b[7], "%.2f m", m.distance_m);
  std::array<std::string, 8> cells;
  for (std::size_t k = 0; k < cells.size(); ++k) cells[k] = b[k];
  return cells;
}

/// The metrics as a markdown table (shared by the terminal and report.md): legato's online
/// estimate, and the naive foot-anchored odometry beside it when the dataset allows one.
std::string metrics_table(const EstimateResult& r) {
  const std::array<const char*, 8> names = {"DDT eq. 10, XYZ (median of the 10 s windows)",
                                            "DDT XY / Z",
                                            "yaw drift (median)",
                                            "end-point drift",
                                            "ATE after SE(3) alignment (RMSE / max)",
                                            "ATE after yaw + translation alignment (RMSE / max)",
                                            "RPE over 1 s (translation / rotation)",
                                            "true path length"};
  const std::array<std::string, 8> mine = metric_cells(r.metrics);
  std::array<std::string, 8> naive;
  if (r.has_baseline) naive = metric_cells(r.baseline);
  std::string t = r.has_baseline
                      ? "| metric | legato | naive odometry (reference) |\n|---|---:|---:|\n"
                      : "| metric | legato |\n|---|---:|\n";
  for (std::size_t k = 0; k < names.size(); ++k) {
    t += "| ";
    t += names[k];
    t += " | ";
    t += mine[k];
    if (r.has_baseline) {
      t += " | ";
      t += naive[k];
    }
    t += " |\n";
  }
  return t;
}

std::string summary_text(const ReportNames& n, const EstimateResult& r) {
  std::ostringstream o;
  char b[512];
  const auto& c = r.counters;
  o << "dataset " << n.dataset << " (format " << r.info.format_version << ")";
  if (!r.info.description.empty()) o << ": " << r.info.description;
  o << "\nrobot " << n.robot << " from " << n.config << ", " << n.run_config << "\n";
  std::snprintf(b, sizeof b,
                "IMU: %ld rows, %ld used; median period %.3f ms; %.1f s of data; the estimator's "
                "period %.3f ms (%s)\n",
                r.imu.rows, r.imu.used, 1e3 * r.imu_period_median_s, r.data_duration_s,
                1e3 * r.nominal_dt_s,
                r.nominal_dt_from_data ? "from the data: the config gives no nominal_dt_s"
                                       : "estimator.nominal_dt_s");
  o << b;
  std::snprintf(b, sizeof b,
                "joints: %ld rows, %ld used; held up to %.1f ms at an IMU sample; %ld IMU "
                "samples had no fresh joints\n",
                r.joints.rows, r.joints.used, 1e3 * r.max_joint_age_s, r.samples_without_joints);
  o << b;
  if (r.info.has_contacts)
    o << "contacts: " << r.contacts.rows << " rows, " << r.contacts.used << " used\n";
  const RefusalLog& f = r.refusals;
  o << "refused rows: " << f.total_rows() << " (malformed " << f.malformed << ", NaN or infinite "
    << f.non_finite << ", time not increasing " << f.time_not_increasing << ")";
  if (f.unknown_columns > 0) o << "; " << f.unknown_columns << " unknown columns ignored";
  o << "\n";
  std::snprintf(b, sizeof b,
                "IMU refused by the estimator: %llu non-finite, %llu out of range, %llu not "
                "monotonic; %llu gaps too long, %llu late\n",
                static_cast<unsigned long long>(c.imu_refused_non_finite),
                static_cast<unsigned long long>(c.imu_refused_out_of_range),
                static_cast<unsigned long long>(c.imu_refused_not_monotonic),
                static_cast<unsigned long long>(c.imu_gap_too_long),
                static_cast<unsigned long long>(c.imu_late));
  o << b;
  if (r.running_since_ns != 0) {
    std::snprintf(b, sizeof b,
                  "start-up: standing window done at +%.3f s (%llu restarts while not still); "
                  "IMU mount levelling %s",
                  1e-9 * static_cast<double>(r.running_since_ns - r.first_ns),
                  static_cast<unsigned long long>(c.init_restarts),
                  mount_levelling_name(r.mount_levelling.outcome));
    o << b;
    if (r.mount_levelling.outcome == MountLevellingOutcome::kApplied) {
      std::snprintf(b, sizeof b, " (%.3f deg)", r.mount_levelling.angle_rad * kRadToDeg);
      o << b;
    }
    o << "\n";
  } else {
    std::snprintf(b, sizeof b,
                  "start-up: the estimator never started (%llu restarts of the standing window: "
                  "the robot never stood for estimator.init.stationary_duration_s; with "
                  "init.standing imu the IMU's spread must stay within init.max_gyro_std and "
                  "init.max_accel_std, with feet every foot must stay loaded (contact probability "
                  "0.5 or more) and the gyro's within max_gyro_std)\n",
                  static_cast<unsigned long long>(c.init_restarts));
    o << b;
  }
  std::snprintf(b, sizeof b,
                "leg odometry: %llu updates, %llu gated, %llu forced, %llu with too few stance "
                "legs, %llu too fast; %llu slipping feet dropped; %llu stale and %llu non-finite "
                "leg readings\n",
                static_cast<unsigned long long>(c.lo_updates),
                static_cast<unsigned long long>(c.lo_gated),
                static_cast<unsigned long long>(c.lo_forced),
                static_cast<unsigned long long>(c.lo_too_few_stance_legs),
                static_cast<unsigned long long>(c.lo_too_fast),
                static_cast<unsigned long long>(c.feet_slip_rejected),
                static_cast<unsigned long long>(c.legs_stale),
                static_cast<unsigned long long>(c.legs_refused_non_finite));
  o << b;
  if (c.sole_updates + c.sole_gated + c.sole_rolling > 0) {
    std::snprintf(b, sizeof b,
                  "flat soles (gyro bias from the stance soles' rate): %llu updates, %llu gated, "
                  "%llu rolling soles left out\n",
                  static_cast<unsigned long long>(c.sole_updates),
                  static_cast<unsigned long long>(c.sole_gated),
                  static_cast<unsigned long long>(c.sole_rolling));
    o << b;
  }
  o << "contact (share of running ticks in stance, touchdowns):";
  for (int l = 0; l < r.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    std::snprintf(b, sizeof b, " %s %.0f %% %ld;", r.leg_names[lu].c_str(),
                  100.0 * r.stance_share[lu], r.touchdowns[lu]);
    o << b;
  }
  std::snprintf(b, sizeof b, " %llu impacts\n", static_cast<unsigned long long>(c.impacts));
  o << b;
  if (r.info.has_corrections)
    o << "corrections: " << r.corrections.read << " read (VO " << r.corrections.vo << ", AICP "
      << r.corrections.aicp << "), " << r.corrections.attached << " attached, "
      << r.corrections.refused << " refused, " << r.corrections.pending << " pending at the end; "
      << c.corrections_applied << " applied, " << c.corrections_gated << " gated\n";
  if (!n.truth_file.empty()) {
    o << "truth " << n.truth_file << ": " << r.truth.rows << " rows, " << r.truth.used << " used; "
      << r.metrics.estimate.size() << " poses evaluated";
    if (r.has_baseline)
      o << "; the naive foot-anchored odometry (the IMU's own attitude, the hardest-pressing "
           "foot held still) beside it at "
        << r.baseline.estimate.size();
    o << "\n";
  }
  std::snprintf(b, sizeof b, "%.1f s of data in %.3f s: %.0f x real time\n", r.data_duration_s,
                r.wall_s, r.realtime_factor());
  o << b;
  return o.str();
}

}  // namespace

std::string run_folder(const ReportNames& names) {
  return names.run_config == "imu-lo" ? "dataset" : "dataset-" + names.run_config;
}

void print_summary(std::FILE* out, const ReportNames& names, const EstimateResult& r) {
  std::fputs(summary_text(names, r).c_str(), out);
  if (r.has_truth) std::fputs(metrics_table(r).c_str(), out);
  for (const std::string& w : r.warnings) std::fprintf(out, "warning: %s\n", w.c_str());
}

void write_report(const std::string& out_dir, const ReportNames& names, const EstimateResult& r) {
  const std::string run = run_folder(names);
  const TrajectoryMetrics& m = r.metrics;
  eval::write_run_folder(out_dir + "/" + run, m.estimate, m.truth, m.ddt);
  {
    std::ofstream j(out_dir + "/results.json");
    j.precision(9);
    const auto& c = r.counters;
    j << "{\"scenario\":\"" << json_escape(names.dataset)
      << "\",\"duration_s\":" << r.data_duration_s << ",\"paper_reference\":false,\"robot\":\""
      << json_escape(names.robot) << "\",\"runs\":[{\"config\":\"" << names.run_config
      << "\",\"imu\":\"dataset\",\"dir\":\"" << run << "\"";
    eval::write_metrics_json(j, m.ddt, m.ate, m.rpe, m.distance_m, r.data_duration_s);
    j << ",\"ate_yaw_aligned_m\":" << m.ate_yaw.rmse_m
      << ",\"end_point_drift_cm_per_m\":" << m.end_point_drift_cm_per_m;
    if (r.has_baseline) {
      const TrajectoryMetrics& n = r.baseline;
      j << ",\"baseline_naive_odometry\":{\"poses\":" << n.estimate.size();
      eval::write_metrics_json(j, n.ddt, n.ate, n.rpe, n.distance_m, r.data_duration_s);
      j << ",\"ate_yaw_aligned_m\":" << n.ate_yaw.rmse_m
        << ",\"end_point_drift_cm_per_m\":" << n.end_point_drift_cm_per_m << "}";
    }
    j << ",\"wall_s\":" << r.wall_s << ",\"realtime_factor\":" << r.realtime_factor()
      << ",\"counters\":{\"lo_updates\":" << c.lo_updates << ",\"lo_gated\":" << c.lo_gated
      << ",\"lo_forced\":" << c.lo_forced << ",\"feet_slip_rejected\":" << c.feet_slip_rejected
      << ",\"impacts\":" << c.impacts << ",\"sole_rolling\":" << c.sole_rolling
      << ",\"sole_updates\":" << c.sole_updates << ",\"sole_gated\":" << c.sole_gated << "}"
      << ",\"mount_levelling\":{\"outcome\":\"" << mount_levelling_name(r.mount_levelling.outcome)
      << "\",\"angle_deg\":" << r.mount_levelling.angle_rad * kRadToDeg
      << ",\"feet\":" << r.mount_levelling.feet << "}"
      << ",\"samples\":{\"imu_rows\":" << r.imu.rows << ",\"imu_used\":" << r.imu.used
      << ",\"joint_rows\":" << r.joints.rows << ",\"joint_used\":" << r.joints.used
      << ",\"without_joints\":" << r.samples_without_joints << "}"
      << ",\"refused\":{\"malformed\":" << r.refusals.malformed
      << ",\"non_finite\":" << r.refusals.non_finite
      << ",\"time_not_increasing\":" << r.refusals.time_not_increasing
      << ",\"unknown_columns\":" << r.refusals.unknown_columns << "}}]}\n";
    if (!j.flush()) throw std::runtime_error("cannot write " + out_dir + "/results.json");
  }
  std::ofstream md(out_dir + "/report.md");
  md << "# legato-estimate: " << names.dataset << "\n\n"
     << "The online estimate (the state published at each IMU sample, before the leg-odometry "
        "update), against the truth `"
     << names.truth_file << "` at " << m.estimate.size()
     << " times. Made by `legato-estimate` (docs/offline.md).\n\n"
     << metrics_table(r) << "\n## Summary\n\n```\n"
     << summary_text(names, r);
  for (const std::string& w : r.warnings) md << "warning: " << w << "\n";
  md << "```\n\n## Plots\n\n![top view](top_view.png)\n\n![height](height_over_time.png)\n\n"
     << "![error over time](error_over_time.png)\n\n![DDT](ddt_histogram.png)\n\n"
     << "Files: `estimate.tum` (every tick, the estimator's own world), `" << run
     << "/estimate.tum` and `" << run
     << "/ground_truth.tum` (the evaluated times; the estimate in the truth's world), `" << run
     << "/ddt_windows.csv`, `results.json`.\n";
  if (!md.flush()) throw std::runtime_error("cannot write " + out_dir + "/report.md");
}

}  // namespace legato::offline
