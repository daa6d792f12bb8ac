#pragma once
// What legato-estimate writes and prints of a run: the summary on the terminal, and with a truth
// results.json (legato-sim run's schema), report.md and the run folder that plot_run.py reads.
#include <cstdio>
#include <string>

#include "legato/offline/offline_estimate.hpp"

namespace legato::offline {

struct ReportNames {
  std::string dataset;     // as given on the command line
  std::string config;      // the robot config's path
  std::string robot;       // its robot name
  std::string run_config;  // imu-lo, imu-lo-vo, imu-lo-aicp, imu-lo-vo-aicp
  std::string truth_file;  // empty: none
};

/// The summary: samples used, refused by reason, contact statistics, start-up events, metrics.
void print_summary(std::FILE* out, const ReportNames& names, const EstimateResult& r);
/// OUT/results.json, OUT/report.md and OUT/<run>/ (estimate.tum at the evaluation rate in the
/// truth's world, ground_truth.tum, ddt_windows.csv). Throws std::runtime_error on write errors.
void write_report(const std::string& out_dir, const ReportNames& names, const EstimateResult& r);
/// The name of the run's folder under OUT: "dataset" (IMU-LO) or "dataset-<config>".
std::string run_folder(const ReportNames& names);

}  // namespace legato::offline
