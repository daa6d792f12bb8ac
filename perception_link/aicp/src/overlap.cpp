#include "legato/aicp/overlap.hpp"

#include <algorithm>
#include <cmath>

namespace legato::aicp {

OccupancyGrid::OccupancyGrid(const PointsWithNormals& cloud, double cell_m) : cell_(cell_m) {
  entries_.reserve(cloud.size());
  // A point without a normal occupies its cell but faces no sensor (NaN compares false).
  for (const auto& p : cloud.points)
    entries_.push_back(
        {key(p.getVector3fMap().cast<double>()), p.getVector3fMap(), p.getNormalVector3fMap()});
  // Stable: the same cloud gives the same order, so the same answers.
  std::stable_sort(entries_.begin(), entries_.end(),
                   [](const Entry& a, const Entry& b) { return a.key < b.key; });
}

std::uint64_t OccupancyGrid::key(const Vec3& p) const {
  // 21 bits a coordinate: +-1 million cells (+-400 km at 0.4 m).
  auto c = [&](double v) {
    const auto i = static_cast<std::int64_t>(std::floor(v / cell_)) + (1LL << 20);
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(i, 0, (1LL << 21) - 1));
  };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

namespace {
struct ByKey {
  template <typename E>
  bool operator()(const E& e, std::uint64_t k) const {
    return e.key < k;
  }
  template <typename E>
  bool operator()(std::uint64_t k, const E& e) const {
    return k < e.key;
  }
};
}  // namespace

bool OccupancyGrid::occupied(const Vec3& p) const {
  return std::binary_search(entries_.begin(), entries_.end(), key(p), ByKey{});
}

bool OccupancyGrid::occupied_facing(const Vec3& p, const Vec3& sensor) const {
  const auto [first, last] = std::equal_range(entries_.begin(), entries_.end(), key(p), ByKey{});
  const Eigen::Vector3f s = sensor.cast<float>();
  for (auto e = first; e != last; ++e)
    if (e->normal.dot(s - e->point) > 0.0F) return true;
  return false;
}

template <typename ReadingPoint>
double overlap(const pcl::PointCloud<ReadingPoint>& reading, const Vec3& reading_sensor,
               const OccupancyGrid& reference_cells, const Mat3& R_w_ref, const Vec3& p_w_ref,
               const LidarGeometry& geometry, const AicpParams& params) {
  if (reading.empty()) return 0.0;
  const Vec3 sensor = geometry.sensor_in_world(R_w_ref, p_w_ref);
  std::size_t inside = 0;
  for (const auto& q : reading.points) {
    const Vec3 p(static_cast<double>(q.x), static_cast<double>(q.y), static_cast<double>(q.z));
    const Vec3 d = p - sensor;
    const double range = d.norm();
    if (range < params.min_range_m || range > params.max_range_m) continue;
    if (!geometry.in_field_of_view(R_w_ref.transpose() * d)) continue;
    if (params.overlap_facing_sensor ? reference_cells.occupied_facing(p, reading_sensor)
                                     : reference_cells.occupied(p))
      ++inside;
  }
  return static_cast<double>(inside) / static_cast<double>(reading.size());
}

template double overlap<pcl::PointXYZ>(const Points&, const Vec3&, const OccupancyGrid&,
                                       const Mat3&, const Vec3&, const LidarGeometry&,
                                       const AicpParams&);
template double overlap<pcl::PointNormal>(const PointsWithNormals&, const Vec3&,
                                          const OccupancyGrid&, const Mat3&, const Vec3&,
                                          const LidarGeometry&, const AicpParams&);

}  // namespace legato::aicp
