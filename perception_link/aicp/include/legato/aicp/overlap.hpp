#pragma once
// The overlap Omega in [0, 1] between a reading and the reference (paper §V-C, [16]): the share
// of the reading's points (placed with the estimator's pose) that the reference's sensor could
// have seen (inside its field of view and range, from where it was) and that fall in a cell the
// reference occupies. It tunes the outlier filter and triggers the forced reference update.
#include "legato/aicp/aicp_params.hpp"
#include "legato/aicp/lidar_geometry.hpp"
#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp {

class OccupancyGrid {
 public:
  OccupancyGrid(const PointsWithNormals& cloud, double cell_m);
  [[nodiscard]] bool occupied(const Vec3& p) const;
  [[nodiscard]] std::size_t cells() const { return keys_.size(); }

 private:
  [[nodiscard]] std::uint64_t key(const Vec3& p) const;
  double cell_;
  std::vector<std::uint64_t> keys_;  // sorted
};

/// Omega of `reading` (world frame) against the reference cloud `reference_cells`, whose sensor
/// was at the base pose (R_w_ref, p_w_ref). Instantiated for pcl::PointXYZ and pcl::PointNormal.
template <typename ReadingPoint>
double overlap(const pcl::PointCloud<ReadingPoint>& reading, const OccupancyGrid& reference_cells,
               const Mat3& R_w_ref, const Vec3& p_w_ref, const LidarGeometry& geometry,
               const AicpParams& params);

}  // namespace legato::aicp
