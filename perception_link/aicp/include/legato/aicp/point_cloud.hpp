#pragma once
// The clouds AICP works on: PCL point types, and the reading built from a spindle
// half-revolution.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>

#include "legato/estimator/types.hpp"

namespace legato::aicp {

using Points = pcl::PointCloud<pcl::PointXYZ>;
using PointsWithNormals = pcl::PointCloud<pcl::PointNormal>;

/// A 3D cloud accumulated over a spindle half-revolution, each line de-skewed with the base pose
/// at its time (so in the estimator's world frame), and the base pose at its end: the time an
/// alignment is reported for, and the initial guess of the alignment.
struct Reading {
  std::int64_t end_ns = 0;
  Mat3 R_w_b = Mat3::Identity();
  Vec3 p_w_b = Vec3::Zero();
  Points::Ptr points{new Points};
  int lines = 0;
};

}  // namespace legato::aicp
