#include "legato/eval/trajectory_errors.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace legato::eval {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double geodesic_deg(const Mat3& R) {
  // Angle of a rotation matrix: acos((tr R - 1) / 2), clamped against rounding.
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::acos(c) * kRadToDeg;
}

void check_same_length(const std::vector<PosePoint>& a, const std::vector<PosePoint>& b,
                       const char* who) {
  if (a.size() != b.size()) throw std::invalid_argument(std::string(who) + ": lengths differ");
}

}  // namespace

PoseError pose_error_eq11(const PosePoint& e, const PosePoint& c) {
  // T is the world-to-base transform a registration against the prior map returns, the inverse
  // of the pose: T = [R^T, -R^T t]. Then T_e T_c^-1 = [Re^T Rc, Re^T (tc - te)]: the translation
  // error is |te - tc| wherever the origin lies, the rotation error the angle of Re^T Rc.
  const Mat3 Re = e.orientation.toRotationMatrix(), Rc = c.orientation.toRotationMatrix();
  const Mat3 dR = Re.transpose() * Rc;
  const Vec3 dt = Re.transpose() * (c.position - e.position);
  return {dt.norm(), geodesic_deg(dR)};
}

PoseErrorSummary pose_errors_eq11(const std::vector<PosePoint>& est,
                                  const std::vector<PosePoint>& truth, double period_s,
                                  Eq11Frame frame) {
  check_same_length(est, truth, "pose_errors_eq11");
  PoseErrorSummary s;
  if (est.empty() || !(period_s > 0.0)) return s;
  const TimeNs t0 = truth.front().time_ns;
  const auto period_ns = static_cast<TimeNs>(std::llround(period_s * 1e9));
  TimeNs next = t0 + period_ns;
  // kFirstSweep: the estimator's world to the map's, x_map = R_a x_est + t_a, from the first
  // sweep's pair of poses.
  bool anchored = frame == Eq11Frame::kTruthWorld;
  Quat q_a = Quat::Identity();
  Vec3 t_a = Vec3::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (truth[i].time_ns < next) continue;
    next += period_ns;
    if (!anchored) {
      q_a = (truth[i].orientation * est[i].orientation.conjugate()).normalized();
      t_a = truth[i].position - q_a * est[i].position;
      anchored = true;
      continue;
    }
    const PosePoint in_map{est[i].time_ns, q_a * est[i].position + t_a, q_a * est[i].orientation};
    const PoseError e = pose_error_eq11(in_map, truth[i]);
    s.times_s.push_back(static_cast<double>(truth[i].time_ns - t0) * 1e-9);
    s.translation_m.push_back(e.translation_m);
    s.rotation_deg.push_back(e.rotation_deg);
  }
  s.count = static_cast<int>(s.times_s.size());
  if (s.count == 0) return s;
  s.translation_median_m = median(s.translation_m);
  s.rotation_median_deg = median(s.rotation_deg);
  s.translation_max_m = *std::max_element(s.translation_m.begin(), s.translation_m.end());
  s.rotation_max_deg = *std::max_element(s.rotation_deg.begin(), s.rotation_deg.end());
  s.translation_final_m = s.translation_m.back();
  s.rotation_final_deg = s.rotation_deg.back();
  return s;
}

namespace {

/// The centroids of the estimated and the true positions.
void centroids(const std::vector<PosePoint>& est, const std::vector<PosePoint>& truth, Vec3& me,
               Vec3& mt) {
  me.setZero();
  mt.setZero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    me += est[i].position;
    mt += truth[i].position;
  }
  me /= static_cast<double>(est.size());
  mt /= static_cast<double>(est.size());
}

/// RMSE and largest error of the positions after r's alignment (rotation, translation).
void errors_after_alignment(const std::vector<PosePoint>& est, const std::vector<PosePoint>& truth,
                            AbsoluteTrajectoryError& r) {
  double sum = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double e = (r.rotation * est[i].position + r.translation - truth[i].position).norm();
    sum += e * e;
    r.max_m = std::max(r.max_m, e);
  }
  r.rmse_m = std::sqrt(sum / static_cast<double>(est.size()));
}

}  // namespace

AbsoluteTrajectoryError absolute_trajectory_error(const std::vector<PosePoint>& est,
                                                  const std::vector<PosePoint>& truth) {
  check_same_length(est, truth, "absolute_trajectory_error");
  AbsoluteTrajectoryError r;
  if (est.empty()) return r;
  // Horn / Umeyama without scale: centroids, SVD of the cross-covariance.
  Vec3 me, mt;
  centroids(est, truth, me, mt);
  Mat3 C = Mat3::Zero();
  for (std::size_t i = 0; i < est.size(); ++i)
    C += (truth[i].position - mt) * (est[i].position - me).transpose();
  Eigen::JacobiSVD<Mat3> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) S(2, 2) = -1.0;
  r.rotation = svd.matrixU() * S * svd.matrixV().transpose();
  r.translation = mt - r.rotation * me;
  errors_after_alignment(est, truth, r);
  return r;
}

AbsoluteTrajectoryError absolute_trajectory_error_yaw(const std::vector<PosePoint>& est,
                                                      const std::vector<PosePoint>& truth) {
  check_same_length(est, truth, "absolute_trajectory_error_yaw");
  AbsoluteTrajectoryError r;
  if (est.empty()) return r;
  Vec3 me, mt;
  centroids(est, truth, me, mt);
  // The yaw that minimises sum |t - Rz e|^2 over the centred points: atan2(sum e x t, sum e . t)
  // in the horizontal plane.
  double cross = 0.0, dot = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Vec3 e = est[i].position - me, t = truth[i].position - mt;
    cross += e.x() * t.y() - e.y() * t.x();
    dot += e.x() * t.x() + e.y() * t.y();
  }
  r.rotation = Eigen::AngleAxisd(std::atan2(cross, dot), Vec3::UnitZ()).toRotationMatrix();
  r.translation = mt - r.rotation * me;
  errors_after_alignment(est, truth, r);
  return r;
}

bool express_in_truth_world(std::vector<PosePoint>& est, const std::vector<PosePoint>& truth,
                            Quat* rotation, Vec3* translation) {
  if (est.empty() || truth.empty()) return false;
  const double dyaw = yaw_of(truth.front().orientation) - yaw_of(est.front().orientation);
  const Quat dq(Eigen::AngleAxisd(dyaw, Vec3::UnitZ()));
  const Vec3 dp = truth.front().position - dq * est.front().position;
  for (PosePoint& e : est) {
    e.position = dq * e.position + dp;
    e.orientation = (dq * e.orientation).normalized();
  }
  if (rotation) *rotation = dq;
  if (translation) *translation = dp;
  return true;
}

double path_length_m(const std::vector<PosePoint>& truth) {
  double d = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i)
    d += (truth[i].position - truth[i - 1].position).norm();
  return d;
}

double end_point_drift_cm_per_m(const std::vector<PosePoint>& est,
                                const std::vector<PosePoint>& truth) {
  check_same_length(est, truth, "end_point_drift_cm_per_m");
  const double path = path_length_m(truth);
  if (est.empty() || !(path > 0.0)) return 0.0;
  return 100.0 * (est.back().position - truth.back().position).norm() / path;
}

RelativePoseError relative_pose_error(const std::vector<PosePoint>& est,
                                      const std::vector<PosePoint>& truth, double delta_s) {
  check_same_length(est, truth, "relative_pose_error");
  RelativePoseError r;
  const auto delta_ns = static_cast<TimeNs>(std::llround(delta_s * 1e9));
  double st = 0.0, sr = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    while (j < truth.size() && truth[j].time_ns < truth[i].time_ns + delta_ns) ++j;
    if (j >= truth.size()) break;
    // E = (Tt_i^-1 Tt_j)^-1 (Te_i^-1 Te_j)
    const Quat qt = truth[i].orientation.conjugate() * truth[j].orientation;
    const Vec3 pt = truth[i].orientation.conjugate() * (truth[j].position - truth[i].position);
    const Quat qe = est[i].orientation.conjugate() * est[j].orientation;
    const Vec3 pe = est[i].orientation.conjugate() * (est[j].position - est[i].position);
    const Vec3 dp = qt.conjugate() * (pe - pt);
    const Mat3 dR = (qt.conjugate() * qe).toRotationMatrix();
    st += dp.squaredNorm();
    const double a = geodesic_deg(dR);
    sr += a * a;
    ++r.pairs;
  }
  if (r.pairs > 0) {
    r.translation_rmse_m = std::sqrt(st / r.pairs);
    r.rotation_rmse_deg = std::sqrt(sr / r.pairs);
  }
  return r;
}

}  // namespace legato::eval
