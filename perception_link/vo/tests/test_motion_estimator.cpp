// Camera motion from noisy 3D-2D matches: accuracy, and a covariance that covers the error.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "legato/vo/motion_estimator.hpp"

namespace legato::vo {
namespace {

struct Scene {
  PinholeCamera cam{640, 480, 500.0, 500.0, 319.5, 239.5};
  Eigen::Matrix3d R = exp_so3({0.02, -0.06, 0.01});
  Eigen::Vector3d t{0.15, -0.02, 0.25};  // T_ref_cur
};

std::vector<Correspondence> make_matches(const Scene& s, std::mt19937_64& rng, int n,
                                         double px_sigma, double depth_rel_sigma) {
  std::uniform_real_distribution<double> u(20.0, 620.0), v(20.0, 460.0), z(1.5, 6.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Correspondence> out;
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3d p_ref = s.cam.back_project(u(rng), v(rng), z(rng));
    const Eigen::Vector3d p_cur = s.R.transpose() * (p_ref - s.t);
    if (p_cur.z() < 0.5) continue;
    const Eigen::Vector2d uv_cur = s.cam.project(p_cur);
    if (uv_cur.x() < 0 || uv_cur.x() > 640 || uv_cur.y() < 0 || uv_cur.y() > 480) continue;
    Correspondence c;
    c.uv_ref = s.cam.project(p_ref) + px_sigma * Eigen::Vector2d(g(rng), g(rng));
    c.uv_cur = uv_cur + px_sigma * Eigen::Vector2d(g(rng), g(rng));
    c.p_ref = s.cam.back_project(c.uv_ref.x(), c.uv_ref.y(),
                                 p_ref.z() * (1.0 + depth_rel_sigma * g(rng)));
    c.p_cur = s.cam.back_project(c.uv_cur.x(), c.uv_cur.y(),
                                 p_cur.z() * (1.0 + depth_rel_sigma * g(rng)));
    c.depth_sigma_rel = depth_rel_sigma;
    c.sigma_z_ref = depth_rel_sigma * p_ref.z();
    c.sigma_z_cur = depth_rel_sigma * p_cur.z();
    out.push_back(c);
  }
  return out;
}

Eigen::Matrix<double, 6, 1> error_of(const MotionEstimate& e, const Scene& s) {
  // Right perturbation: true = estimate Exp(xi).
  Eigen::Matrix<double, 6, 1> xi;
  xi.head<3>() = e.T_ref_cur.R.transpose() * (s.t - e.T_ref_cur.t);
  const Eigen::AngleAxisd aa(e.T_ref_cur.R.transpose() * s.R);
  xi.tail<3>() = aa.axis() * aa.angle();
  return xi;
}

TEST(MotionEstimator, RecoversTheMotionAndDropsOutliers) {
  Scene s;
  std::mt19937_64 rng(11);
  std::vector<Correspondence> m = make_matches(s, rng, 200, 0.3, 0.005);
  // 10 outliers that slipped through the clique: 8 px off in the current image.
  for (int i = 0; i < 10; ++i) m[static_cast<std::size_t>(i)].uv_cur.x() += 8.0;
  const MotionEstimate e = estimate_motion(m, s.cam, VoParams{});
  ASSERT_TRUE(e.ok);
  EXPECT_LE(e.inliers, 190);
  EXPECT_GE(e.inliers, 185);
  const Eigen::Matrix<double, 6, 1> xi = error_of(e, s);
  EXPECT_LT(xi.head<3>().norm(), 0.005);             // m
  EXPECT_LT(xi.tail<3>().norm(), 0.1 * M_PI / 180);  // rad
  EXPECT_LT(e.mean_reprojection_px, 0.6);
}

TEST(MotionEstimator, CovarianceCoversTheError) {
  Scene s;
  std::mt19937_64 rng(5);
  VoParams p;  // default inflation
  p.min_pixel_sigma = 0.0;
  double nees = 0.0;
  constexpr int kTrials = 60;
  for (int k = 0; k < kTrials; ++k) {
    const MotionEstimate e = estimate_motion(make_matches(s, rng, 120, 0.5, 0.01), s.cam, p);
    ASSERT_TRUE(e.ok);
    const Eigen::Matrix<double, 6, 1> xi = error_of(e, s);
    nees += xi.dot(e.T_ref_cur.cov.ldlt().solve(xi));
  }
  nees /= kTrials;
  std::printf("mean NEES over %d trials: %.2f (6 dof)\n", kTrials, nees);
  // A consistent 6-D estimate has mean NEES 6. The Gauss-Newton covariance takes the two
  // residuals of a match as independent, but one depth error of a point moves both (and the
  // points themselves as fixed): it is optimistic, raw NEES 16.3 here. The default inflation of 4
  // brings it to 4.1: covering the error, without being uselessly loose.
  EXPECT_GT(nees, 2.5);
  EXPECT_LT(nees, 6.0);
}

/// The translation error of the motion from 150 matches, 50 of which lie on edges along the image
/// motion and stayed 1.5 px behind along them (the aperture problem), with those matches' pixel
/// variance 100 times larger along the edge (`shaped`) or round.
double error_with_edges(bool shaped) {
  Scene s;
  std::mt19937_64 rng(17);
  std::vector<Correspondence> m = make_matches(s, rng, 150, 0.3, 0.005);
  for (std::size_t i = 0; i < 50; ++i) {
    Correspondence& c = m[i];
    const Eigen::Vector2d motion = c.uv_cur - s.cam.project(c.p_ref);
    const Eigen::Vector2d along = motion.normalized();
    c.uv_cur -= 1.5 * along;
    c.p_cur = s.cam.back_project(c.uv_cur.x(), c.uv_cur.y(), c.p_cur.z());
    if (shaped) c.pixel_shape += 99.0 * along * along.transpose();
  }
  const MotionEstimate e = estimate_motion(m, s.cam, VoParams{});
  EXPECT_TRUE(e.ok);
  return error_of(e, s).head<3>().norm();
}

TEST(MotionEstimator, MatchesOnAnEdgeMeasureOnlyAcrossIt) {
  const double shaped = error_with_edges(true);
  const double round = error_with_edges(false);
  std::printf(
      "translation error with a third of the matches 1.5 px behind along their edge: "
      "%.2f mm shaped, %.2f mm round\n",
      1e3 * shaped, 1e3 * round);
  EXPECT_LT(shaped, 0.003);
  EXPECT_GT(round, 2.5 * shaped);
}

TEST(MotionEstimator, RefusesTooFewMatches) {
  Scene s;
  std::mt19937_64 rng(1);
  EXPECT_FALSE(estimate_motion(make_matches(s, rng, 2, 0.3, 0.0), s.cam, VoParams{}).ok);
}

}  // namespace
}  // namespace legato::vo
