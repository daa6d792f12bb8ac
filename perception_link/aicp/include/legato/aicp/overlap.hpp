#pragma once
// The overlap Omega in [0, 1] between a reading and the reference (paper §V-C, [16]): the share
// of the reading's points (placed with the estimator's pose) that the reference's sensor could
// have seen (inside its field of view and range, from where it was) and that fall in a cell the
// reference occupies with a surface facing the reading's sensor. It tunes the outlier filter and
// triggers the forced reference update.
//
// The facing test: a reference point's normal is turned toward the reference's sensor, so a
// reading's sensor on the other side of that surface's plane cannot have seen the same face. A
// wall between two rooms, or a crate passed by, puts both of its faces in one cell; counted
// without the test, they make two sweeps that share no surface look as if they overlapped.
#include "legato/aicp/aicp_params.hpp"
#include "legato/aicp/lidar_geometry.hpp"
#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp {

class OccupancyGrid {
 public:
  OccupancyGrid(const PointsWithNormals& cloud, double cell_m);
  [[nodiscard]] bool occupied(const Vec3& p) const;
  /// Whether p's cell holds a reference surface whose front faces `sensor`.
  [[nodiscard]] bool occupied_facing(const Vec3& p, const Vec3& sensor) const;

 private:
  struct Entry {
    std::uint64_t key;
    Eigen::Vector3f point, normal;
  };
  [[nodiscard]] std::uint64_t key(const Vec3& p) const;
  double cell_;
  std::vector<Entry> entries_;  // sorted by key; one per reference point
};

/// Omega of `reading` (world frame; its sensor at `reading_sensor`) against the reference cloud
/// `reference_cells`, whose sensor was at the base pose (R_w_ref, p_w_ref). Instantiated for
/// pcl::PointXYZ and pcl::PointNormal.
template <typename ReadingPoint>
double overlap(const pcl::PointCloud<ReadingPoint>& reading, const Vec3& reading_sensor,
               const OccupancyGrid& reference_cells, const Mat3& R_w_ref, const Vec3& p_w_ref,
               const LidarGeometry& geometry, const AicpParams& params);

}  // namespace legato::aicp
