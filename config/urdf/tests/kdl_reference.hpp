#pragma once
// The check of an imported robot against KDL (an independent kinematics library): the URDF's
// legs through legato-urdf's YAML and legato's config loader, then legato's forward kinematics
// against KDL's on random joint angles.
#include <string>
#include <vector>

#include "legato/urdf/urdf_import.hpp"

namespace legato::test {

struct KdlComparison {
  int configurations = 0;           // joint configurations compared, over all legs
  double max_position_error = 0.0;  // m
  double max_rotation_error = 0.0;  // largest entry of R_legato - R_kdl
  double max_jacobian_error = 0.0;  // largest entry, linear (m/rad) and angular rows
};

/// Reads a whole file; fails the calling test when it cannot.
std::string read_text(const std::string& path);

/// Imports `urdf_xml` for `request`, writes and loads the robot: section, and compares every
/// leg with KDL's chain from the base link to the foot link at `samples` random configurations
/// (angles uniform in [-pi, pi], a fixed seed).
KdlComparison compare_with_kdl(const std::string& urdf_xml,
                               const urdf_import::ImportRequest& request, int samples);

}  // namespace legato::test
