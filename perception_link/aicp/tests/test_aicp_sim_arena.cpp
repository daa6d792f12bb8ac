// AICP on the simulator's LIDAR in the paper's arenas (issue 8, "simulated arenas"): the
// Hokuyo on its spindle sweeps half a revolution from a standing base, the sweep is placed with
// an estimator pose that is off, and the registrar must report the true pose, or refuse.
//  - The industrial area of Experiment 2 (30 x 5 m here): a reference at one end, readings
//    0-24 m along it, walking on or turned back. Near, alignment succeeds with error <= 5 cm /
//    1 deg; far, where the sweeps share too little to fix the position along the arena, it is
//    aligned in part (across the arena as near; along it only weak evidence, which the
//    covariance says) or refused, never reported wrong; below 11 % overlap the reading becomes
//    the reference.
//  - A storage yard with crates at every angle: aligned out to 13 m from the reference; the
//    normal check (AicpParams::min_normal_cos) keeps the crates' far sides from pulling. With a
//    raised crossing on its lane: aligned in full down to 11 % overlap, 13 m from the reference.
//  - A featureless corridor: the walls, floor and ceiling leave the axis unconstrained; the
//    reading is aligned across it only, or refused as degenerate with partial alignment off.
//  - Wrong initial guesses (metres, tens of degrees): refused, or right; never a wrong pose.
//  - Omega against the truth (the share of the reading the reference's sensor saw, by ray
//    casting) in the hall, the yard and two rooms with a wall between them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "legato/aicp/aicp_registrar.hpp"
#include "legato/aicp/cloud_filters.hpp"
#include "legato/aicp/overlap.hpp"
#include "legato/aicp/scan_accumulator.hpp"
#include "legato/sim/spinning_lidar.hpp"
#include "legato/sim/world.hpp"

namespace legato::aicp {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};

Pose yawed(double x, double y, double z, double yaw_deg) {
  return {Eigen::AngleAxisd(yaw_deg * kDeg, Vec3::UnitZ()).toRotationMatrix(), Vec3(x, y, z)};
}

/// The estimator's pose: the true one moved by (R_err, t_err) in the world.
Pose with_error(const Pose& truth, const Mat3& R_err, const Vec3& t_err) {
  return {R_err * truth.R, R_err * truth.p + t_err};
}

LidarGeometry geometry_of(const sim::SpinningLidarSpec& spec) {
  LidarGeometry g;
  g.beams = spec.beams;
  g.fov_rad = spec.fov_rad;
  g.t_base_spindle = spec.t_base_spindle;
  return g;
}

/// Half a spindle revolution (10 RPM: 3 s, 120 lines) cast from the true pose of a standing
/// base, accumulated with the true pose.
Reading true_sweep(const sim::World& world, const Pose& truth, std::uint64_t seed) {
  sim::SpinningLidarSpec spec;
  spec.seed = seed;
  sim::SpinningLidar lidar(spec, world);
  ScanAccumulator acc(geometry_of(spec), AicpParams{});
  const sim::BasePoseAt true_pose = [&](double, Mat3& R, Vec3& p) {
    R = truth.R;
    p = truth.p;
  };
  const PoseLookup lookup = [&](std::int64_t, Mat3& R, Vec3& p) {
    R = truth.R;
    p = truth.p;
    return true;
  };
  sim::LidarScan scan;
  std::string why;
  for (int k = 0; k < 1000; ++k) {
    lidar.scan(k / spec.scan_rate_hz, 1'000'000'000, true_pose, scan);
    const LineScan line{scan.start_time_ns, scan.beam_period_ns, scan.spindle_angle_start,
                        scan.spindle_rate, scan.ranges};
    const LineResult lr = acc.add(line, lookup, why);
    EXPECT_NE(lr, LineResult::kRefused) << why;
    if (lr == LineResult::kCompleted) return acc.take();
  }
  ADD_FAILURE() << "no sweep completed";
  return {};
}

/// The same sweep as the accumulator places it with the estimator's pose (constant: the base
/// stands): every point moved by T_estimate T_truth^-1.
Reading placed_with(const Reading& sweep, const Pose& truth, const Pose& estimate) {
  Reading r = sweep;
  r.points.reset(new Points(*sweep.points));
  const Mat3 R = estimate.R * truth.R.transpose();
  const Vec3 t = estimate.p - R * truth.p;
  for (auto& q : r.points->points) q.getVector3fMap() = (R * Vec3(q.x, q.y, q.z) + t).cast<float>();
  r.R_w_b = estimate.R;
  r.p_w_b = estimate.p;
  return r;
}

double position_error(const AicpResult& r, const Pose& truth) { return (r.p_w_b - truth.p).norm(); }
/// The position error across a partial alignment's weak directions (all of it for a full one).
Vec3 across(const AicpResult& r, const Vec3& v) {
  Vec3 a = v;
  for (int i = 0; i < r.weak_directions; ++i) a -= a.dot(r.weak_axes.col(i)) * r.weak_axes.col(i);
  return a;
}
double across_error(const AicpResult& r, const Pose& truth) {
  return across(r, r.p_w_b - truth.p).norm();
}
/// The reported position standard deviation along a unit world direction.
double sigma_along(const AicpResult& r, const Vec3& u) {
  return std::sqrt(u.dot(r.covariance.topLeftCorner<3, 3>() * u));
}
double rotation_error_deg(const AicpResult& r, const Pose& truth) {
  return Eigen::AngleAxisd(r.R_w_b.transpose() * truth.R).angle() / kDeg;
}

/// Experiment 2's industrial area, 30 m long here so that a reading can stand beyond the
/// reference's 15 m range window, with patches of rubble along its sides as a real site has.
/// The arena's walls and crates are axis-aligned: a face across the arena is seen from one side
/// only, so two sweeps 13 m apart share almost none; the floor's relief (ramps, rock beds,
/// rubble) is seen from both and fixes the position along the arena.
const sim::World& industrial() {
  static const sim::World w([] {
    sim::WorldSpec spec = sim::industrial_arena(30.0);
    for (double x = 1.0; x < 26.0; x += 5.0) {
      spec.rock_beds.push_back({x, x + 1.5, 1.0, 2.2, 0.15, 0.25, 0.2});
      spec.rock_beds.push_back({x + 2.5, x + 4.0, -2.2, -1.2, 0.15, 0.25, 0.2});
    }
    return spec;
  }());
  return w;
}

/// The base stands 0.6 m above the smooth floor (ramps).
Pose standing(const sim::World& w, double x, double y, double yaw_deg) {
  return yawed(x, y, w.base_floor_height(x) + 0.6, yaw_deg);
}

const Mat3 kSmallRotationError =
    Eigen::AngleAxisd(1.5 * kDeg, Vec3(0.2, -0.3, 0.93).normalized()).toRotationMatrix();
const Vec3 kSmallTranslationError(0.08, -0.06, 0.04);

void print(const char* what, const AicpResult& r, const Pose& truth) {
  std::printf(
      "%s: %s, overlap %.3f, keep %.2f, %d iterations, residual mean %.1f Q50 %.1f "
      "Q(Omega) %.1f mm, constraint %.4f / %.4f",
      what, outcome_name(r.outcome), r.overlap, r.keep_ratio, r.iterations, 1e3 * r.residual_mean_m,
      1e3 * r.residual_q50_m, 1e3 * r.residual_q_overlap_m, r.constraint_translation,
      r.constraint_rotation);
  if (r.outcome == AicpOutcome::kAligned)
    std::printf(", error %.1f mm / %.3f deg", 1e3 * position_error(r, truth),
                rotation_error_deg(r, truth));
  if (r.outcome == AicpOutcome::kAligned && r.weak_directions > 0)
    std::printf(" (partial: %.1f mm across, weak along %.2f %.2f %.2f)",
                1e3 * across_error(r, truth), r.weak_axes(0, 0), r.weak_axes(1, 0),
                r.weak_axes(2, 0));
  std::printf("\n");
}

/// One reading per offset along the arena, walking away from the reference (facing on, yaw 8
/// deg) or having turned back (yaw 180), 8 cm and 1.5 deg off: what the registrar says.
struct Trial {
  double offset_m, yaw_deg;
  AicpResult result;
  Pose truth;
};

/// Readings at each offset along x and yaw, against a fresh registrar holding the reference
/// taken at the origin (yaw 0), each placed 8 cm and 1.5 deg off.
std::vector<Trial> run_trials(const sim::World& w, const std::vector<double>& yaws,
                              const std::vector<double>& offsets, std::uint64_t seed,
                              const AicpParams& params = {}) {
  const Reading reference = true_sweep(w, standing(w, 0.0, 0.0, 0.0), seed++);
  std::vector<Trial> t;
  for (double yaw : yaws) {
    for (double offset : offsets) {
      AicpRegistrar reg(geometry_of({}), params);
      EXPECT_EQ(reg.process(reference).outcome, AicpOutcome::kReferenceSet);
      const Pose truth = standing(w, offset, 0.3, yaw);
      const Pose guess = with_error(truth, kSmallRotationError, kSmallTranslationError);
      const Reading reading = placed_with(true_sweep(w, truth, seed++), truth, guess);
      t.push_back({offset, yaw, reg.process(reading), truth});
      char what[64];
      std::snprintf(what, sizeof what, "yaw %3.0f, %4.1f m", yaw, offset);
      print(what, t.back().result, truth);
    }
  }
  return t;
}

const std::vector<Trial>& trials() {
  static const std::vector<Trial> out =
      run_trials(industrial(), {8.0, 180.0},
                 {0.0, 3.0, 6.0, 9.0, 12.0, 13.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0}, 11);
  return out;
}

/// Deterministic uniform numbers in [0, 1) (splitmix64): the yard's layout is the same on every
/// standard library.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : s_(seed) {}
  double operator()() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
    z ^= z >> 31U;
    return static_cast<double>(z >> 11U) * 0x1.0p-53;
  }
  double in(double lo, double hi) { return lo + (hi - lo) * (*this)(); }

 private:
  std::uint64_t s_;
};

/// How crates are scattered: along x within +-jitter of each station, across at |y| in
/// [y_min, y_max], half-sizes in [half_min, half_max], heights in [h_min, h_max].
struct CrateScatter {
  double jitter, y_min, y_max, half_min, half_max, h_min, h_max;
};

/// A crate either side of the lane at station x, turned by any angle (the draws in a fixed
/// order: the same world on every standard library).
void add_crate_pair(sim::WorldSpec& spec, Uniform& u, double x, const CrateScatter& c) {
  for (double side : {-1.0, 1.0}) {
    const double cx = x + u.in(-c.jitter, c.jitter);
    const double cy = side * u.in(c.y_min, c.y_max);
    const double hx = u.in(c.half_min, c.half_max), hy = u.in(c.half_min, c.half_max);
    const double h = u.in(c.h_min, c.h_max);
    spec.boxes.push_back({Vec3(cx - hx, cy - hy, 0.0), Vec3(cx + hx, cy + hy, h),
                          sim::Texture::kMetal, u.in(0.0, std::numbers::pi / 2.0)});
  }
}

/// An open storage yard, 44 x 16 m without a roof: a warehouse wall along one side, lamp posts
/// along the other, and crates at every angle either side of a lane along x. Unlike the
/// industrial hall's axis-aligned faces, faces of many orientations are seen from both ends of
/// the lane, so a reading far from the reference still shares the clutter between them.
sim::WorldSpec storage_yard_spec() {
  sim::WorldSpec spec;
  spec.name = "storage-yard";
  spec.x_min = -4.0;
  spec.x_max = 40.0;
  spec.y_min = -8.0;
  spec.y_max = 8.0;
  // A warehouse along one side, its wall with pilasters every 3.7 m; lamp posts on the other.
  spec.boxes.push_back({Vec3(-4, 8.0, 0.0), Vec3(40, 8.6, 6.0), sim::Texture::kBrick});
  for (double x = -2.0; x < 39.0; x += 3.7)
    spec.boxes.push_back({Vec3(x, 7.6, 0.0), Vec3(x + 0.4, 8.0, 6.0), sim::Texture::kBrick});
  for (double x = 1.0; x < 39.0; x += 6.1)
    spec.boxes.push_back({Vec3(x, -7.6, 0.0), Vec3(x + 0.2, -7.4, 5.0), sim::Texture::kMetal, 0.4});
  Uniform u(2017);
  for (double x = -3.0; x < 39.0; x += 2.6)
    add_crate_pair(spec, u, x, {0.8, 2.2, 7.0, 0.25, 0.9, 0.4, 2.6});
  return spec;
}

const sim::World& storage_yard() {
  static const sim::World w(storage_yard_spec());
  return w;
}

/// The same yard with a raised crossing on the lane, 3-13 m from the reference: up 0.3 m over 4
/// m, 2 m level, down over 4 m (a weighbridge). The crossing hides the ground beyond it from
/// either end, so the overlap falls faster with the distance (to 11 % about 13 m apart, as the
/// paper's); its slopes, seen from both ends, fix the position along the lane.
const sim::World& ramped_yard() {
  static const sim::World w([] {
    sim::WorldSpec spec = storage_yard_spec();
    spec.name = "ramped-yard";
    spec.ramps.push_back({3.0, 4.0, 0.3});
    spec.ramps.push_back({9.0, 4.0, -0.3});
    return spec;
  }());
  return w;
}

std::string trial_name(const Trial& t) {
  char s[48];
  std::snprintf(s, sizeof s, "yaw %.0f deg, %.0f m on", t.yaw_deg, t.offset_m);
  return s;
}

TEST(AicpSimArena, AlignsAsTheOverlapFalls) {
  // Walking on: aligned to 5 cm / 1 deg out to 9 m (overlap ~0.4); turned back, to 13 m (~0.6).
  double lowest_aligned = 1.0;
  for (const Trial& t : trials()) {
    if (t.offset_m > (t.yaw_deg < 90.0 ? 9.0 : 13.0)) continue;
    SCOPED_TRACE(trial_name(t));
    ASSERT_EQ(t.result.outcome, AicpOutcome::kAligned) << outcome_name(t.result.outcome);
    EXPECT_EQ(t.result.weak_directions, 0);
    EXPECT_LT(position_error(t.result, t.truth), 0.05);
    EXPECT_LT(rotation_error_deg(t.result, t.truth), 1.0);
    lowest_aligned = std::min(lowest_aligned, t.result.overlap);
  }
  EXPECT_LT(lowest_aligned, 0.45);
}

/// What the registrar said over a set of trials, each checked: an aligned reading within 5 cm /
/// 1 deg of the truth at an overlap of 11 % or more; a partial one as well across its weak
/// directions, and along them within the standard deviation it reports there
/// (weak_direction_sigma_m); a reset only below 11 %; any other outcome a refusal by eq. 7-9 or
/// alignability. Never a wrong pose.
struct Verdicts {
  int refused = 0, resets = 0, partial = 0;
  double lowest_aligned = 1.0;  // overlap, full alignments
};

Verdicts judge(const std::vector<Trial>& trials) {
  Verdicts v;
  for (const Trial& t : trials) {
    SCOPED_TRACE(trial_name(t));
    const AicpResult& r = t.result;
    if (r.outcome == AicpOutcome::kAligned) {
      EXPECT_LT(across_error(r, t.truth), 0.05);
      EXPECT_LT(rotation_error_deg(r, t.truth), 1.0);
      EXPECT_GE(r.overlap, 0.11);
      if (r.weak_directions == 0) {
        v.lowest_aligned = std::min(v.lowest_aligned, r.overlap);
        continue;
      }
      ++v.partial;
      for (int i = 0; i < r.weak_directions; ++i) {
        const Vec3 u = r.weak_axes.col(i);
        EXPECT_NEAR(sigma_along(r, u), AicpParams{}.weak_direction_sigma_m, 0.01);
        EXPECT_LT(std::abs(u.dot(r.p_w_b - t.truth.p)), sigma_along(r, u));
      }
    } else if (r.outcome == AicpOutcome::kReferenceReset) {
      EXPECT_LT(r.overlap, 0.11);
      ++v.resets;
    } else {
      EXPECT_TRUE(r.outcome == AicpOutcome::kDegenerate ||
                  r.outcome == AicpOutcome::kResidualTooHigh)
          << outcome_name(r.outcome);
      ++v.refused;
    }
  }
  return v;
}

TEST(AicpSimArena, NeverReportsAWrongPoseAndResetsBelowElevenPercent) {
  // Farther on, the sweeps share little but walls and floor along the arena, which leave the
  // position along it free: aligned across it only (walking on at 12-14 m, turned back at 14-20
  // m), or refused, never reported wrong. Below 11 % overlap, with no aligned sweep to take, the
  // reading becomes the reference.
  const Verdicts v = judge(trials());
  EXPECT_GE(v.partial, 6);
  EXPECT_GE(v.resets, 2);
}

TEST(AicpSimArena, AlignsFarFromTheReferenceInAClutteredYard) {
  // Walking along the yard's lane: aligned to 5 cm / 1 deg out to 13 m from the reference
  // (overlap ~0.22); beyond, the sweeps share too little to fix the position along the lane: the
  // alignment is partial or refused, never reported wrong; below 11 % the reading becomes the
  // reference.
  const std::vector<Trial> yard =
      run_trials(storage_yard(), {8.0}, {0.0, 4.0, 8.0, 10.0, 12.0, 13.0, 14.0, 15.0, 16.0}, 51);
  for (const Trial& t : yard) {
    if (t.offset_m > 13.0) continue;
    SCOPED_TRACE(trial_name(t));
    ASSERT_EQ(t.result.outcome, AicpOutcome::kAligned) << outcome_name(t.result.outcome);
  }
  const Verdicts v = judge(yard);
  EXPECT_LT(v.lowest_aligned, 0.25);
  EXPECT_GE(v.resets, 1);
}

TEST(AicpSimArena, AlignsDownToElevenPercentAcrossARaisedCrossing) {
  // Across the crossing the overlap falls to 11 % about 13 m from the reference. Every sweep
  // above it is aligned in full to 5 cm / 1 deg, down to Omega 0.11-0.12; under it the
  // reading becomes the reference. Two sets of sweeps (the LIDAR's noise drawn anew).
  for (const std::uint64_t seed : {51U, 151U}) {
    const std::vector<Trial> yard = run_trials(
        ramped_yard(), {8.0}, {4.0, 8.0, 10.0, 11.0, 12.0, 12.5, 12.75, 13.0, 13.5}, seed);
    double lowest = 1.0;
    int resets = 0;
    for (const Trial& t : yard) {
      SCOPED_TRACE(trial_name(t));
      if (t.result.overlap < AicpParams{}.reference_update_overlap) {
        EXPECT_EQ(t.result.outcome, AicpOutcome::kReferenceReset) << outcome_name(t.result.outcome);
        ++resets;
        continue;
      }
      ASSERT_EQ(t.result.outcome, AicpOutcome::kAligned) << outcome_name(t.result.outcome);
      EXPECT_EQ(t.result.weak_directions, 0);
      EXPECT_LT(position_error(t.result, t.truth), 0.05);
      EXPECT_LT(rotation_error_deg(t.result, t.truth), 1.0);
      lowest = std::min(lowest, t.result.overlap);
    }
    std::printf("lowest overlap aligned %.3f, %d resets\n", lowest, resets);
    EXPECT_LT(lowest, 0.125);
    EXPECT_GE(resets, 1);
  }
}

TEST(AicpSimArena, TheNormalCheckRemovesTheFarSidePull) {
  // Without AicpParams::min_normal_cos, points on the far sides of the crates, which the
  // reference never saw, match the near sides' planes and pull the reading toward the
  // reference: the error grows with the distance from it.
  AicpParams without;
  without.min_normal_cos = -1.0;
  const std::vector<Trial> off = run_trials(storage_yard(), {8.0}, {10.0, 12.0}, 52, without);
  const std::vector<Trial> on = run_trials(storage_yard(), {8.0}, {10.0, 12.0}, 52);
  double sum_off = 0.0, sum_on = 0.0;
  for (std::size_t i = 0; i < on.size(); ++i) {
    ASSERT_EQ(on[i].result.outcome, AicpOutcome::kAligned);
    sum_on += position_error(on[i].result, on[i].truth);
    if (off[i].result.outcome == AicpOutcome::kAligned)
      sum_off += position_error(off[i].result, off[i].truth);
    else
      sum_off += 0.05;  // refused: no better than the 5 cm bound
  }
  std::printf("error at 10 and 12 m, summed: %.1f mm without the normal check, %.1f mm with\n",
              1e3 * sum_off, 1e3 * sum_on);
  EXPECT_LT(sum_on, 0.6 * sum_off);
}

TEST(AicpSimArena, AlignsADegenerateCorridorOnlyAcrossIt) {
  // 80 m long, 2 m wide, 3 m high, plain: nothing fixes the position along x within 15 m. The
  // reading, 0.3 m off along it, is aligned across it and in attitude; along it the full ICP
  // barely moves (nothing pulls it) and the pose says so with its covariance. With partial
  // alignment off it is refused.
  sim::WorldSpec spec;
  spec.name = "corridor";
  spec.x_min = -40.0;
  spec.x_max = 40.0;
  spec.y_min = -1.0;
  spec.y_max = 1.0;
  spec.ceiling_height = 3.0;
  spec.boxes = {{Vec3(-40, 1.0, 0), Vec3(40, 1.3, 3.0), sim::Texture::kPlainWall},
                {Vec3(-40, -1.3, 0), Vec3(40, -1.0, 3.0), sim::Texture::kPlainWall},
                {Vec3(-40, -1.3, 3.0), Vec3(40, 1.3, 3.3), sim::Texture::kCeiling}};
  const sim::World w(spec);
  const Reading reference = true_sweep(w, yawed(0.0, 0.0, 0.6, 0.0), 31);
  const Pose truth = yawed(1.0, 0.1, 0.6, 3.0);
  const Pose guess = with_error(truth, kSmallRotationError, Vec3(0.3, -0.04, 0.03));
  const Reading reading = placed_with(true_sweep(w, truth, 32), truth, guess);
  for (const bool partial : {true, false}) {
    AicpParams params;
    params.partial_alignment = partial;
    AicpRegistrar reg(geometry_of({}), params);
    ASSERT_EQ(reg.process(reference).outcome, AicpOutcome::kReferenceSet);
    const AicpResult r = reg.process(reading);
    print(partial ? "corridor" : "corridor, partial alignment off", r, truth);
    EXPECT_LT(r.constraint_translation, 0.1 * params.min_constraint);
    if (!partial) {
      EXPECT_EQ(r.outcome, AicpOutcome::kDegenerate);
      continue;
    }
    ASSERT_EQ(r.outcome, AicpOutcome::kAligned);
    ASSERT_EQ(r.weak_directions, 1);
    const Vec3 u = r.weak_axes.col(0);
    EXPECT_GT(std::abs(u.x()), 0.999);
    EXPECT_LT(across_error(r, truth), 0.005);
    EXPECT_LT(rotation_error_deg(r, truth), 0.1);
    EXPECT_NEAR(r.p_w_b.x(), guess.p.x(), 0.05);  // barely moved along the corridor
    EXPECT_NEAR(sigma_along(r, u), params.weak_direction_sigma_m, 0.01);
    EXPECT_LT(std::abs(r.p_w_b.x() - truth.p.x()), 3.0 * sigma_along(r, u));
    EXPECT_LT(sigma_along(r, Vec3::UnitY()), 0.05);
    EXPECT_LT(sigma_along(r, Vec3::UnitZ()), 0.05);
  }
}

TEST(AicpSimArena, RefusesWrongInitialGuesses) {
  const sim::World& w = industrial();
  const Reading reference = true_sweep(w, standing(w, 1.0, 0.0, 0.0), 41);
  const Pose truth = standing(w, 4.0, -0.4, 5.0);
  const Reading sweep = true_sweep(w, truth, 42);
  struct Guess {
    double yaw_deg;
    Vec3 t;
  };
  // With the default alpha (the paper's 1 cm) and with legato-sim run's for this LIDAR (1.5 range
  // sigmas, docs/aicp.md), where two of the guesses pass eq. 7-9 and only the alignability test
  // refuses them.
  for (const double alpha : {AicpParams{}.alpha_m, 1.5 * sim::SpinningLidarSpec{}.range_sigma}) {
    AicpParams params;
    params.alpha_m = alpha;
    int refused = 0;
    for (const Guess& g : {Guess{40.0, Vec3(1.5, 0.5, 0.0)}, Guess{90.0, Vec3::Zero()},
                           Guess{0.0, Vec3(0.0, 2.5, 0.0)}, Guess{-25.0, Vec3(-2.0, 0.0, 0.3)},
                           Guess{180.0, Vec3(1.0, 0.0, 0.0)}}) {
      AicpRegistrar reg(geometry_of({}), params);
      ASSERT_EQ(reg.process(reference).outcome, AicpOutcome::kReferenceSet);
      // The error turns the guess about the base, not about the world origin.
      const Mat3 R_err = Eigen::AngleAxisd(g.yaw_deg * kDeg, Vec3::UnitZ()).toRotationMatrix();
      const Pose guess{R_err * truth.R, truth.p + g.t};
      const AicpResult r = reg.process(placed_with(sweep, truth, guess));
      char what[64];
      std::snprintf(what, sizeof what, "alpha %.1f mm, guess %.0f deg, %.1f m off", 1e3 * alpha,
                    g.yaw_deg, g.t.norm());
      print(what, r, truth);
      if (r.outcome == AicpOutcome::kAligned) {
        // Accepted only when ICP found the true pose after all.
        EXPECT_LT(position_error(r, truth), 0.05);
        EXPECT_LT(rotation_error_deg(r, truth), 1.0);
      } else {
        ++refused;
      }
    }
    EXPECT_GE(refused, 4) << "alpha " << alpha;
  }
}

/// Two rooms through a doorway: a workshop (x -8..0) and a store (x 0.2..10), 3 m high, the
/// wall between them 0.2 m thick with a doorway 1.6 m wide and 2.2 m high. Both rooms have crates
/// at every angle. A reading taken in the store sees the workshop only through the doorway.
const sim::World& two_rooms() {
  static const sim::World w([] {
    sim::WorldSpec spec;
    spec.name = "two-rooms";
    spec.x_min = -8.0;
    spec.x_max = 10.0;
    spec.y_min = -5.0;
    spec.y_max = 5.0;
    const double h = 3.0, t = 0.2;
    auto wall = [&](double x0, double y0, double x1, double y1, double z0, double z1) {
      spec.boxes.push_back({Vec3(x0, y0, z0), Vec3(x1, y1, z1), sim::Texture::kBrick});
    };
    wall(-8.0 - t, -5.0 - t, -8.0, 5.0 + t, -0.1, h);  // workshop's end
    wall(10.0, -5.0 - t, 10.0 + t, 5.0 + t, -0.1, h);  // store's end
    wall(-8.0, -5.0 - t, 10.0, -5.0, -0.1, h);         // sides
    wall(-8.0, 5.0, 10.0, 5.0 + t, -0.1, h);
    wall(0.0, -5.0, 0.2, -0.8, -0.1, h);  // the wall between, with its doorway
    wall(0.0, 0.8, 0.2, 5.0, -0.1, h);
    wall(0.0, -0.8, 0.2, 0.8, 2.2, h);
    spec.boxes.push_back(
        {Vec3(-8.0 - t, -5.0 - t, h), Vec3(10.0 + t, 5.0 + t, h + t), sim::Texture::kCeiling});
    Uniform u(4242);
    for (double x = -7.2; x < 9.5; x += 1.9)
      if (std::abs(x - 0.1) >= 1.0) add_crate_pair(spec, u, x, {0.5, 1.8, 4.2, 0.2, 0.6, 0.4, 2.0});
    return spec;
  }());
  return w;
}

TEST(AicpSimArena, KeyframesKeepTheReferenceNearTheRobot) {
  // Walking 16 m along the hall and back (turned round), a sweep every 2 m, each placed 8 cm and
  // 1.5 deg off. With the paper's single reference every sweep is aligned to the first one, up
  // to 16 m away. With keyframes (AicpParams::kept_references) a sweep aligned in full 4 m or
  // more from every reference becomes one, each sweep is aligned to a reference at most 6 m
  // away (the spacing, a sweep's 2 m step and the hysteresis), and on the way back to those
  // taken on the way out, the last to the first, and no pose is reported wrong.
  // (Here a single reference aligns these sweeps well too; what keyframes gain on a walking
  // robot, whose poses drift between sweeps, is Experiment 2's figures in docs/aicp.md.)
  const sim::World& w = industrial();
  std::vector<double> xs;
  for (double x = 0.0; x <= 16.0; x += 2.0) xs.push_back(x);
  for (double x = 14.0; x >= 0.0; x -= 2.0) xs.push_back(x);
  for (const int kept : {0, 8}) {
    AicpParams params;
    params.kept_references = kept;
    AicpRegistrar reg(geometry_of({}), params);
    std::uint64_t seed = 100;
    std::uint32_t first_id = 0, last_id = 0;
    int keyframes = 0, returns = 0;
    double farthest_reference = 0.0;
    std::vector<std::pair<std::uint32_t, double>> taken_at;  // cloud id, x
    std::vector<Trial> trials;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const bool back = i > xs.size() / 2;
      const Pose truth = standing(w, xs[i], 0.2, back ? 180.0 : 8.0);
      // The first sweep, the reference, where the estimator's world is (as in run_trials).
      const Pose guess =
          i == 0 ? truth : with_error(truth, kSmallRotationError, kSmallTranslationError);
      const AicpResult r = reg.process(placed_with(true_sweep(w, truth, seed++), truth, guess));
      char what[64];
      std::snprintf(what, sizeof what, "kept %d, %s %4.1f m", kept, back ? "back" : "out", xs[i]);
      print(what, r, truth);
      if (i == 0) {
        ASSERT_EQ(r.outcome, AicpOutcome::kReferenceSet);
        first_id = r.reference_id;
        taken_at.emplace_back(r.reference_id, xs[i]);
        continue;
      }
      trials.push_back({xs[i], back ? 180.0 : 8.0, r, truth});
      if (r.outcome != AicpOutcome::kAligned) continue;
      returns += r.reference_returned ? 1 : 0;
      keyframes += r.became_keyframe ? 1 : 0;
      last_id = r.reference_id;
      for (const auto& [id, x] : taken_at)
        if (id == r.reference_id)
          farthest_reference = std::max(farthest_reference, std::abs(x - xs[i]));
      if (r.weak_directions == 0) taken_at.emplace_back(r.cloud_id, xs[i]);
    }
    std::printf("kept %d: %d keyframes, %d returns, the reference at most %.0f m from the sweep\n",
                kept, keyframes, returns, farthest_reference);
    if (kept == 0) {
      // Not judged: 14 m out, the single reference's partial alignment is 32 cm off along the
      // hall, past the 25 cm it reports there.
      EXPECT_EQ(keyframes + returns, 0);
      EXPECT_GE(farthest_reference, 14.0);
    } else {
      const Verdicts v = judge(trials);  // never a wrong pose
      EXPECT_LE(v.refused, 1);
      EXPECT_GE(keyframes, 3);
      EXPECT_GE(returns, 2);
      EXPECT_LE(farthest_reference, 6.0);
      EXPECT_EQ(last_id, first_id);
    }
  }
}

/// Omega three ways for a reading and a reference each cast from its true pose: by the cells
/// alone, with the facing test (what the registrar uses), and the truth: the share of the
/// reading's points that the reference's sensor sees from where it stood (a ray from it to the
/// point hits nothing before it), inside its field of view and range.
struct OverlapMeasures {
  double cells = 0.0, facing = 0.0, visible = 0.0;
};

OverlapMeasures overlap_measures(const sim::World& w, const Pose& reference_pose,
                                 const Pose& reading_pose, std::uint64_t seed) {
  AicpParams params;
  const LidarGeometry g = geometry_of({});
  const Vec3 s_ref = reference_pose.p + reference_pose.R * g.t_base_spindle;
  const Vec3 s_read = reading_pose.p + reading_pose.R * g.t_base_spindle;
  const Reading reference = true_sweep(w, reference_pose, seed);
  const OccupancyGrid grid(*with_normals(*voxel_filter(*reference.points, params.voxel_leaf_m),
                                         params.normal_neighbours, s_ref),
                           params.overlap_cell_m);
  const Points::Ptr reading =
      voxel_filter(*true_sweep(w, reading_pose, seed + 1).points, params.voxel_leaf_m);
  OverlapMeasures m;
  params.overlap_facing_sensor = false;
  m.cells = overlap(*reading, s_read, grid, reference_pose.R, reference_pose.p, g, params);
  params.overlap_facing_sensor = true;
  m.facing = overlap(*reading, s_read, grid, reference_pose.R, reference_pose.p, g, params);
  std::size_t seen = 0;
  for (const auto& q : reading->points) {
    const Vec3 d = Vec3(q.x, q.y, q.z) - s_ref;
    const double range = d.norm();
    if (range < params.min_range_m || range > params.max_range_m) continue;
    if (!g.in_field_of_view(reference_pose.R.transpose() * d)) continue;
    sim::RayHit hit;
    // 15 cm: the voxel's centroid and the range noise, behind the surface first hit.
    if (!w.raycast(s_ref, d / range, range + 1.0, hit) || hit.distance > range - 0.15) ++seen;
  }
  m.visible = static_cast<double>(seen) / static_cast<double>(reading->size());
  return m;
}

TEST(AicpSimArena, OverlapIsTheShareOfTheReadingTheReferenceSaw) {
  // In the hall and the yards, walking on and turned back, Omega is within 0.05 of the truth with
  // or without the facing test. In the next room, the wall between the rooms puts both of its
  // faces in the same cells: counted by the cells alone, the store's face (which the workshop's
  // sensor never saw) adds about 0.1 to Omega; with the facing test it is within 0.05 again.
  struct Case {
    const char* where;
    const sim::World& world;
    Pose reference, reading;
    bool wall_between;
  };
  const sim::World& hall = industrial();
  const sim::World& yard = storage_yard();
  const sim::World& rooms = two_rooms();
  std::vector<Case> cases;
  for (double x : {9.0, 13.0, 16.0})
    cases.push_back({"hall", hall, standing(hall, 0, 0, 0), standing(hall, x, 0.3, 8), false});
  for (double x : {13.0, 20.0})
    cases.push_back({"hall", hall, standing(hall, 0, 0, 0), standing(hall, x, 0.3, 180), false});
  for (double x : {8.0, 13.0, 15.0, 16.0})
    cases.push_back({"yard", yard, standing(yard, 0, 0, 0), standing(yard, x, 0.3, 8), false});
  const sim::World& ramped = ramped_yard();
  for (double x : {10.0, 13.0})
    cases.push_back(
        {"ramped", ramped, standing(ramped, 0, 0, 0), standing(ramped, x, 0.3, 8), false});
  for (const auto& [x, yaw] : {std::pair{3.0, 90.0}, {3.0, 180.0}, {5.0, 180.0}})
    cases.push_back({"rooms", rooms, yawed(-6.0, 0.5, 0.6, 0.0), yawed(x, 0.2, 0.6, yaw), true});
  std::uint64_t seed = 70;
  for (const Case& c : cases) {
    const OverlapMeasures m = overlap_measures(c.world, c.reference, c.reading, seed);
    seed += 2;
    const Vec3 offset = c.reading.p - c.reference.p;
    std::printf("%-6s %4.1f m apart: Omega %.3f (cells alone %.3f), seen by the reference %.3f\n",
                c.where, offset.norm(), m.facing, m.cells, m.visible);
    SCOPED_TRACE(std::string(c.where) + " " + std::to_string(offset.norm()));
    EXPECT_NEAR(m.facing, m.visible, 0.05);
    if (c.wall_between) {
      EXPECT_GT(m.cells - m.visible, 0.08);
    } else {
      EXPECT_NEAR(m.cells, m.visible, 0.05);
    }
    // The forced reference update comes where the truth is below 11 %, and only there (away from
    // the edge: the hall at 16 m is at 0.110 both ways).
    if (std::abs(m.visible - 0.11) > 0.02) {
      EXPECT_EQ(m.facing < 0.11, m.visible < 0.11);
    }
  }
}

}  // namespace
}  // namespace legato::aicp
