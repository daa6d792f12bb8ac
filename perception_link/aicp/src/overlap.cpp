#include "legato/aicp/overlap.hpp"

#include <algorithm>
#include <cmath>

namespace legato::aicp {

OccupancyGrid::OccupancyGrid(const PointsWithNormals& cloud, double cell_m) : cell_(cell_m) {
  keys_.reserve(cloud.size());
  for (const auto& p : cloud.points) keys_.push_back(key(p.getVector3fMap().cast<double>()));
  std::sort(keys_.begin(), keys_.end());
  keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
}

std::uint64_t OccupancyGrid::key(const Vec3& p) const {
  // 21 bits a coordinate: +-1 million cells (+-400 km at 0.4 m).
  auto c = [&](double v) {
    const auto i = static_cast<std::int64_t>(std::floor(v / cell_)) + (1LL << 20);
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(i, 0, (1LL << 21) - 1));
  };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

bool OccupancyGrid::occupied(const Vec3& p) const {
  return std::binary_search(keys_.begin(), keys_.end(), key(p));
}

template <typename ReadingPoint>
double overlap(const pcl::PointCloud<ReadingPoint>& reading, const OccupancyGrid& reference_cells,
               const Mat3& R_w_ref, const Vec3& p_w_ref, const LidarGeometry& geometry,
               const AicpParams& params) {
  if (reading.empty()) return 0.0;
  const Vec3 sensor = p_w_ref + R_w_ref * geometry.t_base_spindle;
  std::size_t inside = 0;
  for (const auto& q : reading.points) {
    const Vec3 p(static_cast<double>(q.x), static_cast<double>(q.y), static_cast<double>(q.z));
    const Vec3 d = p - sensor;
    const double range = d.norm();
    if (range < params.min_range_m || range > params.max_range_m) continue;
    if (!geometry.in_field_of_view(R_w_ref.transpose() * d)) continue;
    if (reference_cells.occupied(p)) ++inside;
  }
  return static_cast<double>(inside) / static_cast<double>(reading.size());
}

template double overlap<pcl::PointXYZ>(const Points&, const OccupancyGrid&, const Mat3&,
                                       const Vec3&, const LidarGeometry&, const AicpParams&);
template double overlap<pcl::PointNormal>(const PointsWithNormals&, const OccupancyGrid&,
                                          const Mat3&, const Vec3&, const LidarGeometry&,
                                          const AicpParams&);

}  // namespace legato::aicp
