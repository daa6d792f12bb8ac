#include "run_report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "legato/eval/run_output.hpp"

namespace legato::tools {
namespace {

// Paper Table II (Experiment 1, HyQ): DDT XYZ, XY, X, Y, Z in cm/m and median yaw drift deg/s.
constexpr double kNoFigure = std::numeric_limits<double>::quiet_NaN();
struct PaperRow {
  const char* config;
  const char* imu;
  double xyz, xy, x, y, z, yaw;
};
constexpr PaperRow kTableII[] = {
    {"imu-lo", "fog", 3.27, 0.71, 0.42, 0.41, 3.08, 0.019},
    {"imu-lo-vo", "fog", 1.67, 0.80, 0.48, 0.43, 1.30, 0.021},
    {"imu-lo-aicp", "fog", 0.89, 0.66, 0.35, 0.41, 0.42, 0.014},
    {"imu-lo-vo-aicp", "fog", 0.72, 0.56, 0.32, 0.30, 0.31, 0.014},
    {"imu-lo", "mems", 3.63, 0.97, 0.70, 0.53, 3.47, 0.119},
    // Table II has no IMU-LO-VO or IMU-LO-AICP row for the Microstrain: NaN prints as "—".
    {"imu-lo-vo", "mems", kNoFigure, kNoFigure, kNoFigure, kNoFigure, kNoFigure, kNoFigure},
    {"imu-lo-aicp", "mems", kNoFigure, kNoFigure, kNoFigure, kNoFigure, kNoFigure, kNoFigure},
    {"imu-lo-vo-aicp", "mems", 0.78, 0.58, 0.35, 0.31, 0.36, 0.016},
};

const char* pretty_config(const std::string& c) {
  if (c == "imu-lo") return "IMU-LO";
  if (c == "imu-lo-vo") return "IMU-LO-VO";
  if (c == "imu-lo-aicp") return "IMU-LO-AICP";
  if (c == "imu-lo-vo-aicp") return "IMU-LO-VO-AICP";
  return c.c_str();
}

const char* pending_reason(const std::string&) { return "not run (--configs)"; }

/// " (paper)" after our figure, or " (—)" where Table II has none.
void print_paper(std::FILE* out, double v, int decimals) {
  if (std::isnan(v)) {
    std::fprintf(out, " (—)");
  } else {
    std::fprintf(out, " (%.*f)", decimals, v);
  }
}

const RunResult* find_run(const std::vector<RunResult>& runs, const std::string& config,
                          const std::string& imu) {
  for (const auto& r : runs)
    if (r.config == config && r.imu == imu) return &r;
  return nullptr;
}

bool is_experiment1(const ReportContext& ctx) { return ctx.scenario->name == "exp1"; }

}  // namespace

void print_tables(std::FILE* out, const ReportContext& ctx, const std::vector<RunResult>& runs) {
  const sim::Scenario& sc = *ctx.scenario;
  std::fprintf(out, "## %s, %.0f s simulated, seed %llu, leg errors: %s\n\n", sc.name.c_str(),
               ctx.duration_s, static_cast<unsigned long long>(ctx.seed), ctx.leg_errors.c_str());
  std::fprintf(out, "%s\n\n", sc.description.c_str());
  std::fprintf(out,
               "Online estimate (the state published at each tick) against ground truth. DDT: "
               "paper eq. 10, 10 s windows, median (cm/m); yaw: median absolute yaw drift "
               "(deg/s).\n");
  const bool exp1 = is_experiment1(ctx);
  if (exp1) {
    std::fprintf(out, "Each cell: ours (paper Table II, real HyQ).\n\n");
  } else {
    std::fprintf(out, "Table II is Experiment 1; for this run only our figures are given.\n\n");
  }
  std::fprintf(out, "| IMU | sensors | DDT XYZ | XY | X | Y | Z | yaw deg/s |\n");
  std::fprintf(out, "|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const char* imu : {"fog", "mems"}) {
    bool any_run = false;
    for (const auto& r : runs) any_run = any_run || r.imu == imu;
    if (!any_run) continue;
    const char* imu_name = std::string(imu) == "fog" ? "KVH 1775 FOG" : "Microstrain GX4-25";
    for (const PaperRow& row : kTableII) {
      if (std::string(row.imu) != imu) continue;
      const RunResult* r = find_run(runs, row.config, imu);
      if (r == nullptr) {
        std::fprintf(out, "| %s | %s: %s |", imu_name, pretty_config(row.config),
                     pending_reason(row.config));
      } else {
        std::fprintf(out, "| %s | %s |", imu_name, pretty_config(row.config));
      }
      const double paper[6] = {row.xyz, row.xy, row.x, row.y, row.z, row.yaw};
      if (r == nullptr) {
        for (int i = 0; i < 6; ++i) {
          std::fprintf(out, " —");
          if (exp1) print_paper(out, paper[i], i == 5 ? 3 : 2);
          std::fprintf(out, " |");
        }
        std::fprintf(out, "\n");
        continue;
      }
      const double ours[6] = {r->ddt.xyz, r->ddt.xy, r->ddt.x,
                              r->ddt.y,   r->ddt.z,  r->ddt.yaw_drift_deg_per_s};
      for (int i = 0; i < 6; ++i) {
        if (i == 5)
          std::fprintf(out, " %.4f", ours[i]);
        else
          std::fprintf(out, " %.2f", ours[i]);
        if (exp1) print_paper(out, paper[i], i == 5 ? 3 : 2);
        std::fprintf(out, " |");
      }
      std::fprintf(out, "\n");
    }
  }
  std::fprintf(out,
               "\n| IMU | sensors | distance m | ATE m | RPE 1 s cm | RPE 1 s deg |"
               " eq. 11 median m / deg | eq. 11 final m / deg | eq. 11 in the truth's world, "
               "median m / deg |"
               " vel RMS cm/s | real-time factor |\n");
  std::fprintf(out, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& r : runs) {
    // Slower than 10x (rendering and VO, or a loaded machine): two decimals, not "0x".
    const double realtime = r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0;
    std::fprintf(out,
                 "| %s | %s | %.1f | %.3f | %.2f | %.3f | %.3f / %.2f | %.3f / %.2f | %.3f / %.2f |"
                 " %.2f | %.*fx |\n",
                 r.imu.c_str(), pretty_config(r.config), r.distance_m, r.ate.rmse_m,
                 100.0 * r.rpe.translation_rmse_m, r.rpe.rotation_rmse_deg,
                 r.eq11.translation_median_m, r.eq11.rotation_median_deg,
                 r.eq11.translation_final_m, r.eq11.rotation_final_deg,
                 r.eq11_truth_world.translation_median_m, r.eq11_truth_world.rotation_median_deg,
                 100.0 * r.velocity_rms, realtime < 10.0 ? 2 : 0, realtime);
  }
  std::fprintf(out,
               "\neq. 11: dT = T_e T_c^-1 at every full laser sweep (%.1f s at %.0f RPM), T_c from "
               "the ground truth, in the frame the first sweep fixes (as the paper's prior map: "
               "the estimate turned and moved onto the truth there; that sweep left out); in the "
               "truth's world, the estimate turned about the vertical and moved onto the truth at "
               "the start. Real-time factor: simulated / wall-clock seconds of the whole "
               "pass (simulation, estimation and, with IMU-LO-VO, rendering and VO), shared by "
               "its runs.\n",
               30.0 / sc.lidar_rpm, sc.lidar_rpm);
  for (const auto& r : runs) {
    const auto& c = r.counters;
    std::fprintf(out,
                 "counters %s: leg-odometry updates %llu, gated %llu, forced %llu, feet dropped "
                 "as slipping %llu, impacts %llu\n",
                 r.imu.c_str(), static_cast<unsigned long long>(c.lo_updates),
                 static_cast<unsigned long long>(c.lo_gated),
                 static_cast<unsigned long long>(c.lo_forced),
                 static_cast<unsigned long long>(c.feet_slip_rejected),
                 static_cast<unsigned long long>(c.impacts));
  }
  for (const auto& r : runs) {
    const MountLevelling& m = r.mount_levelling;
    std::fprintf(out, "IMU mount %s: %s", r.imu.c_str(), mount_levelling_name(m.outcome));
    if (m.outcome != MountLevellingOutcome::kOff)
      std::fprintf(out, " (feet plane %.2f deg from gravity, %d feet)", m.angle_rad * 180.0 / M_PI,
                   m.feet);
    std::fprintf(out, "; base tilt from the truth after start-up %.2f deg\n",
                 r.tilt_after_init_deg);
  }
  for (const auto& r : runs) {
    if (r.vo.frames == 0) continue;
    // The estimator counts the gated corrections of all sources: with AICP they are not the VO's.
    const auto gated_count = static_cast<unsigned long long>(r.counters.corrections_gated);
    char gated_text[96];
    if (config_uses_aicp(r.config))
      std::snprintf(gated_text, sizeof gated_text,
                    "the estimator gated %llu corrections, VO and AICP together", gated_count);
    else
      std::snprintf(gated_text, sizeof gated_text, "%llu of them gated by the Mahalanobis test",
                    gated_count);
    std::fprintf(out,
                 "VO %s %s: %ld frames, %ld tracked, %ld failed (dark %ld, blurred %ld, no depth "
                 "%ld, too few features %ld, too few inliers %ld, high reprojection %ld), %ld "
                 "windows sent, %ld attached (%s), %ld refused by the estimator, %ld "
                 "still in flight at the end; %.0f inliers per frame, %.1f ms per frame; "
                 "corrections moved the published position by %.2f cm on average\n",
                 r.imu.c_str(), pretty_config(r.config), r.vo.frames, r.vo.tracked, r.vo.failed,
                 r.vo.dark, r.vo.blurred, r.vo.no_depth, r.vo.too_few_features,
                 r.vo.too_few_inliers, r.vo.high_reprojection, r.vo.windows, r.vo.attached,
                 gated_text, r.vo.refused, r.vo.pending, r.vo.mean_inliers, r.vo.vo_ms_per_frame,
                 100.0 * r.correction_magnitude_m);
  }
  for (const auto& r : runs) {
    const AicpRunStatistics& a = r.aicp;
    if (a.sweeps == 0) continue;
    std::fprintf(out,
                 "AICP %s %s: %ld sweeps, %ld aligned (%ld in part; overlap %.2f mean, %.2f lowest "
                 "aligned; "
                 "%.1f iterations, %.0f ms per alignment), %ld became the reference, %ld updates "
                 "to the last aligned sweep, %ld keyframes, %ld returns to a kept one, refused: "
                 "%ld by eq. 7-9, %ld degenerate, %ld without "
                 "matches, %ld too small; %ld attached, %ld refused by the estimator, %ld still "
                 "in flight; the ICP moved the estimator's pose by %.2f cm on average; the "
                 "estimator applied %llu corrections and gated %llu (VO and AICP together)\n",
                 r.imu.c_str(), pretty_config(r.config), a.sweeps, a.aligned, a.partial,
                 a.mean_overlap, a.min_overlap_aligned, a.mean_iterations, a.ms_per_alignment,
                 a.references, a.forced_updates, a.keyframes, a.returns, a.residual_high,
                 a.degenerate, a.no_matches, a.too_few_points, a.attached, a.refused, a.pending,
                 100.0 * a.mean_correction_m,
                 static_cast<unsigned long long>(r.counters.corrections_applied),
                 static_cast<unsigned long long>(r.counters.corrections_gated));
  }
}

std::string run_dir_name(const RunResult& r) {
  return r.config == "imu-lo" ? r.imu : r.imu + "-" + r.config;
}

void write_json(const std::string& path, const ReportContext& ctx,
                const std::vector<RunResult>& runs) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(9);
  out << "{\"scenario\":\"" << ctx.scenario->name << "\",\"duration_s\":" << ctx.duration_s
      << ",\"seed\":" << ctx.seed << ",\"leg_errors\":\"" << ctx.leg_errors << "\",\"runs\":[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const auto& c = r.counters;
    out << (i ? "," : "") << "{\"config\":\"" << r.config << "\",\"imu\":\"" << r.imu << "\"";
    eval::write_metrics_json(out, r.ddt, r.ate, r.rpe, r.distance_m, r.duration_s);
    out << ",\"eq11\":{\"count\":" << r.eq11.count
        << ",\"translation_median_m\":" << r.eq11.translation_median_m
        << ",\"translation_max_m\":" << r.eq11.translation_max_m
        << ",\"translation_final_m\":" << r.eq11.translation_final_m
        << ",\"rotation_median_deg\":" << r.eq11.rotation_median_deg
        << ",\"rotation_max_deg\":" << r.eq11.rotation_max_deg
        << ",\"rotation_final_deg\":" << r.eq11.rotation_final_deg << "}"
        << ",\"eq11_truth_world\":{\"count\":" << r.eq11_truth_world.count
        << ",\"translation_median_m\":" << r.eq11_truth_world.translation_median_m
        << ",\"translation_final_m\":" << r.eq11_truth_world.translation_final_m
        << ",\"rotation_median_deg\":" << r.eq11_truth_world.rotation_median_deg << "}"
        << ",\"dir\":\"" << run_dir_name(r) << "\""
        << ",\"correction_magnitude_m\":"
        << (r.vo.attached + r.aicp.attached > 0 ? std::to_string(r.correction_magnitude_m)
                                                : std::string("null"))
        << ",\"vo\":{\"frames\":" << r.vo.frames << ",\"tracked\":" << r.vo.tracked
        << ",\"failed\":" << r.vo.failed << ",\"failed_by\":{\"dark\":" << r.vo.dark
        << ",\"blurred\":" << r.vo.blurred << ",\"no_depth\":" << r.vo.no_depth
        << ",\"too_few_features\":" << r.vo.too_few_features
        << ",\"too_few_inliers\":" << r.vo.too_few_inliers
        << ",\"high_reprojection\":" << r.vo.high_reprojection << "}"
        << ",\"windows\":" << r.vo.windows << ",\"attached\":" << r.vo.attached
        << ",\"refused\":" << r.vo.refused << ",\"pending\":" << r.vo.pending
        << ",\"mean_inliers\":" << r.vo.mean_inliers << ",\"ms_per_frame\":" << r.vo.vo_ms_per_frame
        << "}"
        << ",\"aicp\":{\"sweeps\":" << r.aicp.sweeps << ",\"aligned\":" << r.aicp.aligned
        << ",\"partial\":" << r.aicp.partial << ",\"references\":" << r.aicp.references
        << ",\"forced_updates\":" << r.aicp.forced_updates << ",\"keyframes\":" << r.aicp.keyframes
        << ",\"returns\":" << r.aicp.returns << ",\"residual_high\":" << r.aicp.residual_high
        << ",\"degenerate\":" << r.aicp.degenerate << ",\"no_matches\":" << r.aicp.no_matches
        << ",\"too_few_points\":" << r.aicp.too_few_points << ",\"attached\":" << r.aicp.attached
        << ",\"refused\":" << r.aicp.refused << ",\"pending\":" << r.aicp.pending
        << ",\"mean_overlap\":" << r.aicp.mean_overlap
        << ",\"min_overlap_aligned\":" << r.aicp.min_overlap_aligned
        << ",\"mean_iterations\":" << r.aicp.mean_iterations
        << ",\"ms_per_alignment\":" << r.aicp.ms_per_alignment
        << ",\"mean_correction_m\":" << r.aicp.mean_correction_m << "}"
        << ",\"velocity_rms_m_per_s\":" << r.velocity_rms << ",\"wall_s\":" << r.wall_s
        << ",\"realtime_factor\":" << (r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0)
        << ",\"counters\":{\"lo_updates\":" << c.lo_updates << ",\"lo_gated\":" << c.lo_gated
        << ",\"lo_forced\":" << c.lo_forced << ",\"feet_slip_rejected\":" << c.feet_slip_rejected
        << ",\"impacts\":" << c.impacts << ",\"sole_rolling\":" << c.sole_rolling
        << ",\"sole_updates\":" << c.sole_updates << ",\"sole_gated\":" << c.sole_gated << "}"
        << ",\"mount_levelling\":{\"outcome\":\"" << mount_levelling_name(r.mount_levelling.outcome)
        << "\",\"angle_deg\":" << r.mount_levelling.angle_rad * 180.0 / M_PI
        << ",\"feet\":" << r.mount_levelling.feet
        << ",\"tilt_after_init_deg\":" << r.tilt_after_init_deg << "}}";
  }
  out << "]}\n";
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
}

namespace {

/// vo_windows.csv: each VO window against the truth. The error is split along the true motion
/// (the VO's scale) and across it, each beside the standard deviation the covariance gives
/// there; nees is the translation error's squared Mahalanobis length (3 on average for a
/// covariance that is right).
void write_vo_windows_csv(const RunResult& r, const std::string& path) {
  std::ofstream f(path);
  f << "start_s,end_s,inliers,true_m,measured_m,error_m,error_along_m,sigma_along_m,"
       "error_across_m,nees_translation,rotation_error_deg\n";
  const std::int64_t t0 = r.truth.empty() ? 0 : r.truth.front().time_ns;
  for (const VoWindowRecord& w : r.vo_windows) {
    const Vec3 e = w.translation - w.true_translation;
    const double moved = w.true_translation.norm();
    const Vec3 u = moved > 1e-6 ? Vec3(w.true_translation / moved) : Vec3::UnitX();
    const Mat3 P = w.covariance.topLeftCorner<3, 3>();
    const double along = e.dot(u);
    const double nees = e.dot(P.ldlt().solve(e));
    const double rot =
        Eigen::AngleAxisd(w.true_rotation.transpose() * w.rotation.toRotationMatrix()).angle() *
        180.0 / std::numbers::pi;
    f << 1e-9 * static_cast<double>(w.start_ns - t0) << ","
      << 1e-9 * static_cast<double>(w.end_ns - t0) << "," << w.inliers << "," << moved << ","
      << w.translation.norm() << "," << e.norm() << "," << along << "," << std::sqrt(u.dot(P * u))
      << "," << (e - along * u).norm() << "," << nees << "," << rot << "\n";
  }
  if (!f.flush()) throw std::runtime_error("cannot write " + path);
}

}  // namespace

void write_run_files(const std::string& dir, const ReportContext& ctx, const RunResult& r) {
  const std::string d = dir + "/" + run_dir_name(r);
  eval::write_run_folder(d, r.estimate, r.truth, r.ddt);
  if (!is_experiment1(ctx) && r.eq11.count > 0) {
    std::ofstream f(d + "/eq11.csv");
    f << "time_s,translation_m,rotation_deg\n";
    for (std::size_t i = 0; i < r.eq11.times_s.size(); ++i)
      f << r.eq11.times_s[i] << "," << r.eq11.translation_m[i] << "," << r.eq11.rotation_deg[i]
        << "\n";
    if (!f.flush()) throw std::runtime_error("cannot write " + d + "/eq11.csv");
  }
  if (!r.aicp_sweeps.empty()) {
    std::ofstream f(d + "/aicp_sweeps.csv");
    f << "time_s,outcome,points,overlap,keep_ratio,iterations,residual_mean_mm,residual_q50_mm,"
         "residual_q_overlap_mm,constraint_translation,constraint_rotation,reference_id,"
         "reference_updated,sent,reading_error_m,icp_error_m,weak_directions,reference_returned,"
         "became_keyframe\n";
    const std::int64_t t0 = r.truth.empty() ? 0 : r.truth.front().time_ns;
    for (const AicpSweepRecord& s : r.aicp_sweeps) {
      const aicp::AicpResult& a = s.result;
      f << 1e-9 * static_cast<double>(s.end_ns - t0) << "," << aicp::outcome_name(a.outcome) << ","
        << a.points << "," << a.overlap << "," << a.keep_ratio << "," << a.iterations << ","
        << 1e3 * a.residual_mean_m << "," << 1e3 * a.residual_q50_m << ","
        << 1e3 * a.residual_q_overlap_m << "," << a.constraint_translation << ","
        << a.constraint_rotation << "," << a.reference_id << "," << (a.reference_updated ? 1 : 0)
        << "," << (s.sent() ? 1 : 0) << "," << s.reading_error_m << "," << s.icp_error_m << ","
        << a.weak_directions << "," << (a.reference_returned ? 1 : 0) << ","
        << (a.became_keyframe ? 1 : 0) << "\n";
    }
    if (!f.flush()) throw std::runtime_error("cannot write " + d + "/aicp_sweeps.csv");
  }
  if (!r.vo_windows.empty()) write_vo_windows_csv(r, d + "/vo_windows.csv");
}

void write_report_md(const std::string& dir, const ReportContext& ctx,
                     const std::vector<RunResult>& runs) {
  const std::string path = dir + "/report.md";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "# legato-sim report\n\n");
  print_tables(f, ctx, runs);
  std::fprintf(f, "\n## Plots\n\n");
  std::fprintf(f, "![top view](top_view.png)\n\n![error over time](error_over_time.png)\n\n");
  std::fprintf(f, "![DDT histogram](ddt_histogram.png)\n");
  bool any_eq11 = false;
  for (const auto& r : runs) any_eq11 = any_eq11 || r.eq11.count > 0;
  if (!is_experiment1(ctx) && any_eq11) std::fprintf(f, "\n![eq. 11 errors](eq11.png)\n");
  std::fprintf(f,
               "\nFiles: results.json; per IMU `<imu>/estimate.tum`, `<imu>/ground_truth.tum` "
               "(TUM format: evo reads them), `<imu>/ddt_windows.csv`%s.\n",
               is_experiment1(ctx) ? "" : ", `<imu>/eq11.csv`");
  std::fclose(f);
}

}  // namespace legato::tools
