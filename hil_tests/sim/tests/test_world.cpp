// The arenas of the paper (§VII) against closed-form geometry: floor plane, ramps, rock bed, walls,
// textures and the lighting schedule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "legato/sim/world.hpp"

namespace legato::sim {
namespace {

/// The floor's vertical gap at a point (positive above the floor).
double gap(const World& w, const Vec3& p) { return p.z() - w.floor_height(p.x(), p.y()); }

/// Checks a floor hit: on the surface, consistent with the ray, and the first crossing (the ray
/// stays above the floor before it).
void expect_first_floor_hit(const World& w, const Vec3& o, const Vec3& d, const RayHit& hit) {
  const Vec3 u = d.normalized();
  EXPECT_LT((hit.point - (o + hit.distance * u)).norm(), 1e-9);
  EXPECT_LT(std::abs(gap(w, hit.point)), 2e-4) << hit.point.transpose();
  double lowest = 1e9;
  for (double s = 0.0; s < hit.distance - 1e-3; s += 2e-3)
    lowest = std::min(lowest, gap(w, o + s * u));
  EXPECT_GT(lowest, -2e-4) << "the ray passed under the floor before its hit";
}

TEST(World, RayStraightDownOntoFlatFloorGivesExactDistance) {
  const World lab(lab_arena());
  RayHit hit;
  ASSERT_TRUE(lab.raycast(Vec3(1.0, 0.5, 1.3), Vec3(0, 0, -1), 30.0, hit));
  EXPECT_EQ(hit.distance, 1.3);
  EXPECT_EQ(hit.point.z(), 0.0);
  EXPECT_NEAR((hit.normal - Vec3::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_EQ(hit.texture, Texture::kLabFloor);
  // Not normalised: distance is still along the unit direction.
  ASSERT_TRUE(lab.raycast(Vec3(1.0, 0.5, 1.3), Vec3(0, 0, -7), 30.0, hit));
  EXPECT_EQ(hit.distance, 1.3);
  // Too short a range: no hit.
  EXPECT_FALSE(lab.raycast(Vec3(1.0, 0.5, 1.3), Vec3(0, 0, -1), 1.2, hit));

  const World ind(industrial_arena());
  ASSERT_TRUE(ind.raycast(Vec3(0.0, 0.0, 0.8), Vec3(0, 0, -1), 30.0, hit));
  EXPECT_EQ(hit.distance, 0.8);
  EXPECT_EQ(hit.texture, Texture::kConcrete);
  // An oblique ray onto the level floor: the plane's distance in closed form.
  const Vec3 d = Vec3(0.3, -0.2, -1.0).normalized();
  ASSERT_TRUE(ind.raycast(Vec3(0.0, 0.0, 0.8), d, 30.0, hit));
  EXPECT_NEAR(hit.distance, 0.8 / -d.z(), 1e-12);
}

TEST(World, RaysOntoTheRampHitTheFloorSurface) {
  const World w(industrial_arena());
  // Ramp up over x in [2.5, 4.5], platform, down over [5.5, 7.5] (industrial_arena()).
  EXPECT_NEAR(w.floor_height(5.0, 0.0), 0.2, 1e-12);
  EXPECT_NEAR(w.floor_height(3.5, 1.0), 0.1, 1e-12);
  int on_ramp = 0;
  for (int i = 0; i < 40; ++i) {
    const Vec3 o(0.5 + 0.05 * i, -0.3 + 0.02 * i, 0.7 + 0.01 * i);
    const double pitch = 0.08 + 0.02 * i, yaw = -0.1 + 0.005 * i;
    const Vec3 d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                 -std::sin(pitch));
    RayHit hit;
    ASSERT_TRUE(w.raycast(o, d, 30.0, hit)) << i;
    expect_first_floor_hit(w, o, d, hit);
    const double x = hit.point.x();
    if ((x > 2.5 && x < 4.5) || (x > 5.5 && x < 7.5)) {
      ++on_ramp;
      EXPECT_EQ(hit.texture, Texture::kMetal);
      // Normal of the ramp: (-slope, 0, 1), normalised.
      const Vec3 n = Vec3(-w.base_floor_slope(x), 0.0, 1.0).normalized();
      EXPECT_LT((hit.normal - n).norm(), 1e-6);
    }
  }
  EXPECT_GE(on_ramp, 15);
}

TEST(World, RaysOntoTheRockBedHitTheFloorSurface) {
  const World w(industrial_arena());
  // The rock bed: x in [8.5, 11.5], y in [-1.5, 1.5], 6 cm.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int on_rock = 0;
  double top = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 o(8.0 + 0.5 * U(rng), 0.5 * U(rng), 0.9 + 0.2 * U(rng));
    const Vec3 d(1.0, 0.3 * U(rng), -(0.3 + 0.5 * (U(rng) + 1.0)));  // lands in the bed
    RayHit hit;
    ASSERT_TRUE(w.raycast(o, d, 30.0, hit));
    expect_first_floor_hit(w, o, d, hit);
    if (hit.texture == Texture::kRock) {
      ++on_rock;
      top = std::max(top, hit.point.z());
    }
  }
  EXPECT_GE(on_rock, 100);
  EXPECT_GT(top, 0.02);  // the rays do meet stones, not a plane
  EXPECT_LT(top, 0.06 + 1e-9);
}

TEST(World, RayAtAWallGivesItsDistanceAndNormal) {
  const World lab(lab_arena());  // floor x in [-3, 7], y in [-3, 3], ceiling 3.5
  RayHit hit;
  ASSERT_TRUE(lab.raycast(Vec3(0, 0, 1), Vec3(0, 1, 0), 30.0, hit));
  EXPECT_NEAR(hit.distance, 3.0, 1e-12);
  EXPECT_NEAR((hit.normal - Vec3(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(hit.texture, Texture::kBrick);
  ASSERT_TRUE(lab.raycast(Vec3(0, 0, 1), Vec3(-1, 0, 0), 30.0, hit));
  EXPECT_NEAR(hit.distance, 3.0, 1e-12);
  EXPECT_NEAR((hit.normal - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(hit.texture, Texture::kPoster);
  const Vec3 d(1.0, 0.0, 0.2);
  ASSERT_TRUE(lab.raycast(Vec3(0, 0, 1), d, 30.0, hit));
  EXPECT_NEAR(hit.distance, 7.0 * d.norm(), 1e-12);
  EXPECT_NEAR(hit.point.x(), 7.0, 1e-12);
  EXPECT_NEAR((hit.normal - Vec3(-1, 0, 0)).norm(), 0.0, 1e-12);
  // The ceiling from below.
  ASSERT_TRUE(lab.raycast(Vec3(0, 0, 1), Vec3(0, 0, 1), 30.0, hit));
  EXPECT_NEAR(hit.distance, 2.5, 1e-12);
  EXPECT_EQ(hit.texture, Texture::kCeiling);
  // The table top (-1..1, 2.2..3, up to 0.8) is nearer than the floor under it.
  ASSERT_TRUE(lab.raycast(Vec3(0, 2.5, 1.5), Vec3(0, 0, -1), 30.0, hit));
  EXPECT_NEAR(hit.distance, 0.7, 1e-12);
  EXPECT_NEAR((hit.normal - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_EQ(hit.texture, Texture::kMetal);
}

TEST(World, ATurnedBoxIsHitOnItsTurnedFaces) {
  // A 2 x 2 x 1 m crate centred at (5, 0), turned 45 deg: a corner points at the origin, at
  // 5 - sqrt(2) m, and a face seen square-on along its normal is 1 m from the centre.
  WorldSpec spec;
  spec.x_min = -10.0;
  spec.x_max = 10.0;
  spec.y_min = -10.0;
  spec.y_max = 10.0;
  spec.boxes.push_back({Vec3(4, -1, 0), Vec3(6, 1, 1), Texture::kMetal, std::numbers::pi / 4.0});
  const World w(spec);
  RayHit hit;
  ASSERT_TRUE(w.raycast(Vec3(0, 0, 0.5), Vec3(1, 0, 0), 30.0, hit));
  EXPECT_NEAR(hit.distance, 5.0 - std::sqrt(2.0), 1e-12);
  EXPECT_EQ(hit.texture, Texture::kMetal);
  // Along the face normal (-1, -1)/sqrt(2), from 3 m out: 2 m to the face.
  const Vec3 n = Vec3(-1, -1, 0).normalized();
  ASSERT_TRUE(w.raycast(Vec3(5, 0, 0.5) + 3.0 * n, -n, 30.0, hit));
  EXPECT_NEAR(hit.distance, 2.0, 1e-12);
  EXPECT_NEAR((hit.normal - n).norm(), 0.0, 1e-12);
  // Its top from above, and beside it where the unturned box's corner was: the floor.
  ASSERT_TRUE(w.raycast(Vec3(5.5, 0.5, 3.0), Vec3(0, 0, -1), 30.0, hit));
  EXPECT_NEAR(hit.distance, 2.0, 1e-12);
  EXPECT_NEAR((hit.normal - Vec3::UnitZ()).norm(), 0.0, 1e-12);
  ASSERT_TRUE(w.raycast(Vec3(4.1, 0.9, 3.0), Vec3(0, 0, -1), 30.0, hit));
  EXPECT_NEAR(hit.distance, 3.0, 1e-9);
  EXPECT_NEAR((hit.normal - Vec3::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(World, AlbedoIsInUnitRangeAndTextured) {
  for (const WorldSpec& spec : {lab_arena(), industrial_arena()}) {
    const World w(spec);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> N;
    double lo = 1.0, hi = 0.0;
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
      RayHit hit;
      const Vec3 o(1.0 + 0.5 * N(rng), 0.3 * N(rng), 0.8);
      if (!w.raycast(o, Vec3(N(rng), N(rng), N(rng)), 40.0, hit)) continue;
      ++hits;
      const double a = w.albedo(hit);
      EXPECT_GE(a, 0.0);
      EXPECT_LE(a, 1.0);
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    EXPECT_GT(hits, 3900) << spec.name;  // closed arenas: (nearly) every ray hits
    EXPECT_GT(hi - lo, 0.4) << spec.name;
  }
}

TEST(World, ThinLinesAreAveragedOverAPixelFootprint) {
  const World w(industrial_arena());
  // A brick wall facing -y (texture coordinates u = x, v = z): a vertical mortar joint (1 cm)
  // starts every 0.2 m along x in the rows with no shift, z in [0.01, 0.075) of the first row.
  RayHit hit;
  hit.texture = Texture::kBrick;
  hit.normal = Vec3(0.0, -1.0, 0.0);
  hit.point = Vec3(0.405, 2.0, 0.04);  // in the middle of the joint at x = 0.4
  EXPECT_DOUBLE_EQ(w.albedo(hit), 0.8);
  RayHit brick = hit;
  brick.point.x() = 0.45;  // the brick to the right of the joint, same row
  const double b = w.albedo(brick);
  EXPECT_LT(b, 0.56);
  // A footprint 4 cm wide along x: a quarter of it on the joint, the rest on the brick whose
  // index the centre falls in (the joint belongs to the brick it starts).
  const Vec3 du(0.04, 0.0, 0.0), dv = Vec3::Zero();
  EXPECT_NEAR(w.albedo(hit, du, dv), 0.25 * 0.8 + 0.75 * b, 1e-12);
  // Centred on the brick, 2 cm from the joint: none of a 4 cm footprint reaches it.
  EXPECT_DOUBLE_EQ(w.albedo(brick, du, dv), b);
  // Metal: rivet rows of 1.5 cm every 0.5 m, both ways. On a crossing, a 6 cm square footprint
  // covers 1 - (1 - 1/4)^2 of rows.
  RayHit metal;
  metal.texture = Texture::kMetal;
  metal.normal = Vec3::UnitZ();  // a floor plate: u = x, v = y
  metal.point = Vec3(1.0075, 0.5075, 0.0);
  EXPECT_DOUBLE_EQ(w.albedo(metal), 0.15);
  const Vec3 fu(0.06, 0.0, 0.0), fv(0.0, 0.06, 0.0);
  const double covered = 1.0 - 0.75 * 0.75;
  const double a = w.albedo(metal, fu, fv);
  EXPECT_GT(a, covered * 0.15 + (1.0 - covered) * 0.45 - 1e-9);
  EXPECT_LT(a, covered * 0.15 + (1.0 - covered) * 0.55 + 1e-9);
}

TEST(World, IndustrialLightingGoesFromBrightToDark) {
  const World w(industrial_arena());
  EXPECT_DOUBLE_EQ(w.ambient_light(0.0), 1.0);
  EXPECT_DOUBLE_EQ(w.ambient_light(60.0), 1.0);
  EXPECT_NEAR(w.ambient_light(200.0), 0.35, 1e-12);
  EXPECT_LE(w.ambient_light(400.0), 0.1);
  EXPECT_LE(w.ambient_light(800.0), 0.1);
  // Smooth transitions, always in [0, 1].
  double prev = w.ambient_light(0.0);
  for (double t = 0.0; t < 900.0; t += 0.01) {
    const double a = w.ambient_light(t);
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
    EXPECT_LT(std::abs(a - prev), 0.01);
    prev = a;
  }
  const World lab(lab_arena());
  EXPECT_DOUBLE_EQ(lab.ambient_light(400.0), 1.0);
}

}  // namespace
}  // namespace legato::sim
