#pragma once
// AICP's pre-filters (paper §V-C, [16]): a voxel grid, surface normals (PCL), and the
// reference's points moved onto their local planes.
#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp {

/// One point per occupied cell of a `leaf` grid (the centroid of its points). Non-finite points
/// are dropped first.
Points::Ptr voxel_filter(const Points& cloud, double leaf_m);

/// The points with the normal of the plane through their `neighbours` nearest points, turned
/// towards `viewpoint` (where the sensor was). Points whose normal cannot be fitted are dropped.
PointsWithNormals::Ptr with_normals(const Points& cloud, int neighbours, const Vec3& viewpoint);

/// Moves each point whose neighbourhood is flat onto the plane fitted through it: along its
/// normal (from with_normals, the same `neighbours`) to the plane through the neighbours'
/// centroid. Flat: the surface variation (PCL's curvature, the smallest eigenvalue's share of the
/// neighbourhood's scatter) at most `max_variation`; at edges, corners and a board in front of a
/// wall the neighbours straddle two surfaces, and those points are left where they are. A single
/// return far off, where the voxel grid averages nothing, lies a range sigma off its surface;
/// the plane through a dozen of them much less. Returns how many points were moved.
int project_onto_local_planes(PointsWithNormals& cloud, int neighbours, double max_variation);

}  // namespace legato::aicp
