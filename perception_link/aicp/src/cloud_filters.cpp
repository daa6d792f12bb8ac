#include "legato/aicp/cloud_filters.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>

#include <cmath>

namespace legato::aicp {

Points::Ptr voxel_filter(const Points& cloud, double leaf_m) {
  Points::Ptr finite(new Points);
  finite->reserve(cloud.size());
  for (const auto& p : cloud.points) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) finite->push_back(p);
  }
  Points::Ptr out(new Points);
  if (finite->empty()) return out;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(finite);
  const auto leaf = static_cast<float>(leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*out);
  return out;
}

PointsWithNormals::Ptr with_normals(const Points& cloud, int neighbours, const Vec3& viewpoint) {
  PointsWithNormals::Ptr out(new PointsWithNormals);
  if (static_cast<int>(cloud.size()) <= neighbours) return out;
  Points::Ptr input(new Points(cloud));
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  estimation.setInputCloud(input);
  estimation.setSearchMethod(tree);
  estimation.setKSearch(neighbours);
  estimation.setViewPoint(static_cast<float>(viewpoint.x()), static_cast<float>(viewpoint.y()),
                          static_cast<float>(viewpoint.z()));
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  out->reserve(input->size());
  for (std::size_t i = 0; i < input->size(); ++i) {
    const pcl::Normal& n = normals[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z))
      continue;
    pcl::PointNormal p;
    p.x = (*input)[i].x;
    p.y = (*input)[i].y;
    p.z = (*input)[i].z;
    p.normal_x = n.normal_x;
    p.normal_y = n.normal_y;
    p.normal_z = n.normal_z;
    p.curvature = n.curvature;
    out->push_back(p);
  }
  return out;
}

}  // namespace legato::aicp
