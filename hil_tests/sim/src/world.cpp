#include "legato/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace legato::sim {
namespace {

double quintic(double s) { return s <= 0 ? 0 : s >= 1 ? 1 : s * s * s * (10 - 15 * s + 6 * s * s); }
double quintic_rate(double s) { return s <= 0 || s >= 1 ? 0 : 30 * s * s * (1 - s) * (1 - s); }

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double lattice(std::int64_t i, std::int64_t j, std::uint64_t salt) {
  const std::uint64_t h = mix(mix(static_cast<std::uint64_t>(i) * 0x8da6b343ULL ^ salt) ^
                              static_cast<std::uint64_t>(j) * 0xd8163841ULL);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// Walls of an arena: four slabs around the floor and a ceiling, 0.2 m thick.
void add_shell(WorldSpec& w, Texture ends, Texture sides) {
  const double t = 0.2, h = w.ceiling_height;
  w.boxes.push_back({Vec3(w.x_min - t, w.y_min - t, -0.1), Vec3(w.x_min, w.y_max + t, h), ends});
  w.boxes.push_back({Vec3(w.x_max, w.y_min - t, -0.1), Vec3(w.x_max + t, w.y_max + t, h), ends});
  w.boxes.push_back({Vec3(w.x_min, w.y_min - t, -0.1), Vec3(w.x_max, w.y_min, h), sides});
  w.boxes.push_back({Vec3(w.x_min, w.y_max, -0.1), Vec3(w.x_max, w.y_max + t, h), sides});
  w.boxes.push_back({Vec3(w.x_min - t, w.y_min - t, h), Vec3(w.x_max + t, w.y_max + t, h + t),
                     Texture::kCeiling});
}

}  // namespace

WorldSpec lab_arena() {
  WorldSpec w;
  w.name = "lab";
  w.x_min = -3.0;
  w.x_max = 7.0;
  w.y_min = -3.0;
  w.y_max = 3.0;
  w.ceiling_height = 3.5;
  w.floor_texture = Texture::kLabFloor;
  // The start line and the target lines of Experiment 1, 10 cm apart (Fig. 7, top).
  for (int i = 0; i <= 30; ++i) w.target_lines_x.push_back(1.5 + 0.1 * i);
  w.target_lines_x.push_back(0.0);
  add_shell(w, Texture::kPoster, Texture::kBrick);
  // Lab furniture: tables and cabinets along the side walls, a pillar.
  w.boxes.push_back({Vec3(-1.0, 2.2, 0.0), Vec3(1.0, 3.0, 0.8), Texture::kMetal});
  w.boxes.push_back({Vec3(3.0, -3.0, 0.0), Vec3(4.2, -2.3, 1.9), Texture::kPoster});
  w.boxes.push_back({Vec3(5.6, 1.6, 0.0), Vec3(6.0, 2.0, 3.5), Texture::kPlainWall});
  w.lighting = {{0.0, 1.0}};
  return w;
}

WorldSpec industrial_arena(double length) {
  WorldSpec w;
  w.name = length >= 19.0 ? "industrial" : "industrial-small";
  w.x_min = -1.5;
  w.x_max = length - 1.5;
  w.y_min = -2.5;
  w.y_max = 2.5;
  w.ceiling_height = 6.0;
  w.floor_texture = Texture::kConcrete;
  const double L = w.x_max - w.x_min;
  // A ramp up to a 0.2 m platform and down again (steepest 10.6 deg), then a rock bed.
  const double x0 = w.x_min + 0.2 * L;
  w.ramps.push_back({x0, 2.0, 0.2});
  w.ramps.push_back({x0 + 3.0, 2.0, -0.2});
  if (x0 + 7.0 < w.x_max - 2.5)
    w.rock_beds.push_back(
        {x0 + 6.0, std::min(x0 + 9.0, w.x_max - 2.5), -1.5, 1.5, 0.06, 0.15, 0.2});
  add_shell(w, Texture::kPlainWall, Texture::kBrick);
  // Side walls of varied texture: posters and equipment along one side, plain along the other.
  for (double x = w.x_min + 1.0; x < w.x_max - 1.0; x += 4.0) {
    w.boxes.push_back({Vec3(x, w.y_max - 0.6, 0.0), Vec3(x + 1.5, w.y_max, 2.0), Texture::kPoster});
    w.boxes.push_back(
        {Vec3(x + 2.0, w.y_min, 0.0), Vec3(x + 2.8, w.y_min + 0.5, 1.2), Texture::kMetal});
  }
  w.boxes.push_back({Vec3(w.x_max - 0.8, -0.4, 0.0), Vec3(w.x_max, 0.4, 6.0), Texture::kPlainWall});
  // Bright, strong shadows, dusk, night (paper §VII-B); the robot's lamp helps in the dark.
  w.lighting = {{0.0, 1.0}, {120.0, 0.35}, {300.0, 0.08}, {500.0, 0.6}, {700.0, 0.05}};
  w.onboard_light = 0.6;
  return w;
}

World::World(WorldSpec spec) : spec_(std::move(spec)) {
  double top = 0.0, level = 0.0, slope = 0.0;
  feature_x_min_ = std::numeric_limits<double>::infinity();
  feature_x_max_ = -std::numeric_limits<double>::infinity();
  for (const Ramp& r : spec_.ramps) {
    level += r.rise;
    top = std::max(top, level);
    slope = std::max(slope, 1.875 * std::abs(r.rise) / r.length);
    feature_x_min_ = std::min(feature_x_min_, r.x_start);
    feature_x_max_ = std::max(feature_x_max_, r.x_start + r.length);
  }
  double rock_top = 0.0, rock_slope = 0.0;
  for (const RockBed& b : spec_.rock_beds) {
    rock_top = std::max(rock_top, b.height);
    // Value noise with quintic interpolation: |grad| <= 1.875 * 2 * height / cell (bilinear of
    // two slopes), plus the edge fade.
    rock_slope = std::max(rock_slope, 3.75 * b.height / b.cell + 1.875 * b.height / b.edge);
    feature_x_min_ = std::min(feature_x_min_, b.x_min);
    feature_x_max_ = std::max(feature_x_max_, b.x_max);
  }
  feature_top_ = top + rock_top;
  max_slope_ = slope + rock_slope;  // a rock bed on a ramp: the slopes add
}

double World::base_floor_height(double x) const {
  double h = 0.0;
  for (const Ramp& r : spec_.ramps) h += r.rise * quintic((x - r.x_start) / r.length);
  return h;
}

double World::base_floor_slope(double x) const {
  double d = 0.0;
  for (const Ramp& r : spec_.ramps)
    d += r.rise / r.length * quintic_rate((x - r.x_start) / r.length);
  return d;
}

double World::value_noise(double x, double y, std::uint64_t salt) const {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  const double u = quintic(x - fx), v = quintic(y - fy);
  const std::uint64_t s = salt ^ spec_.texture_seed;
  const double a = lattice(i, j, s), b = lattice(i + 1, j, s);
  const double c = lattice(i, j + 1, s), d = lattice(i + 1, j + 1, s);
  return (a + (b - a) * u) * (1 - v) + (c + (d - c) * u) * v;
}

double World::rock_height(double x, double y) const {
  double h = 0.0;
  for (const RockBed& b : spec_.rock_beds) {
    if (x <= b.x_min || x >= b.x_max || y <= b.y_min || y >= b.y_max) continue;
    const double fade =
        quintic(std::min({x - b.x_min, b.x_max - x, y - b.y_min, b.y_max - y}) / b.edge);
    h += b.height * fade * value_noise(x / b.cell, y / b.cell, 0x726f636bULL);
  }
  return h;
}

double World::floor_height(double x, double y) const {
  return base_floor_height(x) + rock_height(x, y);
}

Vec3 World::floor_normal(double x, double y) const {
  constexpr double h = 1e-4;
  const double dx = (floor_height(x + h, y) - floor_height(x - h, y)) / (2 * h);
  const double dy = (floor_height(x, y + h) - floor_height(x, y - h)) / (2 * h);
  return Vec3(-dx, -dy, 1.0).normalized();
}

bool World::raycast_floor(const Vec3& o, const Vec3& d, double max_range, double& s_hit) const {
  // Outside the features' x-slab the floor is a level plane; inside it, march with steps that
  // cannot pass the surface (gap / (descent rate + slope * horizontal rate)), then bisect.
  const double level_left = 0.0;
  double level_right = 0.0;
  for (const Ramp& r : spec_.ramps) level_right += r.rise;
  auto gap = [&](double s) {
    const Vec3 p = o + s * d;
    return p.z() - floor_height(p.x(), p.y());
  };
  if (gap(0.0) <= 0.0) return false;  // starts below the floor
  // Pieces of the ray in x: [0, s_a) left of the slab, [s_a, s_b] inside, (s_b, max] right.
  double s_in = 0.0, s_out = max_range;
  const bool has_slab = feature_x_min_ <= feature_x_max_;
  if (has_slab) {
    if (std::abs(d.x()) < 1e-12) {
      if (o.x() < feature_x_min_ || o.x() > feature_x_max_) s_in = s_out = max_range + 1.0;
    } else {
      double a = (feature_x_min_ - o.x()) / d.x(), b = (feature_x_max_ - o.x()) / d.x();
      if (a > b) std::swap(a, b);
      s_in = std::max(a, 0.0);
      s_out = std::min(b, max_range);
    }
  } else {
    s_in = s_out = max_range + 1.0;
  }
  auto plane = [&](double level, double lo, double hi) {
    if (d.z() >= 0.0) return -1.0;
    const double s = (level - o.z()) / d.z();
    return (s >= lo && s <= hi) ? s : -1.0;
  };
  // Before the slab.
  {
    const double hi = std::min(s_in, max_range);
    const double level = (has_slab && o.x() > feature_x_max_) ? level_right : level_left;
    const double s = plane(level, 0.0, hi);
    if (s >= 0.0) {
      s_hit = s;
      return true;
    }
  }
  if (s_in < s_out) {
    const double horiz = std::hypot(d.x(), d.y());
    const double rate = std::max(0.0, -d.z()) + max_slope_ * horiz;
    double s = s_in;
    const double top = feature_top_ + std::max(level_left, level_right);
    // Jump down to the features' top when above it.
    if (o.z() + s * d.z() > top + 1e-9) {
      if (d.z() >= 0.0) {
        s = s_out;  // never comes down into the slab
      } else {
        s = std::max(s, (top - o.z()) / d.z());
      }
    }
    for (int it = 0; it < 4000 && s < s_out; ++it) {
      const double g = gap(s);
      if (g <= 1e-4) {
        // Bisect between the last safe point and here.
        double lo = std::max(s_in, s - 2e-4 / std::max(rate, 1e-6)), hi = s;
        if (gap(lo) <= 0.0) lo = s_in;
        for (int k = 0; k < 30; ++k) {
          const double m = 0.5 * (lo + hi);
          (gap(m) > 0.0 ? lo : hi) = m;
        }
        s_hit = hi;
        return true;
      }
      if (rate <= 0.0) break;
      s += std::max(g / rate, 2e-5);
    }
  }
  // After the slab.
  if (s_out < max_range) {
    const double level = (has_slab && d.x() > 0.0) ? level_right : level_left;
    const double s = plane(level, s_out, max_range);
    if (s >= 0.0) {
      s_hit = s;
      return true;
    }
  }
  return false;
}

bool World::raycast(const Vec3& origin, const Vec3& dir_in, double max_range, RayHit& hit) const {
  const double n = dir_in.norm();
  if (!(n > 0.0)) return false;
  const Vec3 d_world = dir_in / n;
  double best = max_range;
  bool found = false;
  // Boxes: slab test, in the box's own frame when it is turned.
  for (const Box& b : spec_.boxes) {
    Vec3 o = origin, d = d_world;
    double c = 1.0, sn = 0.0;
    if (b.yaw != 0.0) {
      c = std::cos(b.yaw);
      sn = std::sin(b.yaw);
      const Vec3 centre = 0.5 * (b.min + b.max);
      const Vec3 r = origin - centre;
      o = centre + Vec3(c * r.x() + sn * r.y(), -sn * r.x() + c * r.y(), r.z());
      d = Vec3(c * d_world.x() + sn * d_world.y(), -sn * d_world.x() + c * d_world.y(),
               d_world.z());
    }
    double t0 = 0.0, t1 = best;
    int axis = -1;
    double sign = 0.0;
    bool miss = false;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-15) {
        if (o[a] < b.min[a] || o[a] > b.max[a]) {
          miss = true;
          break;
        }
        continue;
      }
      double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
      double s = -1.0;
      if (ta > tb) {
        std::swap(ta, tb);
        s = 1.0;
      }
      if (ta > t0) {
        t0 = ta;
        axis = a;
        sign = s;
      }
      t1 = std::min(t1, tb);
      if (t0 > t1) {
        miss = true;
        break;
      }
    }
    if (miss || axis < 0 || t0 <= 1e-9 || t0 >= best) continue;  // inside a box: no hit
    best = t0;
    found = true;
    hit.normal = Vec3::Zero();
    hit.normal[axis] = sign;
    if (b.yaw != 0.0) {
      const Vec3 local = hit.normal;
      hit.normal = Vec3(c * local.x() - sn * local.y(), sn * local.x() + c * local.y(), local.z());
    }
    hit.texture = b.texture;
  }
  double s_floor = 0.0;
  if (raycast_floor(origin, d_world, best, s_floor) && s_floor < best) {
    best = s_floor;
    found = true;
    const Vec3 p = origin + s_floor * d_world;
    hit.normal = floor_normal(p.x(), p.y());
    hit.texture = rock_height(p.x(), p.y()) > 0.0 ? Texture::kRock : spec_.floor_texture;
    for (const Ramp& r : spec_.ramps)
      if (p.x() > r.x_start && p.x() < r.x_start + r.length) hit.texture = Texture::kMetal;
  }
  if (!found) return false;
  hit.distance = best;
  hit.point = origin + best * d_world;
  return true;
}

namespace {

/// Share of [x - w / 2, x + w / 2] covered by lines [k period, k period + width), k integer: a
/// box filter of the line pattern, exact (its integral F over the period); w = 0 gives 0 or 1.
double line_coverage(double x, double w, double period, double width) {
  if (w <= 1e-9) return std::fmod(x, period) < width ? 1.0 : 0.0;
  const auto integral = [&](double y) {
    const double k = std::floor(y / period);
    return k * width + std::min(y - k * period, width);
  };
  return std::clamp((integral(x + 0.5 * w) - integral(x - 0.5 * w)) / w, 0.0, 1.0);
}

}  // namespace

double World::albedo(const RayHit& hit, const Vec3& pixel_du, const Vec3& pixel_dv) const {
  const Vec3& p = hit.point;
  // Coordinates in the surface's plane, and the pixel's extent along each of them.
  int iu = 0, iv = 1;
  if (std::abs(hit.normal.x()) > 0.7) {
    iu = 1;
    iv = 2;
  } else if (std::abs(hit.normal.y()) > 0.7) {
    iv = 2;
  }
  const double u = p(iu), v = p(iv);
  const double wu = std::abs(pixel_du(iu)) + std::abs(pixel_dv(iu));
  const double wv = std::abs(pixel_du(iv)) + std::abs(pixel_dv(iv));
  // Two crossing sets of lines: the share of the footprint on either.
  const auto grid_coverage = [&](double shift_u, double period_u, double period_v, double width) {
    const double cu = line_coverage(u + shift_u + 1000.0, wu, period_u, width);
    const double cv = line_coverage(v + 1000.0, wv, period_v, width);
    return cu + cv - cu * cv;
  };
  switch (hit.texture) {
    case Texture::kConcrete:
      return 0.55 + 0.05 * (value_noise(u / 0.02, v / 0.02, 1) - 0.5) +
             0.04 * (value_noise(u / 0.7, v / 0.7, 2) - 0.5);
    case Texture::kLabFloor: {
      for (double x : spec_.target_lines_x)
        if (std::abs(p.x() - x) < 0.025) return 0.08;
      return 0.6 + 0.25 * (value_noise(u / 0.05, v / 0.05, 3) - 0.5) +
             0.2 * (value_noise(u / 0.4, v / 0.4, 4) - 0.5);
    }
    case Texture::kBrick: {
      // Bricks of 0.2 x 0.075 m, every other row shifted by half a brick, in 1 cm of mortar.
      const double row = std::floor(v / 0.075);
      const double shift = std::fmod(row, 2.0) * 0.1;
      const double mortar = grid_coverage(shift, 0.2, 0.075, 0.01);
      const double brick =
          0.3 + 0.25 * lattice(static_cast<std::int64_t>(std::floor((u + shift) / 0.2)),
                               static_cast<std::int64_t>(row), 5);
      return mortar * 0.8 + (1.0 - mortar) * brick;
    }
    case Texture::kPoster:
      return std::clamp(0.5 + 1.2 * (value_noise(u / 0.12, v / 0.12, 6) - 0.5) +
                            0.4 * (value_noise(u / 0.03, v / 0.03, 7) - 0.5),
                        0.02, 0.98);
    case Texture::kPlainWall:
      return 0.7 + 0.03 * (value_noise(u / 0.3, v / 0.3, 8) - 0.5);
    case Texture::kRock:
      return std::clamp(0.45 + 0.9 * (value_noise(u / 0.05, v / 0.05, 9) - 0.5), 0.05, 0.95);
    case Texture::kMetal: {
      // Plates of 0.5 m between rivet rows 1.5 cm wide.
      const double rivets = grid_coverage(0.0, 0.5, 0.5, 0.015);
      const double plate = 0.5 + 0.1 * (value_noise(u / 0.1, v / 0.1, 10) - 0.5);
      return rivets * 0.15 + (1.0 - rivets) * plate;
    }
    case Texture::kCeiling:
      return 0.25;
  }
  return 0.5;
}

double World::ambient_light(double t) const {
  const auto& ph = spec_.lighting;
  if (ph.empty()) return 1.0;
  double level = ph.front().ambient;
  for (std::size_t i = 1; i < ph.size(); ++i) {
    const double s = quintic((t - ph[i].start_s) / 2.0);
    level += (ph[i].ambient - ph[i - 1].ambient) * s;
  }
  return std::clamp(level, 0.0, 1.0);
}

}  // namespace legato::sim
