#pragma once
// Trajectory errors beside the paper's DDT (eq. 10):
//  - the pose error of eq. 11, dT = T_e T_c^-1, as translation ||dt|| and geodesic rotation
//    angle of dR (paper §VII-B; T_c is the pose registered against the prior map, here the
//    simulator's ground truth at the end of each full laser sweep). T is the world-to-base
//    transform (the inverse of the pose), so ||dt|| = ||t_e - t_c|| whatever the origin;
//  - ATE: RMSE of the positions after the rigid alignment (rotation + translation, no scale) of
//    the estimate to the truth that minimises it (Horn's closed form, as evo's `ape -a`);
//  - RPE: RMSE of the relative pose error over a fixed time step (as evo's `rpe --delta`).
#include <vector>

#include "legato/eval/ddt.hpp"

namespace legato::eval {

struct PoseError {
  double translation_m = 0.0;
  double rotation_deg = 0.0;
};

/// Eq. 11 for one pair of poses: dT = T_e T_c^-1.
PoseError pose_error_eq11(const PosePoint& estimate, const PosePoint& correct);

struct PoseErrorSummary {
  int count = 0;
  double translation_median_m = 0.0, translation_max_m = 0.0, translation_final_m = 0.0;
  double rotation_median_deg = 0.0, rotation_max_deg = 0.0, rotation_final_deg = 0.0;
  std::vector<double> times_s, translation_m, rotation_deg;  // each evaluated pose
};

/// The frame in which eq. 11 compares the estimate with the correct pose.
enum class Eq11Frame {
  /// The truth's world, as the trajectories are given.
  kTruthWorld,
  /// The frame of the first sweep, as the paper's prior map fixes it (§VII-B): the first full
  /// sweep registered against the map gives the rigid transform (rotation and translation) from
  /// the estimator's world to the map's, and every later sweep's estimate is compared in the
  /// map's frame. An error the estimate had at the first sweep (a tilt of its world by the IMU's
  /// mounting residual, say) is then not counted again at every later one; the first sweep, its
  /// error zero by construction, is left out of the summary.
  kFirstSweep,
};

/// Eq. 11 at every `period_s` (one full laser sweep) along two trajectories sampled at the same
/// times. Throws std::invalid_argument if they differ in length.
PoseErrorSummary pose_errors_eq11(const std::vector<PosePoint>& est,
                                  const std::vector<PosePoint>& truth, double period_s,
                                  Eq11Frame frame);

struct AbsoluteTrajectoryError {
  double rmse_m = 0.0;
  double max_m = 0.0;
  Mat3 rotation = Mat3::Identity();  // alignment: truth ~ rotation * est + translation
  Vec3 translation = Vec3::Zero();
};
AbsoluteTrajectoryError absolute_trajectory_error(const std::vector<PosePoint>& est,
                                                  const std::vector<PosePoint>& truth);

/// ATE after the alignment about the vertical only (yaw and translation: the four directions a
/// gravity-aligned estimator cannot observe), closed form.
AbsoluteTrajectoryError absolute_trajectory_error_yaw(const std::vector<PosePoint>& est,
                                                      const std::vector<PosePoint>& truth);

/// Expresses `est` in the truth's world as legato's reports do: the estimator's world starts at
/// the base's first position and heading, both worlds are gravity-aligned, so the yaw and the
/// translation that put the first estimated pose on the first true one map every estimate (an
/// attitude error of the estimate stays one). Returns false (and leaves est) when either is empty.
bool express_in_truth_world(std::vector<PosePoint>& est, const std::vector<PosePoint>& truth,
                            Quat* rotation = nullptr, Vec3* translation = nullptr);

/// The end point's position error over the true path length, in cm per m, of two trajectories
/// sampled at the same times and started together (express_in_truth_world); 0 without a path.
double end_point_drift_cm_per_m(const std::vector<PosePoint>& est,
                                const std::vector<PosePoint>& truth);

/// The true base's path length (sum of the steps between samples), m.
double path_length_m(const std::vector<PosePoint>& truth);

struct RelativePoseError {
  double translation_rmse_m = 0.0;
  double rotation_rmse_deg = 0.0;
  int pairs = 0;
};
RelativePoseError relative_pose_error(const std::vector<PosePoint>& est,
                                      const std::vector<PosePoint>& truth, double delta_s);

}  // namespace legato::eval
