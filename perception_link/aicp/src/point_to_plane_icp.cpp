#include "legato/aicp/point_to_plane_icp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>

namespace legato::aicp {
namespace detail {

/// A reading point and its nearest reference point. Not in the anonymous namespace: the
/// template below captures a vector of them in a lambda, and a type of external linkage may
/// not hold one of internal linkage (GCC's -Wsubobject-linkage, when this file is compiled
/// in one unit with others).
struct Match {
  int reading = 0;
  int reference = 0;
  double distance2 = 0.0;  // point to point, for the trimmed filter
};

}  // namespace detail

namespace {

using detail::Match;

/// The Jacobian row [p x n, n] of a point-to-plane residual (component-wise: GCC 12 warns of
/// array bounds on Eigen's vectorised cross product in a comma initialiser).
Eigen::Matrix<double, 6, 1> jacobian(const Vec3& p, const Vec3& n) {
  Eigen::Matrix<double, 6, 1> J;
  J(0) = p.y() * n.z() - p.z() * n.y();
  J(1) = p.z() * n.x() - p.x() * n.z();
  J(2) = p.x() * n.y() - p.y() * n.x();
  J(3) = n.x();
  J(4) = n.y();
  J(5) = n.z();
  return J;
}

Mat3 exp_so3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-12) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

/// The Gauss-Newton step [w, d] about c, a left update p' = Exp(w) (p - c) + c + d, that leaves
/// the weak translation directions alone: the least squares of H, g (about the world origin)
/// over every rotation and the translations orthogonal to weak's axes.
Vec6 constrained_step(const Matrix6& H, const Vec6& g, const Vec3& c, const Weak& weak) {
  using Reduced = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  // About the world origin the same update is [w, d + c x w] (first order).
  Matrix6 A = Matrix6::Identity();
  A.bottomLeftCorner<3, 3>() = skew(c);
  const FreeBasis B = free_basis(weak);
  const FreeBasis AB = A * B;
  const Reduced Hr = AB.transpose() * H * AB;
  const Eigen::LDLT<Reduced> ldlt(Hr);
  if (ldlt.info() != Eigen::Success)
    return Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
  return B * (-ldlt.solve(AB.transpose() * g));
}

}  // namespace

Weak weak_translation(const Mat3& translation_information, double min_share) {
  Weak w;
  const double trace = translation_information.trace();
  if (!(trace > 0.0)) return w;
  const Eigen::SelfAdjointEigenSolver<Mat3> es(translation_information);
  w.axes = es.eigenvectors();
  // Eigenvalues ascending; at most two weak directions (three would leave no translation).
  while (w.count < 2 && es.eigenvalues()(w.count) / trace < min_share) ++w.count;
  return w;
}

FreeBasis free_basis(const Weak& weak) {
  FreeBasis B = FreeBasis::Zero(6, 6 - weak.count);
  B.topLeftCorner<3, 3>().setIdentity();
  for (int i = weak.count; i < 3; ++i) B.block<3, 1>(3, 3 + i - weak.count) = weak.axes.col(i);
  return B;
}

MatchTarget::MatchTarget(PointsWithNormals::Ptr c) : cloud(std::move(c)) {
  tree.setInputCloud(cloud);
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, sorted.size() - 1);
  const double f = pos - static_cast<double>(i);
  return (1.0 - f) * sorted[i] + f * sorted[j];
}

template <typename ReadingPoint>
IcpResult point_to_plane_icp(const pcl::PointCloud<ReadingPoint>& reading,
                             const MatchTarget& reference, double keep_ratio,
                             const AicpParams& params, const Weak& frozen) {
  IcpResult res;
  const PointsWithNormals& ref = *reference.cloud;
  if (reading.empty() || ref.empty()) return res;
  const double max_d2 = params.max_correspondence_m * params.max_correspondence_m;
  // Added to an incompatible match's squared distance: more than any compatible one's.
  const double kIncompatible = 2.0 * max_d2 + 1.0;
  std::vector<Match> matches;
  matches.reserve(reading.size());
  std::vector<int> index(1);
  std::vector<float> dist2(1);
  std::vector<Vec3> moved(reading.size());

  // Matches of the reading moved by (R, t); the kept ones are the closest keep_ratio of them.
  auto match = [&](const Mat3& R, const Vec3& t) {
    matches.clear();
    for (std::size_t i = 0; i < reading.size(); ++i) {
      const ReadingPoint& p = reading[i];
      moved[i] =
          R * Vec3(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)) +
          t;
      pcl::PointNormal q;
      q.x = static_cast<float>(moved[i].x());
      q.y = static_cast<float>(moved[i].y());
      q.z = static_cast<float>(moved[i].z());
      if (reference.tree.nearestKSearch(q, 1, index, dist2) != 1) continue;
      if (static_cast<double>(dist2[0]) > max_d2) continue;
      Match m{static_cast<int>(i), index[0], static_cast<double>(dist2[0])};
      if constexpr (std::is_same_v<ReadingPoint, pcl::PointNormal>) {
        // Surfaces that face different ways (AicpParams::min_normal_cos) are the last to keep:
        // still matches (in eq. 9's quantile), but behind every compatible one.
        const Vec3 n_reading = R * p.getNormalVector3fMap().template cast<double>();
        const Vec3 n_reference =
            ref[static_cast<std::size_t>(index[0])].getNormalVector3fMap().template cast<double>();
        if (n_reading.dot(n_reference) < params.min_normal_cos) m.distance2 += kIncompatible;
      }
      matches.push_back(m);
    }
    // The closest `kept` first (by distance, ties by index: a total order, so the same input
    // gives the same kept set); the rest in no order.
    const auto kept = std::min(
        static_cast<std::size_t>(std::lround(keep_ratio * static_cast<double>(reading.size()))),
        matches.size());
    const auto closer = [](const Match& a, const Match& b) {
      return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.reading < b.reading);
    };
    if (kept > 0 && kept < matches.size())
      std::nth_element(matches.begin(), matches.begin() + static_cast<std::ptrdiff_t>(kept - 1),
                       matches.end(), closer);
    return kept;
  };
  auto residual = [&](const Match& m, Vec3& n) {
    const pcl::PointNormal& q = ref[static_cast<std::size_t>(m.reference)];
    n = q.getNormalVector3fMap().cast<double>();
    return n.dot(moved[static_cast<std::size_t>(m.reading)] - q.getVector3fMap().cast<double>());
  };

  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  for (res.iterations = 0; res.iterations < params.max_iterations;) {
    const std::size_t kept = match(R, t);
    if (kept < 6) break;
    // r(w, d) = r + (p x n) . w + n . d for a left update (Exp(w), d) in the world frame.
    Matrix6 H = Matrix6::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t k = 0; k < kept; ++k) {
      Vec3 n;
      const double r = residual(matches[k], n);
      const Eigen::Matrix<double, 6, 1> J =
          jacobian(moved[static_cast<std::size_t>(matches[k].reading)], n);
      H.noalias() += J * J.transpose();
      g.noalias() += J * r;
    }
    ++res.iterations;
    Vec6 x;
    if (frozen.count == 0) {
      const Eigen::LDLT<Matrix6> ldlt(H);
      if (ldlt.info() != Eigen::Success) break;
      x = -ldlt.solve(g);
      if (!x.allFinite()) break;
      const Mat3 dR = exp_so3(x.head<3>());
      R = dR * R;
      t = dR * t + x.tail<3>();
    } else {
      // No update of the pivot (the base) along the frozen translation directions, so the
      // reading does not slide along a corridor's axis on noise.
      const Vec3 c = R * frozen.pivot + t;
      x = constrained_step(H, g, c, frozen);
      if (!x.allFinite()) break;
      // p' = Exp(w) (p - c) + c + d.
      const Mat3 dR = exp_so3(x.head<3>());
      R = dR * R;
      t = dR * (t - c) + c + x.tail<3>();
    }
    if (x.tail<3>().norm() < params.converged_translation_m &&
        x.head<3>().norm() < params.converged_rotation_rad) {
      res.converged = true;
      break;
    }
  }
  // The solution's matches, residuals and information.
  const std::size_t kept = match(R, t);
  res.R = R;
  res.t = t;
  res.matches = static_cast<int>(matches.size());
  res.kept = static_cast<int>(kept);
  res.all_residuals.reserve(matches.size());
  res.kept_residuals.reserve(kept);
  Vec3 centroid = Vec3::Zero();
  for (std::size_t k = 0; k < kept; ++k)
    centroid += moved[static_cast<std::size_t>(matches[k].reading)];
  if (kept > 0) res.centroid = centroid / static_cast<double>(kept);
  for (std::size_t k = 0; k < matches.size(); ++k) {
    Vec3 n;
    const double r = std::abs(residual(matches[k], n));
    res.all_residuals.push_back(r);
    if (k < kept) {
      res.kept_residuals.push_back(r);
      const Vec3 p = moved[static_cast<std::size_t>(matches[k].reading)] - res.centroid;
      const Eigen::Matrix<double, 6, 1> J = jacobian(p, n);
      res.information.noalias() += J * J.transpose();
    }
  }
  std::sort(res.all_residuals.begin(), res.all_residuals.end());
  std::sort(res.kept_residuals.begin(), res.kept_residuals.end());
  return res;
}

template IcpResult point_to_plane_icp<pcl::PointXYZ>(const Points&, const MatchTarget&, double,
                                                     const AicpParams&, const Weak&);
template IcpResult point_to_plane_icp<pcl::PointNormal>(const PointsWithNormals&,
                                                        const MatchTarget&, double,
                                                        const AicpParams&, const Weak&);

}  // namespace legato::aicp
