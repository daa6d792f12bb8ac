#pragma once
// Inlier detection without a motion hypothesis (FOVIS, after Howard 2008): a rigid motion keeps
// distances, so two correct matches i, j satisfy | |P_i - P_j| - |Q_i - Q_j| | <= tolerance.
// The inliers are a maximal clique of that consistency graph, grown greedily from the most
// connected match.
#include <Eigen/Core>
#include <vector>

namespace legato::vo {

struct CliqueInput {
  Eigen::Vector3d p_ref, p_cur;  // the match's 3D point in the key and the current camera
  double sigma = 0.0;            // combined depth sigma of the two points (m)
};

/// Indices into `in` of the clique (empty when there are fewer than two inputs).
/// tolerance_ij = base_tolerance + 3 sqrt(sigma_i^2 + sigma_j^2).
std::vector<int> maximal_consistent_clique(const std::vector<CliqueInput>& in,
                                           double base_tolerance_m);

}  // namespace legato::vo
