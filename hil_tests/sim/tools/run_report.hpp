#pragma once
// Reports of legato-sim runs: the table laid out as the paper's Table II with the paper's figures
// beside ours, the other metrics, results.json, report.md, and per-IMU trajectory files
// (docs/simulator.md lists them).
#include <cstdio>
#include <string>
#include <vector>

#include "run_scenario.hpp"

namespace legato::tools {

struct ReportContext {
  const sim::Scenario* scenario = nullptr;
  double duration_s = 0.0;
  std::uint64_t seed = 1;
  std::string leg_errors = "all";
};

/// Markdown tables of the runs (Table II layout, then the other metrics) to `out`.
void print_tables(std::FILE* out, const ReportContext& ctx, const std::vector<RunResult>& runs);
/// results.json, shaped {"scenario":..., "runs":[{"config":"imu-lo","imu":...,
/// "ddt_cm_per_m":{...},"yaw_drift_deg_per_s":..., ...}]}.
void write_json(const std::string& path, const ReportContext& ctx,
                const std::vector<RunResult>& runs);
/// The run's folder under --out: "<imu>" for IMU-LO, "<imu>-<config>" otherwise.
std::string run_dir_name(const RunResult& r);
/// DIR/<run dir>/estimate.tum, ground_truth.tum, ddt_windows.csv, eq11.csv (Experiment 2 only).
void write_run_files(const std::string& dir, const ReportContext& ctx, const RunResult& run);
/// DIR/report.md: the tables, the scenario, and links to the plots of plot_run.py.
void write_report_md(const std::string& dir, const ReportContext& ctx,
                     const std::vector<RunResult>& runs);

}  // namespace legato::tools
