#pragma once
// Drift per Distance Traveled, paper eq. 10, and the median absolute yaw drift (Table II):
//   DDT(k) = || dt_true(k-N:k) - dt_est(k-N:k) || / sum_{j=k-N+1..k} || dp_true(j-1:j) ||
// where dt(k-N:k) is the translation of the base from k-N to k expressed in the base frame at
// k-N ("body-relative drift"), over a window of N samples (10 s in the paper); the run's figure is
// the median over all windows. Per axis (X, Y, Z) the components of the difference are used, XY
// its horizontal part. Yaw drift: |(yaw_est(k) - yaw_est(k-N)) - (yaw_true(k) - yaw_true(k-N))|
// per second, median over the windows.
#include <cstdio>
#include <string>
#include <vector>

#include "legato/estimator/types.hpp"

namespace legato::eval {

struct PosePoint {
  TimeNs time_ns = 0;
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();  // world <- base
};

struct DdtOptions {
  double window_s = 10.0;
  double stride_s = 0.1;    // one window ends every stride
  double min_path_m = 0.1;  // windows with less motion are left out (DDT undefined)
};

struct DdtResult {
  double xyz = 0.0, xy = 0.0, x = 0.0, y = 0.0, z = 0.0;  // cm per m, medians
  double yaw_drift_deg_per_s = 0.0;                       // median
  int windows = 0;
  std::vector<double> window_xyz;    // DDT XYZ of every window, cm/m (for histograms)
  std::vector<double> window_end_s;  // end of each window, s since the first sample
};

/// `est` and `truth` sampled at the same times (same length). Throws std::invalid_argument if not.
DdtResult drift_per_distance_traveled(const std::vector<PosePoint>& est,
                                      const std::vector<PosePoint>& truth,
                                      const DdtOptions& options = {});

/// Heading of an orientation (world <- base): the angle of the base's x axis about world z, rad.
double yaw_of(const Quat& q);
/// Median of `values`: the middle one, or the mean of the two middle ones; 0 when empty.
double median(std::vector<double> values);

/// A TUM file written pose by pose (a long run's trajectory without holding it in memory), in
/// write_tum's format: the time in seconds with nine decimals (the nanoseconds exactly), then
/// each value as the shortest text that reads back to the same double. Throws std::runtime_error
/// when the file cannot be opened or written.
class TumWriter {
 public:
  explicit TumWriter(const std::string& path);
  TumWriter(const TumWriter&) = delete;
  TumWriter& operator=(const TumWriter&) = delete;
  ~TumWriter();
  void write(TimeNs time_ns, const Vec3& position, const Quat& orientation);
  /// Closes the file; throws when a write or the close failed.
  void close();

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

/// Writes a trajectory in the TUM format (timestamp tx ty tz qx qy qz qw; seconds), which evo and
/// similar tools read. Throws std::runtime_error when the file cannot be written.
void write_tum(const std::vector<PosePoint>& trajectory, const std::string& path);

}  // namespace legato::eval
