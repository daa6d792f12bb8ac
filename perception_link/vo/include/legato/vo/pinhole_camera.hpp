#pragma once
// The rectified pinhole camera of the left image (optical frame: x right, y down, z forward).
#include <Eigen/Core>

namespace legato::vo {

struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;

  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  [[nodiscard]] Eigen::Vector3d back_project(double u, double v, double z) const {
    return {(u - cx) / fx * z, (v - cy) / fy * z, z};
  }
  [[nodiscard]] bool valid() const { return width > 0 && height > 0 && fx > 0.0 && fy > 0.0; }
};

}  // namespace legato::vo
