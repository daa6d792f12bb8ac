// AICP's parts on synthetic scenes with known answers: the point-to-plane ICP and its trimmed
// filter, the registrar's success tests, alignability and reference handling, the overlap, the
// scan accumulator, and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "legato/aicp/aicp_registrar.hpp"
#include "legato/aicp/cloud_filters.hpp"
#include "legato/aicp/cloud_io.hpp"
#include "legato/aicp/overlap.hpp"
#include "legato/aicp/scan_accumulator.hpp"
#include "scene.hpp"

namespace legato::aicp {
namespace {

Mat3 rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Vec3::UnitZ()) * Eigen::AngleAxisd(p, Vec3::UnitY()) *
          Eigen::AngleAxisd(r, Vec3::UnitX()))
      .toRotationMatrix();
}

double angle_deg(const Mat3& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi; }

/// A reading of `scene` whose estimator pose is off by T_err (so its points are T_err^-1 of
/// the true ones): the registrar should find T_err and report the true pose (identity).
Reading reading_with_error(const Points& scene, const Mat3& R_err, const Vec3& t_err) {
  Reading r;
  r.R_w_b = R_err.transpose();
  r.p_w_b = -(R_err.transpose() * t_err);
  r.points = test::transformed(scene, r.R_w_b, r.p_w_b);
  r.end_ns = 1'000'000'000;
  r.lines = 120;
  return r;
}

Reading reading_at(const Points& scene) {
  return reading_with_error(scene, Mat3::Identity(), Vec3::Zero());
}

TEST(PointToPlaneIcp, RecoversAKnownMotion) {
  AicpParams params;
  const Points::Ptr ref_pts = voxel_filter(*test::room(0.005, 1), params.voxel_leaf_m);
  const PointsWithNormals::Ptr ref = with_normals(*ref_pts, params.normal_neighbours, {0, 0, 1});
  const MatchTarget target(ref);
  const Mat3 R_err = rpy(0.02, -0.015, 0.035);  // 2.4 deg
  const Vec3 t_err(0.12, -0.08, 0.04);
  const Reading r = reading_with_error(*test::room(0.005, 2), R_err, t_err);
  const PointsWithNormals::Ptr reading = with_normals(*voxel_filter(*r.points, params.voxel_leaf_m),
                                                      params.normal_neighbours, r.p_w_b);
  const IcpResult icp = point_to_plane_icp(*reading, target, 0.7, params);
  EXPECT_TRUE(icp.converged);
  EXPECT_LT((icp.t - t_err).norm(), 0.005);
  EXPECT_LT(angle_deg(icp.R * R_err.transpose()), 0.1);
  EXPECT_LT(quantile(icp.kept_residuals, 0.5), 0.005);
  EXPECT_GT(icp.kept, 1000);
}

TEST(PointToPlaneIcp, TrimmedFilterIgnoresClutter) {
  AicpParams params;
  const PointsWithNormals::Ptr ref =
      with_normals(*voxel_filter(*test::room(0.005, 1), params.voxel_leaf_m), 12, {0, 0, 1});
  const MatchTarget target(ref);
  Points::Ptr scene = test::room(0.005, 3);
  // Clutter the reference never saw (people, a moved chair): a 1 m block of points in the room.
  std::mt19937_64 rng(9);
  test::sample_plane(*scene, {0, 0, 0.3}, {1.2, 0, 0}, {0, 0, 1.5}, 0.03, 0.005, rng);
  test::sample_plane(*scene, {0, 0, 0.3}, {0, 1.2, 0}, {0, 0, 1.5}, 0.03, 0.005, rng);
  const Mat3 R_err = rpy(0.0, 0.01, -0.03);
  const Vec3 t_err(-0.1, 0.15, 0.0);
  const Reading r = reading_with_error(*scene, R_err, t_err);
  const PointsWithNormals::Ptr reading =
      with_normals(*voxel_filter(*r.points, params.voxel_leaf_m), 12, r.p_w_b);
  const IcpResult icp = point_to_plane_icp(*reading, target, 0.6, params);
  EXPECT_LT((icp.t - t_err).norm(), 0.01);
  EXPECT_LT(angle_deg(icp.R * R_err.transpose()), 0.2);
}

// The registrar's scenes have 3 mm of noise on the planes: the Omega-quantile of eq. 9 must stay
// below alpha = 1 cm, about 1.5 sigma at Omega ~ 0.9.
constexpr double kNoise = 0.003;

TEST(AicpRegistrar, AlignsAndReportsTheTruePose) {
  AicpRegistrar reg(LidarGeometry{}, AicpParams{});
  const AicpResult first = reg.process(reading_at(*test::room(kNoise, 1)));
  EXPECT_EQ(first.outcome, AicpOutcome::kReferenceSet);
  const AicpResult a = reg.process(
      reading_with_error(*test::room(kNoise, 2), rpy(0.01, 0.0, 0.03), {0.2, -0.1, 0.05}));
  ASSERT_EQ(a.outcome, AicpOutcome::kAligned) << outcome_name(a.outcome);
  EXPECT_LT(a.p_w_b.norm(), 0.01);  // the true pose: identity
  EXPECT_LT(angle_deg(a.R_w_b), 0.2);
  EXPECT_GT(a.overlap, 0.5);
  EXPECT_LT(a.residual_mean_m, 0.01);
  EXPECT_LT(a.residual_q50_m, 0.01);
  EXPECT_GT(a.constraint_translation, 0.02);
  EXPECT_EQ(a.reference_id, first.reference_id);
  // The covariance: positive definite, centimetres and tenths of a degree.
  EXPECT_EQ(Eigen::LLT<Matrix6>(a.covariance).info(), Eigen::Success);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(std::sqrt(a.covariance(i, i)), 0.009);
    EXPECT_LT(std::sqrt(a.covariance(i, i)), 0.05);
    EXPECT_LT(std::sqrt(a.covariance(i + 3, i + 3)), 0.01);
  }
}

TEST(AicpRegistrar, AlignsADegenerateCorridorOnlyAcrossItsAxis) {
  // Floor and two walls: nothing fixes x. The reading, 0.3 m off along x and 5 cm across, is
  // aligned across the corridor; along x it stays about where the estimator put it, with a
  // covariance that says so. With partial_alignment off it is refused.
  for (const bool partial : {true, false}) {
    AicpParams params;
    params.partial_alignment = partial;
    AicpRegistrar reg(LidarGeometry{}, params);
    reg.process(reading_at(*test::corridor(kNoise, 1)));
    const Vec3 t_err(0.3, 0.05, 0.02);
    const Reading r = reading_with_error(*test::corridor(kNoise, 2), Mat3::Identity(), t_err);
    const AicpResult a = reg.process(r);
    EXPECT_LT(a.constraint_translation, 0.02)
        << "partial alignment " << partial;  // nothing fixes x
    if (!partial) {
      EXPECT_EQ(a.outcome, AicpOutcome::kDegenerate) << outcome_name(a.outcome);
      continue;
    }
    ASSERT_EQ(a.outcome, AicpOutcome::kAligned) << outcome_name(a.outcome);
    ASSERT_EQ(a.weak_directions, 1);
    EXPECT_GT(std::abs(a.weak_axes.col(0).x()), 0.999);
    // Across: the true pose (identity); along x: near the estimator's, within its sigma there.
    EXPECT_LT(std::hypot(a.p_w_b.y(), a.p_w_b.z()), 0.005);
    EXPECT_NEAR(a.p_w_b.x(), r.p_w_b.x(), 0.05);
    EXPECT_LT(angle_deg(a.R_w_b), 0.1);
    EXPECT_NEAR(std::sqrt(a.covariance(0, 0)), params.weak_direction_sigma_m, 0.01);
    EXPECT_LT(std::abs(a.p_w_b.x()), 3.0 * params.weak_direction_sigma_m);
    EXPECT_LT(std::sqrt(a.covariance(1, 1)), 0.05);
    EXPECT_LT(std::sqrt(a.covariance(2, 2)), 0.05);
    EXPECT_EQ(Eigen::LLT<Matrix6>(a.covariance).info(), Eigen::Success);
  }
}

TEST(AicpRegistrar, RefusesAWrongInitialGuess) {
  AicpRegistrar reg(LidarGeometry{}, AicpParams{});
  reg.process(reading_at(*test::room(kNoise, 1)));
  // 1.5 m and 40 deg off: ICP settles on a wrong alignment or finds no matches.
  const AicpResult a =
      reg.process(reading_with_error(*test::room(kNoise, 2), rpy(0, 0, 0.7), {1.5, 1.0, 0.0}));
  EXPECT_NE(a.outcome, AicpOutcome::kAligned)
      << outcome_name(a.outcome) << ": " << a.p_w_b.transpose() << ", " << angle_deg(a.R_w_b)
      << " deg, residual " << a.residual_mean_m << " Q(Omega) " << a.residual_q_overlap_m
      << " overlap " << a.overlap << " matched " << a.matched_fraction << " c "
      << a.constraint_translation << " / " << a.constraint_rotation;
}

TEST(AicpRegistrar, ForcedReferenceUpdateTakesTheLatestAlignedCloud) {
  // Without kept references (the paper's single reference), and with them: walking back to the
  // start, the reading is aligned to the first reference again instead of to the latest one.
  for (const int kept : {0, 8}) {
    SCOPED_TRACE(kept);
    AicpParams params;
    params.kept_references = kept;
    AicpRegistrar reg(LidarGeometry{}, params);
    const AicpResult first = reg.process(reading_at(*test::room(kNoise, 1)));
    EXPECT_EQ(first.outcome, AicpOutcome::kReferenceSet);
    EXPECT_EQ(first.reference_generation, 0);
    // Far away (no overlap) and nothing aligned yet: the reading becomes the reference.
    const Points::Ptr far = test::transformed(*test::room(kNoise, 4), Mat3::Identity(), {40, 0, 0});
    Reading r = reading_at(*far);
    r.p_w_b = Vec3(40, 0, 0);
    const AicpResult reset = reg.process(r);
    EXPECT_EQ(reset.outcome, AicpOutcome::kReferenceReset);
    EXPECT_LT(reset.overlap, 0.11);
    EXPECT_EQ(reset.reference_generation, 1);
    Reading r2 =
        reading_at(*test::transformed(*test::room(kNoise, 5), Mat3::Identity(), {40.1, 0, 0}));
    r2.p_w_b = Vec3(40, 0, 0);
    const AicpResult aligned = reg.process(r2);
    ASSERT_EQ(aligned.outcome, AicpOutcome::kAligned)
        << outcome_name(aligned.outcome) << " mean " << aligned.residual_mean_m << " q50 "
        << aligned.residual_q50_m << " qO " << aligned.residual_q_overlap_m << " overlap "
        << aligned.overlap << " it " << aligned.iterations << " kept " << aligned.kept;
    EXPECT_EQ(aligned.reference_id, reset.reference_id);
    EXPECT_FALSE(aligned.reference_returned);    // the first one overlaps nothing here
    EXPECT_NEAR(aligned.p_w_b.x(), 39.9, 0.01);  // the reading was 0.1 m off
    // Back at the start, 5 cm off.
    const AicpResult back =
        reg.process(reading_with_error(*test::room(kNoise, 6), Mat3::Identity(), {0.05, 0, 0}));
    EXPECT_TRUE(back.reference_updated);
    EXPECT_NE(back.reference_id, reset.reference_id);
    if (kept == 0) {
      // Overlap 0 with the reference at 40 m: it becomes the cloud aligned just now, which
      // overlaps nothing either.
      EXPECT_FALSE(back.reference_returned);
      EXPECT_NE(back.outcome, AicpOutcome::kAligned);
      continue;
    }
    ASSERT_EQ(back.outcome, AicpOutcome::kAligned) << outcome_name(back.outcome);
    EXPECT_TRUE(back.reference_returned);
    EXPECT_EQ(back.reference_id, first.reference_id);
    EXPECT_EQ(back.reference_generation, 0);
    EXPECT_LT(back.p_w_b.norm(), 0.005);
  }
}

/// Boards 0.15 m in front of walls or above the floor: things that appear in a room after its
/// reference was taken (matched to the wall behind them, 15 cm off).
void add_boards(Points& scene, bool long_walls, bool short_walls_and_platform, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  if (long_walls) {
    test::sample_plane(scene, {-2, -2.85, 0.2}, {8, 0, 0}, {0, 0, 2.5}, 0.06, kNoise, rng);
    test::sample_plane(scene, {-2, 2.85, 0.2}, {8, 0, 0}, {0, 0, 2.5}, 0.06, kNoise, rng);
  }
  if (short_walls_and_platform) {
    test::sample_plane(scene, {-1.85, -3, 0.2}, {0, 6, 0}, {0, 0, 2.5}, 0.06, kNoise, rng);
    test::sample_plane(scene, {5.85, -3, 0.2}, {0, 6, 0}, {0, 0, 2.5}, 0.06, kNoise, rng);
    test::sample_plane(scene, {-2, -3, 0.15}, {4, 0, 0}, {0, 6, 0}, 0.06, kNoise, rng);
  }
}

TEST(AicpRegistrar, ARefusedReadingIsAlignedAgainstTheLatestAlignedCloud) {
  // The room changes while the robot walks: the boards along the long walls are there by the
  // first reading (by area 23 % of its surface: the trimmed filter keeps them out, it aligns),
  // the rest by the second (41 % new against the reference: eq. 9 fails). Against the first
  // reading, which has the long boards, the second is 23 % new again and aligns.
  for (const bool on_refusal : {false, true}) {
    AicpParams params;
    params.reference_update_on_refusal = on_refusal;
    AicpRegistrar reg(LidarGeometry{}, params);
    const AicpResult first = reg.process(reading_at(*test::room(kNoise, 1)));
    ASSERT_EQ(first.outcome, AicpOutcome::kReferenceSet);
    Points::Ptr scene1 = test::room(kNoise, 2);
    add_boards(*scene1, true, false, 12);
    const AicpResult a1 =
        reg.process(reading_with_error(*scene1, rpy(0.0, 0.0, 0.01), {0.05, -0.03, 0.0}));
    ASSERT_EQ(a1.outcome, AicpOutcome::kAligned)
        << outcome_name(a1.outcome) << " qO " << a1.residual_q_overlap_m;
    Points::Ptr scene2 = test::room(kNoise, 3);
    add_boards(*scene2, true, true, 13);
    const Mat3 R_err = rpy(0.0, 0.0, -0.01);
    const AicpResult a2 = reg.process(reading_with_error(*scene2, R_err, {-0.04, 0.05, 0.0}));
    if (!on_refusal) {
      EXPECT_EQ(a2.outcome, AicpOutcome::kResidualTooHigh)
          << outcome_name(a2.outcome) << " qO " << a2.residual_q_overlap_m;
      EXPECT_FALSE(a2.reference_updated);
      EXPECT_EQ(a2.reference_id, first.reference_id);
      continue;
    }
    ASSERT_EQ(a2.outcome, AicpOutcome::kAligned)
        << outcome_name(a2.outcome) << " qO " << a2.residual_q_overlap_m;
    EXPECT_TRUE(a2.reference_updated);
    EXPECT_NE(a2.reference_id, first.reference_id);
    EXPECT_LT(a2.residual_q_overlap_m, params.alpha_m);
    EXPECT_LT(a2.p_w_b.norm(), 0.01);  // the true pose, through the first reading's alignment
    EXPECT_LT(angle_deg(a2.R_w_b), 0.2);
  }
}

TEST(AicpRegistrar, RefusesBadInput) {
  AicpRegistrar reg(LidarGeometry{}, AicpParams{});
  Reading empty;
  EXPECT_EQ(reg.process(empty).outcome, AicpOutcome::kTooFewPoints);
  Reading tiny = reading_at(*test::room(kNoise, 1));
  tiny.points->resize(100);
  EXPECT_EQ(reg.process(tiny).outcome, AicpOutcome::kTooFewPoints);
  Reading bad_pose = reading_at(*test::room(kNoise, 1));
  bad_pose.p_w_b.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(reg.process(bad_pose).outcome, AicpOutcome::kInvalidInput);
  EXPECT_FALSE(reg.has_reference());  // none of these became the reference
  // NaN points among good ones are dropped; the cloud is still usable.
  Reading with_nan = reading_at(*test::room(kNoise, 1));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 500; ++i) with_nan.points->push_back(pcl::PointXYZ(nan, 1.0F, nan));
  EXPECT_EQ(reg.process(with_nan).outcome, AicpOutcome::kReferenceSet);
  const AicpResult a =
      reg.process(reading_with_error(*test::room(kNoise, 2), Mat3::Identity(), {0.05, 0, 0}));
  EXPECT_EQ(a.outcome, AicpOutcome::kAligned)
      << outcome_name(a.outcome) << " mean " << a.residual_mean_m << " q50 " << a.residual_q50_m
      << " qO " << a.residual_q_overlap_m << " overlap " << a.overlap << " it " << a.iterations
      << " kept " << a.kept << " pts " << a.points;
}

TEST(Overlap, FromFieldOfViewRangeAndOccupancy) {
  AicpParams params;
  LidarGeometry geometry;
  const PointsWithNormals::Ptr ref =
      with_normals(*voxel_filter(*test::room(0.005, 1), params.voxel_leaf_m), 12, {0, 0, 1});
  const OccupancyGrid grid(*ref, params.overlap_cell_m);
  // The same room moved along x by 0, 4, 8 and 30 m (the 8 m room's floor and walls slide out
  // of the reference's cells and out of its sensor's range).
  std::vector<double> omega;
  for (double dx : {0.0, 4.0, 8.0, 30.0}) {
    const PointsWithNormals::Ptr moved = with_normals(
        *voxel_filter(*test::transformed(*test::room(0.005, 2), Mat3::Identity(), {dx, 0, 0}),
                      params.voxel_leaf_m),
        12, {dx, 0, 1});
    omega.push_back(
        overlap(*moved, Vec3(dx, 0, 1), grid, Mat3::Identity(), Vec3::Zero(), geometry, params));
  }
  // In place: all but what lies in the blind cone behind the sensor (the wall at x = -2).
  EXPECT_GT(omega[0], 0.6);
  EXPECT_LT(omega[0], 0.95);
  EXPECT_LT(omega[1], 0.8 * omega[0]);
  // At 8 m only the moved room's back wall (x = -2 + 8) lands on the reference's far wall: 18 of
  // the room's ~130 m^2.
  EXPECT_LT(omega[2], 0.25);
  EXPECT_LT(omega[2], 0.5 * omega[1]);
  EXPECT_EQ(omega[3], 0.0);
}

TEST(Overlap, CountsOnlyTheFaceTheReferenceSaw) {
  // A wall 0.2 m thick at x = 0..0.2: the reference's sensor, at x = -3, sees its face at x = 0;
  // a reading's sensor at x = +3 sees the other face, in the same 0.4 m cells. By the cells alone
  // the reading overlaps in full; with the facing test, not at all. The same face seen from the
  // reference's side overlaps in full either way.
  AicpParams params;
  const LidarGeometry geometry;
  auto face = [](double x) {
    Points::Ptr c(new Points);
    for (double y = -2.0; y <= 2.0; y += 0.05)
      for (double z = 0.05; z <= 2.0; z += 0.05)
        c->push_back(
            pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)));
    return c;
  };
  const Vec3 reference_sensor(-3.0, 0.0, 1.0);
  const OccupancyGrid grid(*with_normals(*face(0.0), params.normal_neighbours, reference_sensor),
                           params.overlap_cell_m);
  const Vec3 p_w_ref = reference_sensor - geometry.t_base_spindle;
  auto omega = [&](double x, const Vec3& sensor, bool facing) {
    params.overlap_facing_sensor = facing;
    return overlap(*face(x), sensor, grid, Mat3::Identity(), p_w_ref, geometry, params);
  };
  const Vec3 behind(3.0, 0.0, 1.0), in_front(-2.0, 0.5, 1.2);
  EXPECT_GT(omega(0.2, behind, false), 0.99);
  EXPECT_EQ(omega(0.2, behind, true), 0.0);
  EXPECT_GT(omega(0.0, in_front, true), 0.99);
  EXPECT_GT(omega(0.0, in_front, false), 0.99);
}

TEST(ScanAccumulator, HalfARevolutionMakesACloud) {
  LidarGeometry geometry;
  AicpParams params;
  ScanAccumulator acc(geometry, params);
  const PoseLookup still = [](std::int64_t, Mat3& R, Vec3& p) {
    R = Mat3::Identity();
    p = Vec3(1, 2, 0.6);
    return true;
  };
  LineScan line;
  line.beam_period_ns = 17'340;  // 18.75 ms over 1081 beams
  line.spindle_rate = 10.0 * 2.0 * std::numbers::pi / 60.0;
  line.ranges.assign(static_cast<std::size_t>(geometry.beams), 5.0F);
  line.ranges[3] = 0.0F;                                     // no return
  line.ranges[4] = std::numeric_limits<float>::quiet_NaN();  // corrupt
  std::string why;
  int lines = 0;
  LineResult res = LineResult::kAdded;
  for (; lines < 200 && res != LineResult::kCompleted; ++lines) {
    line.start_ns = 1'000'000'000 + lines * 25'000'000LL;
    // The spindle's angle wraps at 2 pi (as the simulator's and a real encoder's do).
    line.spindle_angle_start =
        std::fmod(5.5 + line.spindle_rate * lines * 0.025, 2.0 * std::numbers::pi);
    res = acc.add(line, still, why);
  }
  ASSERT_EQ(res, LineResult::kCompleted);
  // pi at 1.047 rad/s: 3 s = 120 line periods of 25 ms, reached by the end of the 121st line
  // (its beams take 18.75 ms of its 25 ms).
  EXPECT_EQ(lines, 121);
  const Reading r = acc.take();
  EXPECT_EQ(r.lines, 121);
  EXPECT_EQ(r.points->size(), static_cast<std::size_t>(121 * (geometry.beams - 2)));
  EXPECT_EQ(acc.counters().beams_not_finite, 121U);
  EXPECT_EQ(acc.counters().beams_out_of_range, 121U);
  // Every point 5 m from the spindle origin.
  const Vec3 origin = Vec3(1, 2, 0.6) + geometry.t_base_spindle;
  for (std::size_t i = 0; i < r.points->size(); i += 997)
    EXPECT_NEAR(((*r.points)[i].getVector3fMap().cast<double>() - origin).norm(), 5.0, 1e-5);
  EXPECT_EQ(r.p_w_b, Vec3(1, 2, 0.6));

  // A line with the wrong number of beams, one going back in time, and one without a pose.
  LineScan short_line = line;
  short_line.ranges.resize(100);
  EXPECT_EQ(acc.add(short_line, still, why), LineResult::kRefused);
  EXPECT_NE(why.find("100 beams"), std::string::npos) << why;
  line.start_ns += 25'000'000;
  EXPECT_EQ(acc.add(line, still, why), LineResult::kAdded);
  EXPECT_EQ(acc.add(line, still, why), LineResult::kRefused);  // the same time again
  const PoseLookup stopped = [](std::int64_t, Mat3&, Vec3&) { return false; };
  line.start_ns += 25'000'000;
  line.spindle_angle_start += 0.03;
  EXPECT_EQ(acc.add(line, stopped, why), LineResult::kNoPose);
  EXPECT_NE(why.find("state stream"), std::string::npos) << why;
  EXPECT_EQ(acc.counters().lines_without_pose, 1U);
}

TEST(CloudIo, ReadsTextAndVtkAndRefusesBadFiles) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("legato_cloud_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  std::string error;
  const Points::Ptr csv =
      read_xyz_text(write("a.csv", "x,y,z,nx,ny,nz\n1,2,3,0,0,1\n4,5,6,0,0,1\n"), error);
  ASSERT_TRUE(csv) << error;
  EXPECT_EQ(csv->size(), 2U);
  EXPECT_FLOAT_EQ((*csv)[1].z, 6.0F);
  const Points::Ptr ws = read_xyz_text(write("b.txt", "  1.0e+00   2.0e+00  3.0e+00\n"), error);
  ASSERT_TRUE(ws) << error;
  EXPECT_EQ(ws->size(), 1U);
  const Points::Ptr vtk = read_vtk_polydata(
      write("c.vtk",
            "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 2 float\n"
            "1 2 3 4 5\n6\nVERTICES 2 4\n1 0\n1 1\n"),
      error);
  ASSERT_TRUE(vtk) << error;
  EXPECT_FLOAT_EQ((*vtk)[1].x, 4.0F);
  EXPECT_FALSE(read_xyz_text((dir / "missing.csv").string(), error));
  EXPECT_NE(error.find("cannot be read"), std::string::npos) << error;
  EXPECT_FALSE(read_xyz_text(write("d.csv", "x,y,z\n1,2,3\n1,nan,3\n"), error));
  EXPECT_NE(error.find("d.csv:3"), std::string::npos) << error;
  EXPECT_FALSE(read_xyz_text(write("e.csv", "x,y,z\n"), error));
  EXPECT_NE(error.find("no points"), std::string::npos) << error;
  EXPECT_FALSE(read_vtk_polydata(write("f.vtk", "POINTS 3 float\n1 2 3\n"), error));
  EXPECT_NE(error.find("1 of 3 points"), std::string::npos) << error;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legato::aicp
