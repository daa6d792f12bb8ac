#include "legato/aicp/cloud_filters.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <vector>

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

int project_onto_local_planes(PointsWithNormals& cloud, int neighbours, double max_variation) {
  if (static_cast<int>(cloud.size()) <= neighbours) return 0;
  // The neighbourhoods and centroids of the points as they were, not as they are moved.
  const PointsWithNormals::Ptr before(new PointsWithNormals(cloud));
  pcl::KdTreeFLANN<pcl::PointNormal> tree;
  tree.setInputCloud(before);
  std::vector<int> index(static_cast<std::size_t>(neighbours));
  std::vector<float> dist2(static_cast<std::size_t>(neighbours));
  int moved = 0;
  for (std::size_t i = 0; i < before->size(); ++i) {
    const pcl::PointNormal& p = (*before)[i];
    if (!(static_cast<double>(p.curvature) <= max_variation)) continue;
    const int found = tree.nearestKSearch(p, neighbours, index, dist2);
    if (found < 3) continue;
    Vec3 centroid = Vec3::Zero();
    for (int k = 0; k < found; ++k)
      centroid += (*before)[static_cast<std::size_t>(index[static_cast<std::size_t>(k)])]
                      .getVector3fMap()
                      .cast<double>();
    centroid /= static_cast<double>(found);
    const Vec3 q = p.getVector3fMap().cast<double>();
    const Vec3 n = p.getNormalVector3fMap().cast<double>();
    cloud[i].getVector3fMap() = (q - n * n.dot(q - centroid)).cast<float>();
    ++moved;
  }
  return moved;
}

}  // namespace legato::aicp
