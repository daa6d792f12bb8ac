#pragma once
// AICP's pre-filters (paper §V-C, [16]): a voxel grid and surface normals (PCL).
#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp {

/// One point per occupied cell of a `leaf` grid (the centroid of its points). Non-finite points
/// are dropped first.
Points::Ptr voxel_filter(const Points& cloud, double leaf_m);

/// The points with the normal of the plane through their `neighbours` nearest points, turned
/// towards `viewpoint` (where the sensor was). Points whose normal cannot be fitted are dropped.
PointsWithNormals::Ptr with_normals(const Points& cloud, int neighbours, const Vec3& viewpoint);

}  // namespace legato::aicp
