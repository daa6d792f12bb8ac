// AICP's ICP on real laser scans (../shared/data/libpointmatcher_clouds, label realdata; see its
// README for the frames): car_cloud401 -> car_cloud400 against the ground truth gT_401 of
// carCloudList.csv, and the three sequential scans cloud.00000..00002 against the reference
// transform of libpointmatcher's identity-filter ICP and against each other.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "legato/aicp/cloud_filters.hpp"
#include "legato/aicp/cloud_io.hpp"
#include "legato/aicp/point_to_plane_icp.hpp"

namespace legato::aicp {
namespace {

const std::filesystem::path kData =
    std::filesystem::path(LEGATO_SHARED_DIR) / "data" / "libpointmatcher_clouds";

using Transform = Eigen::Isometry3d;

/// A 4 x 4 row-major matrix of 16 numbers from a text stream.
Transform read_matrix(std::istream& in) {
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) in >> m(i, j);
  Transform t;
  t.matrix() = m;
  return t;
}

Points::Ptr load(const std::string& name) {
  std::string error;
  const std::filesystem::path p = kData / name;
  Points::Ptr c = p.extension() == ".vtk" ? read_vtk_polydata(p, error) : read_xyz_text(p, error);
  EXPECT_TRUE(c) << error;
  return c;
}

/// Reading -> reference by point-to-plane ICP from the identity: these scans are ~15 deg and
/// 0.25 m apart (the README's synthetic displacement), far more than the estimator's guess is
/// off on the robot, so the matching distance starts wide and narrows.
Transform register_clouds(const Points& reading_pts, const Points& reference_pts, int* iterations) {
  AicpParams p;
  p.voxel_leaf_m = 0.10;
  p.max_iterations = 40;
  const PointsWithNormals::Ptr ref =
      with_normals(*voxel_filter(reference_pts, p.voxel_leaf_m), p.normal_neighbours, Vec3::Zero());
  const MatchTarget target(ref);
  PointsWithNormals::Ptr reading =
      with_normals(*voxel_filter(reading_pts, p.voxel_leaf_m), p.normal_neighbours, Vec3::Zero());
  Transform total = Transform::Identity();
  *iterations = 0;
  for (double d : {2.0, 1.0, 0.5, 0.25}) {
    p.max_correspondence_m = d;
    const IcpResult icp = point_to_plane_icp(*reading, target, 0.7, p);
    *iterations += icp.iterations;
    Transform step = Transform::Identity();
    step.linear() = icp.R;
    step.translation() = icp.t;
    total = step * total;
    for (auto& q : reading->points) {
      q.getVector3fMap() = (step * q.getVector3fMap().cast<double>()).cast<float>();
      q.getNormalVector3fMap() = (icp.R * q.getNormalVector3fMap().cast<double>()).cast<float>();
    }
  }
  return total;
}

void expect_close(const Transform& a, const Transform& b, double metres, double degrees,
                  const char* what) {
  const Transform d = a.inverse() * b;
  const double angle = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / std::numbers::pi;
  EXPECT_LT(d.translation().norm(), metres) << what;
  EXPECT_LT(angle, degrees) << what;
  std::printf("%s: %.1f mm, %.3f deg from the reference\n", what, 1e3 * d.translation().norm(),
              angle);
}

TEST(AicpRealData, CarScansAgainstTheGroundTruth) {
  if (!std::filesystem::exists(kData / "carCloudList.csv"))
    GTEST_SKIP() << "real data not found at " << kData << " (../shared/data absent): skipped";
  std::ifstream list(kData / "carCloudList.csv");
  std::string header, row400, row401;
  std::getline(list, header);
  std::getline(list, row400);
  std::getline(list, row401);
  ASSERT_NE(row401.find("car_cloud401"), std::string::npos) << row401;
  for (char& c : row401) {
    if (c == ',') c = ' ';
  }
  std::istringstream s(row401);
  std::string name;
  s >> name;
  const Transform gT_401 = read_matrix(s);  // p_400 = gT_401 p_401
  int iterations = 0;
  const Transform T =
      register_clouds(*load("car_cloud401.csv"), *load("car_cloud400.csv"), &iterations);
  std::printf("car_cloud401 -> car_cloud400: %d iterations\n", iterations);
  expect_close(T, gT_401, 0.05, 0.5, "car_cloud401 -> car_cloud400");
}

TEST(AicpRealData, SequentialScans) {
  if (!std::filesystem::exists(kData / "cloudList.csv"))
    GTEST_SKIP() << "real data not found at " << kData << " (../shared/data absent): skipped";
  std::ifstream ref_file(kData / "icp_data" / "defaultIdentityDataPointsFilter.ref_trans");
  const Transform T10_ref = read_matrix(ref_file);  // cloud.00001 -> cloud.00000
  const Points::Ptr c0 = load("cloud.00000.vtk"), c1 = load("cloud.00001.vtk"),
                    c2 = load("cloud.00002.vtk");
  int it10 = 0, it21 = 0, it20 = 0;
  const Transform T10 = register_clouds(*c1, *c0, &it10);
  expect_close(T10, T10_ref, 0.05, 0.5, "cloud.00001 -> cloud.00000");
  // cloud.00002 has no reference transform: the chain through cloud.00001 must agree with the
  // direct registration.
  const Transform T21 = register_clouds(*c2, *c1, &it21);
  const Transform T20 = register_clouds(*c2, *c0, &it20);
  expect_close(T10 * T21, T20, 0.05, 0.5, "cloud.00002 -> 00001 -> 00000 against -> 00000");
  std::printf("iterations: %d, %d, %d\n", it10, it21, it20);
}

}  // namespace
}  // namespace legato::aicp
