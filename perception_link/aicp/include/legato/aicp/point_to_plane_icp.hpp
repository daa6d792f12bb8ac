#pragma once
// Point-to-plane ICP with a trimmed outlier filter (paper §V-C): each iteration matches every
// reading point to its nearest reference point, keeps the closest `keep_ratio` of the matches
// (AICP tunes it by the overlap: clamp(Omega, 0.25, 0.70)), and solves the linearised
// point-to-plane least squares for a rigid update of the reading in the world frame. Translation
// directions given as frozen are never updated (a partial alignment, AicpParams::
// partial_alignment): the base keeps its initial position along them.
#include <pcl/kdtree/kdtree_flann.h>

#include <vector>

#include "legato/aicp/aicp_params.hpp"
#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Translation directions that the matched normals barely fix (a corridor's axis). axes is an
/// orthonormal basis whose first `count` columns (at most two) are the weak directions.
/// weak_translation: the eigenvectors of the translation information sum(n n^T), ascending, the
/// weak ones carrying less than the share min_share of its trace.
struct Weak {
  int count = 0;
  Mat3 axes = Mat3::Identity();
  /// For ICP: the point (in the reading as given) whose motion along the weak axes is frozen,
  /// the base's position.
  Vec3 pivot = Vec3::Zero();
};
Weak weak_translation(const Mat3& translation_information, double min_share);
/// The directions a partial alignment solves for, as columns in [w, d] coordinates: every
/// rotation, and the translations along the axes that are not weak (6 x (6 - count)).
using FreeBasis = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
FreeBasis free_basis(const Weak& weak);

/// A reference cloud ready for matching.
struct MatchTarget {
  PointsWithNormals::Ptr cloud;
  pcl::KdTreeFLANN<pcl::PointNormal> tree;
  explicit MatchTarget(PointsWithNormals::Ptr c);
};

struct IcpResult {
  Mat3 R = Mat3::Identity();  // world <- world: applied to the reading
  Vec3 t = Vec3::Zero();
  int iterations = 0;
  bool converged = false;
  int matches = 0;  // reading points with a reference point within max_correspondence
  int kept = 0;     // of which kept by the trimmed filter
  /// |point-to-plane residual| of the kept matches, and of all matches, at the solution, sorted.
  std::vector<double> kept_residuals, all_residuals;
  /// Information of the solution, J^T J over the kept matches, for a perturbation of the aligned
  /// reading about the kept points' centroid: p' = Exp(w) (p - c) + c + d, in [w, d] order. Its
  /// inverse times the residual variance is the ICP's covariance.
  Matrix6 information = Matrix6::Zero();
  Vec3 centroid = Vec3::Zero();
};

/// Instantiated for pcl::PointXYZ and pcl::PointNormal. A reading with normals (turned toward
/// its sensor, as the reference's) is matched only where the two normals agree
/// (AicpParams::min_normal_cos); a reading of points alone is matched by distance only. The
/// reading is never moved along the first frozen.count axes of frozen at frozen.pivot.
template <typename ReadingPoint>
IcpResult point_to_plane_icp(const pcl::PointCloud<ReadingPoint>& reading,
                             const MatchTarget& reference, double keep_ratio,
                             const AicpParams& params, const Weak& frozen = {});

/// The q-quantile (q in [0, 1]) of sorted values; 0 for none.
double quantile(const std::vector<double>& sorted, double q);

}  // namespace legato::aicp
