#pragma once
// What legato-sim run and legato-estimate both write of a run, so that both have the same
// schema and plot_run.py reads either: the metrics as results.json members, and the run's folder
// (estimate.tum, ground_truth.tum, ddt_windows.csv; docs/simulator.md).
#include <ostream>
#include <string>
#include <vector>

#include "legato/eval/ddt.hpp"
#include "legato/eval/trajectory_errors.hpp"

namespace legato::eval {

/// Writes `,"ddt_cm_per_m":{...},"yaw_drift_deg_per_s":...,"ddt_windows":...,"distance_m":...,
/// "duration_s":...,"ate_m":...,"ate_max_m":...,"rpe_1s":{...}` (a leading comma; the stream's
/// precision as set by the caller).
void write_metrics_json(std::ostream& out, const DdtResult& ddt, const AbsoluteTrajectoryError& ate,
                        const RelativePoseError& rpe, double distance_m, double duration_s);

/// DIR/estimate.tum and DIR/ground_truth.tum (the same times) and DIR/ddt_windows.csv
/// (end_time_s, ddt_xyz_cm_per_m). DIR is created. Throws std::runtime_error on a write error.
void write_run_folder(const std::string& dir, const std::vector<PosePoint>& estimate,
                      const std::vector<PosePoint>& truth, const DdtResult& ddt);

}  // namespace legato::eval
