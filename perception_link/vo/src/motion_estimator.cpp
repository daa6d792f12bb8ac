#include "legato/vo/motion_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace legato::vo {
namespace {

using Mat26 = Eigen::Matrix<double, 2, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr double kPixelSigma = 0.5;  // level-0 pixels: the scale the weights are written in

Eigen::Matrix<double, 2, 3> projection_jacobian(const PinholeCamera& c, const Eigen::Vector3d& x) {
  const double iz = 1.0 / x.z();
  Eigen::Matrix<double, 2, 3> j;
  j << c.fx * iz, 0.0, -c.fx * x.x() * iz * iz, 0.0, c.fy * iz, -c.fy * x.y() * iz * iz;
  return j;
}

struct Residuals {
  Eigen::Vector2d a, b;  // key point into the current image, current point into the key image
  Mat26 ja, jb;
  // Image motion per metre of depth error of the projected point (along its ray): the depth
  // noise enters each residual's covariance as sigma_z^2 g g^T.
  Eigen::Vector2d ga, gb;
  bool valid = false;
};

Residuals residuals(const Correspondence& m, const PinholeCamera& cam, const Eigen::Matrix3d& R,
                    const Eigen::Vector3d& t) {
  Residuals r;
  const Eigen::Vector3d xa = R.transpose() * (m.p_ref - t);
  const Eigen::Vector3d xb = R * m.p_cur + t;
  if (xa.z() < 0.05 || xb.z() < 0.05) return r;
  r.a = cam.project(xa) - m.uv_cur;
  r.b = cam.project(xb) - m.uv_ref;
  Eigen::Matrix<double, 3, 6> da, db;
  da << -Eigen::Matrix3d::Identity(), skew(xa);
  db << R, -R * skew(m.p_cur);
  const Eigen::Matrix<double, 2, 3> pa = projection_jacobian(cam, xa);
  const Eigen::Matrix<double, 2, 3> pb = projection_jacobian(cam, xb);
  r.ja = pa * da;
  r.jb = pb * db;
  r.ga = pa * (R.transpose() * (m.p_ref / m.p_ref.z()));
  r.gb = pb * (R * (m.p_cur / m.p_cur.z()));
  r.valid = true;
  return r;
}

/// Gauss-Newton with Huber weights on the inliers; returns the information matrix.
Eigen::Matrix<double, 6, 6> refine(const std::vector<Correspondence>& in,
                                   const std::vector<int>& use, const PinholeCamera& cam,
                                   int iterations, Eigen::Matrix3d& R, Eigen::Vector3d& t,
                                   double& weighted_sq, int& used) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  constexpr double kHuber = 3.0;  // whitened residual (1.5 px at level 0 without depth noise)
  for (int it = 0; it <= iterations; ++it) {
    H.setZero();
    Vec6 g = Vec6::Zero();
    weighted_sq = 0.0;
    used = 0;
    for (int i : use) {
      const Correspondence& m = in[static_cast<std::size_t>(i)];
      const Residuals r = residuals(m, cam, R, t);
      if (!r.valid) continue;
      // Each residual's covariance in units of the level-0 pixel variance: the level's pixel
      // noise (2^level), shaped by the key corner's patch (longer along an edge), plus the depth
      // noise of the projected point carried into the image.
      const double level_var = static_cast<double>(1 << (2 * m.level));
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector2d& e = side == 0 ? r.a : r.b;
        const Mat26& j = side == 0 ? r.ja : r.jb;
        const Eigen::Vector2d& gz = side == 0 ? r.ga : r.gb;
        const double sz = (side == 0 ? m.sigma_z_ref : m.sigma_z_cur) / kPixelSigma;
        const Eigen::Matrix2d info =
            (level_var * m.pixel_shape + sz * sz * gz * gz.transpose()).inverse();
        const double maha2 = e.dot(info * e) / (kPixelSigma * kPixelSigma);  // whitened
        const double norm = std::sqrt(maha2);
        const double w = norm <= kHuber ? 1.0 : kHuber / norm;
        H += w * j.transpose() * info * j;
        g += w * j.transpose() * info * e;
        weighted_sq += maha2;
      }
      ++used;
    }
    if (it == iterations || used < 3) break;
    const Vec6 d = -H.ldlt().solve(g);
    if (!d.allFinite()) break;
    t += R * d.head<3>();
    R = R * exp_so3(d.tail<3>());
    if (d.norm() < 1e-9) iterations = it + 1;  // converged: one more pass for H at the optimum
  }
  return H;
}

}  // namespace

Correspondence correspondence_of(const FeatureMatch& m, const FrameFeatures& key,
                                 const FrameFeatures& cur, const PinholeCamera& camera) {
  const Feature& a = key.features[static_cast<std::size_t>(m.ref)];
  const Feature& b = cur.features[static_cast<std::size_t>(m.cur)];
  Correspondence c;
  c.p_ref = a.point;
  c.p_cur = camera.back_project(m.uv_cur.x(), m.uv_cur.y(), b.point.z());
  c.uv_ref = a.uv;
  c.uv_cur = m.uv_cur;
  c.level = a.level;
  c.depth_sigma_rel = a.depth_sigma / a.point.z();
  c.sigma_z_ref = a.depth_sigma;
  c.sigma_z_cur = b.depth_sigma;
  c.pixel_shape = a.pixel_shape;
  return c;
}

CliqueInput clique_input_of(const FeatureMatch& m, const FrameFeatures& key,
                            const FrameFeatures& cur) {
  const Feature& a = key.features[static_cast<std::size_t>(m.ref)];
  const Feature& b = cur.features[static_cast<std::size_t>(m.cur)];
  return {a.point, b.point, std::hypot(a.depth_sigma, b.depth_sigma)};
}

MotionEstimate estimate_motion(const std::vector<Correspondence>& in, const PinholeCamera& camera,
                               const VoParams& params) {
  MotionEstimate out;
  const int n = static_cast<int>(in.size());
  if (n < 3) return out;
  // Absolute orientation (Kabsch / Horn): P_ref = R P_cur + t.
  Eigen::Vector3d mean_cur = Eigen::Vector3d::Zero(), mean_ref = Eigen::Vector3d::Zero();
  for (const Correspondence& c : in) {
    mean_cur += c.p_cur;
    mean_ref += c.p_ref;
  }
  mean_cur /= n;
  mean_ref /= n;
  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();
  for (const Correspondence& c : in)
    cross += (c.p_ref - mean_ref) * (c.p_cur - mean_cur).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  Eigen::Vector3d t = mean_ref - R * mean_cur;
  if (!R.allFinite() || !t.allFinite()) return out;

  std::vector<int> use(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) use[static_cast<std::size_t>(i)] = i;
  double wsq = 0.0;
  int used = 0;
  refine(in, use, camera, params.refine_iterations, R, t, wsq, used);
  // Outlier pass: both reprojections within the threshold (scaled to the match's level, and
  // widened by three sigma of the point's depth noise carried into the image).
  std::vector<int> kept;
  for (int i : use) {
    const Correspondence& m = in[static_cast<std::size_t>(i)];
    const Residuals r = residuals(m, camera, R, t);
    if (!r.valid) continue;
    const double lim = params.outlier_reprojection_px * static_cast<double>(1 << m.level);
    const double lim_a = std::hypot(lim, 3.0 * m.sigma_z_ref * r.ga.norm());
    const double lim_b = std::hypot(lim, 3.0 * m.sigma_z_cur * r.gb.norm());
    if (r.a.norm() <= lim_a && r.b.norm() <= lim_b) kept.push_back(i);
  }
  if (static_cast<int>(kept.size()) < 3) return out;
  const Eigen::Matrix<double, 6, 6> H =
      refine(in, kept, camera, params.refine_iterations, R, t, wsq, used);
  if (used < 3) return out;
  double sum_err = 0.0, sum_rel = 0.0;
  for (int i : kept) {
    const Correspondence& m = in[static_cast<std::size_t>(i)];
    const Residuals r = residuals(m, camera, R, t);
    if (r.valid) sum_err += r.a.norm();
    sum_rel += m.depth_sigma_rel;
  }
  out.inliers = used;
  out.mean_reprojection_px = sum_err / used;
  // Covariance: the inverse information in units of kPixelSigma^2, scaled by the scatter of the
  // whitened residuals (2 residuals of 2 rows per match, 6 unknowns), floored at min_pixel_sigma;
  // plus the scale uncertainty of the depth along t.
  const double dof = std::max(1.0, 4.0 * used - 6.0);
  const double floor_ratio = params.min_pixel_sigma / kPixelSigma;
  const double scatter = std::max(wsq / dof, floor_ratio * floor_ratio);
  Eigen::Matrix<double, 6, 6> cov =
      scatter * kPixelSigma * kPixelSigma * H.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  const double scale_sigma = (sum_rel / static_cast<double>(kept.size())) / std::sqrt(used);
  const Eigen::Vector3d t_cur = R.transpose() * t;  // rho is in the current camera frame
  cov.block<3, 3>(0, 0) += scale_sigma * scale_sigma * t_cur * t_cur.transpose();
  cov *= params.covariance_inflation;
  cov = 0.5 * (cov + cov.transpose()).eval();
  if (!cov.allFinite() || !R.allFinite() || !t.allFinite()) return out;
  out.T_ref_cur.R = R;
  out.T_ref_cur.t = t;
  out.T_ref_cur.cov = cov;
  out.ok = true;
  return out;
}

}  // namespace legato::vo
