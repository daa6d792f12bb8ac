// The reference's points moved onto their local planes (project_onto_local_planes): on a flat
// surface seen from far (one return per voxel, 1 cm range noise) they come closer to it; where the
// neighbourhood straddles two surfaces (a corner) they stay where they were measured.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <random>
#include <vector>

#include "legato/aicp/cloud_filters.hpp"
#include "scene.hpp"

namespace legato::aicp {
namespace {

constexpr double kRangeNoise = 0.01;  // the simulated Hokuyo's sigma

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// RMS distance of the points to the plane z = 0.
double rms_height(const PointsWithNormals& c) {
  double ss = 0.0;
  for (const auto& p : c.points) ss += static_cast<double>(p.z) * static_cast<double>(p.z);
  return std::sqrt(ss / static_cast<double>(c.size()));
}

TEST(ProjectOntoLocalPlanes, BringsAFarNoisyPlaneCloserToItself) {
  // 6 x 6 m of ground at 0.3 m spacing (what the voxel grid leaves of a surface 13 m off).
  std::mt19937_64 rng(3);
  Points ground;
  test::sample_plane(ground, {0, 0, 0}, {6, 0, 0}, {0, 6, 0}, 0.3, kRangeNoise, rng);
  PointsWithNormals::Ptr c = with_normals(ground, 12, Vec3(3.0, 3.0, 1.0));
  ASSERT_EQ(c->size(), ground.size());
  std::vector<double> variation;
  for (const auto& p : c->points) variation.push_back(static_cast<double>(p.curvature));
  std::printf("ground: surface variation median %.4f, largest %.4f\n", median(variation),
              *std::max_element(variation.begin(), variation.end()));
  const double before = rms_height(*c);
  EXPECT_NEAR(before, kRangeNoise, 0.002);
  const int moved = project_onto_local_planes(*c, 12, 0.01);
  EXPECT_EQ(moved, static_cast<int>(c->size()));
  const double after = rms_height(*c);
  std::printf("ground: RMS off the plane %.2f mm before, %.2f mm after\n", 1e3 * before,
              1e3 * after);
  EXPECT_LT(after, 0.5 * before);
  // Along the surface the points stay where they were (moved along the normal only).
  for (std::size_t i = 0; i < c->size(); ++i) {
    EXPECT_NEAR((*c)[i].x, ground[i].x, 2e-3);
    EXPECT_NEAR((*c)[i].y, ground[i].y, 2e-3);
  }
}

TEST(ProjectOntoLocalPlanes, LeavesCornersAndOffSwitchAlone) {
  // A floor and a wall meeting at x = 0, 6 cm spacing, 3 mm noise.
  std::mt19937_64 rng(4);
  Points corner;
  test::sample_plane(corner, {0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 0.06, 0.003, rng);
  test::sample_plane(corner, {0, 0, 0}, {0, 2, 0}, {0, 0, 2}, 0.06, 0.003, rng);
  PointsWithNormals::Ptr c = with_normals(corner, 12, Vec3(1.0, 1.0, 1.0));
  const PointsWithNormals measured = *c;
  EXPECT_EQ(project_onto_local_planes(*c, 12, 0.0), 0);  // 0: off
  const int moved = project_onto_local_planes(*c, 12, 0.01);
  int near_edge = 0, far_from_edge = 0;
  std::vector<double> edge_variation;
  for (std::size_t i = 0; i < c->size(); ++i) {
    const double to_edge =
        std::hypot(static_cast<double>(measured[i].x), static_cast<double>(measured[i].z));
    const bool same = (*c)[i].getVector3fMap() == measured[i].getVector3fMap();
    if (to_edge < 0.03) {
      ++near_edge;
      edge_variation.push_back(static_cast<double>(measured[i].curvature));
      EXPECT_TRUE(same) << "a point " << to_edge << " m from the edge was moved";
    } else if (to_edge > 0.3) {
      ++far_from_edge;
      EXPECT_FALSE(same);
    }
  }
  std::printf("corner: surface variation within 3 cm of the edge median %.3f, smallest %.3f\n",
              median(edge_variation),
              *std::min_element(edge_variation.begin(), edge_variation.end()));
  EXPECT_GT(near_edge, 20);
  EXPECT_GT(far_from_edge, 1500);
  EXPECT_LT(moved, static_cast<int>(c->size()));
}

}  // namespace
}  // namespace legato::aicp
