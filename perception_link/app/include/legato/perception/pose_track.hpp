#pragma once
// A base trajectory from a CSV file, for placing LIDAR lines when no state stream comes from
// legato (legato-perception --poses, with --no-link): a recorded dataset's ground_truth.csv, the
// truth file of `legato-sim play`, or any CSV with the columns time_ns, x, y, z, qw, qx, qy, qz
// (world <- base) in time order. Found by the header's names; other columns are ignored.
#include <cstdint>
#include <string>
#include <vector>

#include "legato/estimator/types.hpp"

namespace legato::perception {

class PoseTrack {
 public:
  /// False with the reason (file, row) when the file cannot be read, lacks a column, has a
  /// malformed or non-finite row, or its times do not increase.
  bool load(const std::string& path, std::string& error);
  /// The pose at t_ns, interpolated between the two rows around it (at most max_gap_ns apart);
  /// false outside the track or across a gap.
  bool pose_at(std::int64_t t_ns, Mat3& R_w_b, Vec3& p_w_b) const;
  [[nodiscard]] std::size_t size() const { return t_.size(); }

  static constexpr std::int64_t kMaxGapNs = 50'000'000;

 private:
  std::vector<std::int64_t> t_;
  std::vector<Vec3> p_;
  std::vector<Quat> q_;
};

}  // namespace legato::perception
