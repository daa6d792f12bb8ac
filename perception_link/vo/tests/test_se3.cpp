// Chaining and inverting uncertain poses: the means against 4 x 4 matrices, the first-order
// covariances against Monte Carlo.
#include <gtest/gtest.h>

#include <random>

#include "legato/vo/se3.hpp"

namespace legato::vo {
namespace {

Eigen::Matrix4d to_matrix(const UncertainPose& p) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = p.R;
  m.block<3, 1>(0, 3) = p.t;
  return m;
}

UncertainPose make(const Eigen::Vector3d& phi, const Eigen::Vector3d& t, double sigma) {
  UncertainPose p;
  p.R = exp_so3(phi);
  p.t = t;
  Mat6 a = Mat6::Random();
  p.cov = sigma * sigma * (a * a.transpose() + Mat6::Identity());
  return p;
}

/// A sample of p: mean * Exp(xi), xi ~ N(0, cov); Exp to first order in rho.
UncertainPose sample(const UncertainPose& p, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 6, 1> z;
  for (int i = 0; i < 6; ++i) z[i] = n(rng);
  const Eigen::Matrix<double, 6, 1> xi = Eigen::LLT<Mat6>(p.cov).matrixL() * z;
  UncertainPose s;
  s.R = p.R * exp_so3(xi.tail<3>());
  s.t = p.t + p.R * xi.head<3>();
  return s;
}

/// Empirical covariance of log(mean^-1 * s) over samples s.
Mat6 empirical(const UncertainPose& mean, const std::vector<UncertainPose>& s) {
  Mat6 c = Mat6::Zero();
  for (const UncertainPose& x : s) {
    Eigen::Matrix<double, 6, 1> xi;
    const Eigen::Matrix3d dR = mean.R.transpose() * x.R;
    const Eigen::AngleAxisd aa(dR);
    xi.head<3>() = mean.R.transpose() * (x.t - mean.t);
    xi.tail<3>() = aa.axis() * aa.angle();
    c += xi * xi.transpose();
  }
  return c / static_cast<double>(s.size());
}

TEST(Se3, MeansMatchMatrixProducts) {
  const UncertainPose a = make({0.1, -0.2, 0.3}, {1.0, 2.0, -0.5}, 0.01);
  const UncertainPose b = make({-0.3, 0.05, 0.2}, {-0.4, 0.3, 2.0}, 0.01);
  EXPECT_TRUE(to_matrix(compose(a, b)).isApprox(to_matrix(a) * to_matrix(b), 1e-12));
  EXPECT_TRUE(to_matrix(inverse(a)).isApprox(to_matrix(a).inverse(), 1e-12));
  const Eigen::Matrix3d Rx = exp_so3({0.5, 0.1, -0.2});
  const Eigen::Vector3d tx(0.45, 0.03, 0.1);
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.block<3, 3>(0, 0) = Rx;
  X.block<3, 1>(0, 3) = tx;
  EXPECT_TRUE(to_matrix(conjugate(Rx, tx, a)).isApprox(X * to_matrix(a) * X.inverse(), 1e-12));
}

TEST(Se3, CovariancesMatchMonteCarlo) {
  std::mt19937_64 rng(7);
  const UncertainPose a = make({0.1, -0.2, 0.3}, {1.0, 2.0, -0.5}, 0.004);
  const UncertainPose b = make({-0.3, 0.05, 0.2}, {-0.4, 0.3, 2.0}, 0.004);
  const Eigen::Matrix3d Rx = exp_so3({0.5, 0.1, -0.2});
  const Eigen::Vector3d tx(0.45, 0.03, 0.1);
  std::vector<UncertainPose> ab, ai, ac;
  for (int i = 0; i < 40000; ++i) {
    const UncertainPose sa = sample(a, rng), sb = sample(b, rng);
    ab.push_back(compose(sa, sb));
    ai.push_back(inverse(sa));
    ac.push_back(conjugate(Rx, tx, sa));
  }
  const struct {
    UncertainPose predicted;
    const std::vector<UncertainPose>* samples;
  } cases[] = {{compose(a, b), &ab}, {inverse(a), &ai}, {conjugate(Rx, tx, a), &ac}};
  for (const auto& c : cases) {
    const Mat6 e = empirical(c.predicted, *c.samples);
    // Within 5 % of the largest entry (Monte Carlo scatter at 40 000 samples is ~1 %).
    EXPECT_LT((e - c.predicted.cov).cwiseAbs().maxCoeff(),
              0.05 * c.predicted.cov.cwiseAbs().maxCoeff())
        << "predicted\n"
        << c.predicted.cov << "\nempirical\n"
        << e;
  }
}

}  // namespace
}  // namespace legato::vo
