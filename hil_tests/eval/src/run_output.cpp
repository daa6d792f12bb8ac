#include "legato/eval/run_output.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace legato::eval {

void write_metrics_json(std::ostream& out, const DdtResult& ddt, const AbsoluteTrajectoryError& ate,
                        const RelativePoseError& rpe, double distance_m, double duration_s) {
  out << ",\"ddt_cm_per_m\":{\"xyz\":" << ddt.xyz << ",\"xy\":" << ddt.xy << ",\"x\":" << ddt.x
      << ",\"y\":" << ddt.y << ",\"z\":" << ddt.z << "}"
      << ",\"yaw_drift_deg_per_s\":" << ddt.yaw_drift_deg_per_s
      << ",\"ddt_windows\":" << ddt.windows << ",\"distance_m\":" << distance_m
      << ",\"duration_s\":" << duration_s << ",\"ate_m\":" << ate.rmse_m
      << ",\"ate_max_m\":" << ate.max_m
      << ",\"rpe_1s\":{\"translation_m\":" << rpe.translation_rmse_m
      << ",\"rotation_deg\":" << rpe.rotation_rmse_deg << "}";
}

void write_run_folder(const std::string& d, const std::vector<PosePoint>& estimate,
                      const std::vector<PosePoint>& truth, const DdtResult& ddt) {
  std::filesystem::create_directories(d);
  write_tum(estimate, d + "/estimate.tum");
  write_tum(truth, d + "/ground_truth.tum");
  std::ofstream f(d + "/ddt_windows.csv");
  f << "end_time_s,ddt_xyz_cm_per_m\n";
  for (std::size_t i = 0; i < ddt.window_xyz.size(); ++i)
    f << ddt.window_end_s[i] << "," << ddt.window_xyz[i] << "\n";
  if (!f.flush()) throw std::runtime_error("cannot write " + d + "/ddt_windows.csv");
}

}  // namespace legato::eval
