// The maximal clique of distance-consistent matches keeps the matches of one rigid motion and
// drops the wrong ones, with no motion hypothesis.
#include <gtest/gtest.h>

#include <random>

#include "legato/vo/inlier_clique.hpp"
#include "legato/vo/se3.hpp"

namespace legato::vo {
namespace {

TEST(InlierClique, KeepsTheRigidMatchesAndDropsTheWrongOnes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0), depth(1.0, 6.0);
  std::normal_distribution<double> noise(0.0, 0.004);
  const Eigen::Matrix3d R = exp_so3({0.05, -0.1, 0.02});
  const Eigen::Vector3d t(0.2, -0.05, 0.3);
  std::vector<CliqueInput> in;
  for (int i = 0; i < 150; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), depth(rng));
    Eigen::Vector3d q = R * p + t;
    for (int k = 0; k < 3; ++k) q[k] += noise(rng);
    in.push_back({p, q, 0.006});
  }
  // 60 wrong matches: the current point of another feature.
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), depth(rng));
    const Eigen::Vector3d q(u(rng), u(rng), depth(rng));
    in.push_back({p, R * q + t, 0.006});
  }
  const std::vector<int> clique = maximal_consistent_clique(in, 0.02);
  int good = 0, bad = 0;
  for (int i : clique) (i < 150 ? good : bad) += 1;
  EXPECT_GE(good, 145);
  EXPECT_LE(bad, 1);
}

TEST(InlierClique, TooFewInputsGiveNothing) {
  EXPECT_TRUE(maximal_consistent_clique({}, 0.02).empty());
  EXPECT_TRUE(
      maximal_consistent_clique({{Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones(), 0.0}}, 0.02)
          .empty());
}

}  // namespace
}  // namespace legato::vo
