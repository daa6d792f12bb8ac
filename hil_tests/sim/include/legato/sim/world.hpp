#pragma once
// The simulated world: the two arenas of the paper (§VII) as geometry the robot walks on and the
// camera and LIDAR see. A floor height field (flat concrete, ramps, a rock bed), boxes (walls,
// ceiling, crates, pillars; axis-aligned or turned about the vertical) with procedural textures,
// and a lighting schedule.
// Everything is closed form and deterministic; ray casting is exact for boxes and converges to
// 0.1 mm on the floor.
#include <string>
#include <vector>

#include "legato/estimator/types.hpp"

namespace legato::sim {

/// Surface textures (albedo patterns in [0, 1]); see docs/simulator.md for what each imitates.
enum class Texture : int {
  kConcrete = 0,   // industrial floor: low-contrast fine grain, nearly feature-less
  kLabFloor = 1,   // lab floor: mottled vinyl with dark target lines across x
  kBrick = 2,      // brick wall
  kPoster = 3,     // high-contrast blobs (posters, equipment, clutter)
  kPlainWall = 4,  // painted wall: almost uniform
  kRock = 5,       // rock bed: high-contrast stones
  kMetal = 6,      // crates and ramps: plates with rivet lines
  kCeiling = 7,    // dark ceiling
};

/// A ramp of the floor along x: the height rises by `rise` over [x_start, x_start + length]
/// with a C2 (quintic smoothstep) profile, whose steepest slope is 1.875 rise / length. Negative
/// rise ramps down. Ramps span the whole width of the arena.
struct Ramp {
  double x_start = 0.0;
  double length = 2.0;
  double rise = 0.2;
};

/// Rocks on the floor in a rectangle: smooth value noise of `height` peak on a `cell` lattice,
/// faded in over `edge` at the border. The base of a walking robot does not follow it; feet do.
struct RockBed {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  double height = 0.06;  // m
  double cell = 0.15;    // m
  double edge = 0.2;     // m
};

/// A box: [min, max] turned by `yaw` (rad, about the vertical through its centre).
struct Box {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  Texture texture = Texture::kPlainWall;
  double yaw = 0.0;
};

/// Ambient light over time: piecewise constant levels with 2 s smooth transitions, in [0, 1].
struct LightPhase {
  double start_s = 0.0;
  double ambient = 1.0;
};

struct WorldSpec {
  std::string name;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // walkable floor
  double ceiling_height = 4.0;
  Texture floor_texture = Texture::kConcrete;
  std::vector<double> target_lines_x;  // painted lines across the floor (lab), 5 cm wide
  std::vector<Ramp> ramps;
  std::vector<RockBed> rock_beds;
  std::vector<Box> boxes;  // walls, ceiling, furniture
  std::vector<LightPhase> lighting{{0.0, 1.0}};
  double onboard_light = 0.0;  // intensity of the robot's lamp at 1 m (0: off)
  std::uint64_t texture_seed = 7;
};

/// Experiment 1: a 10 x 6 m lab, flat vinyl floor with target lines, textured walls, bright.
WorldSpec lab_arena();
/// Experiment 2: the 20 x 5 m industrial area (or `length` x 5 m for Log 5): feature-less
/// concrete, a ramp up to a platform and down, a rock bed, walls of varied texture, lighting from
/// bright through shadow to dark, on-board lamp.
WorldSpec industrial_arena(double length = 20.0);

struct RayHit {
  double distance = 0.0;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  Texture texture = Texture::kConcrete;
};

class World {
 public:
  explicit World(WorldSpec spec);

  /// Height of the floor surface (ramps and rocks).
  [[nodiscard]] double floor_height(double x, double y) const;
  /// The smooth part of the floor (ramps only): what a walking robot's base follows.
  [[nodiscard]] double base_floor_height(double x) const;
  [[nodiscard]] double base_floor_slope(double x) const;  // d/dx of base_floor_height
  /// Upward unit normal of the floor surface.
  [[nodiscard]] Vec3 floor_normal(double x, double y) const;

  /// Nearest surface along origin + s dir, s in (0, max_range]; dir need not be unit length
  /// (distance is along the unit direction). Returns false when nothing is hit.
  bool raycast(const Vec3& origin, const Vec3& dir, double max_range, RayHit& hit) const;
  /// Albedo in [0, 1] of the surface at a hit. pixel_du, pixel_dv: how far the hit moves on the
  /// surface from one pixel to the next along the image's rows and columns (a camera's pixel
  /// footprint). The thin lines of the brick and metal textures (mortar, rivet rows) are averaged
  /// over that footprint, as a pixel integrates the light; zero footprints give the point value.
  [[nodiscard]] double albedo(const RayHit& hit, const Vec3& pixel_du = Vec3::Zero(),
                              const Vec3& pixel_dv = Vec3::Zero()) const;
  /// Ambient light level in [0, 1] at time t (s since the start of the run).
  [[nodiscard]] double ambient_light(double t) const;
  [[nodiscard]] const WorldSpec& spec() const { return spec_; }

 private:
  [[nodiscard]] double rock_height(double x, double y) const;
  [[nodiscard]] bool raycast_floor(const Vec3& o, const Vec3& d, double max_range, double& s) const;
  [[nodiscard]] double value_noise(double x, double y, std::uint64_t salt) const;

  WorldSpec spec_;
  double feature_top_ = 0.0;  // highest point of ramps + rocks
  double max_slope_ = 0.0;    // Lipschitz bound of floor_height, for safe ray marching
  double feature_x_min_ = 0.0, feature_x_max_ = 0.0;  // floor is z = 0 outside
};

}  // namespace legato::sim
