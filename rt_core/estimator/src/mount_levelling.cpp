#include "legato/estimator/mount_levelling.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace legato {
namespace {

/// The smallest rotation that takes the ground's normal (IMU frame) onto up: about normal x up.
MountLevelling rotate_onto_up(const Vec3& normal, const Vec3& up, const InitParams& params,
                              MountLevelling out) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(normal, up);
  out.angle_rad = Eigen::AngleAxisd(q).angle();
  if (!(out.angle_rad <= params.max_mount_correction)) {
    out.outcome = MountLevellingOutcome::kTooLarge;
    return out;
  }
  out.correction = q.toRotationMatrix();
  out.outcome = MountLevellingOutcome::kApplied;
  return out;
}

}  // namespace

MountLevelling level_mount_from_feet(const std::array<FootObservation, kMaxLegs>& feet,
                                     int num_legs, const Vec3& mean_specific_force,
                                     const InitParams& params) {
  MountLevelling out;
  if (!params.level_mount_from_feet) return out;
  // The feet standing on the ground.
  const auto in_contact = [](const FootObservation& f) {
    return f.valid && f.contact.probability >= 0.5;
  };
  Vec3 sum = Vec3::Zero();
  for (int l = 0; l < num_legs; ++l) {
    const FootObservation& f = feet[static_cast<std::size_t>(l)];
    if (!in_contact(f)) continue;
    sum += f.position;
    ++out.feet;
  }
  const Vec3 up = mean_specific_force.normalized();  // at rest the specific force points up
  if (out.feet < 3) {
    // Fewer than three feet span no plane, but a flat sole on the ground is that plane: the
    // mean of the stance soles' normals (a biped standing on both feet).
    Vec3 normal_sum = Vec3::Zero();
    int soles = 0;
    for (int l = 0; l < num_legs; ++l) {
      const FootObservation& f = feet[static_cast<std::size_t>(l)];
      if (!in_contact(f) || !f.flat) continue;
      normal_sum += f.sole_normal;
      ++soles;
    }
    if (soles == 0 || !(normal_sum.norm() > 0.5)) {
      out.outcome = MountLevellingOutcome::kTooFewFeet;
      return out;
    }
    return rotate_onto_up(normal_sum.normalized(), up, params, out);
  }
  const Vec3 centre = sum / static_cast<double>(out.feet);
  Mat3 scatter = Mat3::Zero();
  for (int l = 0; l < num_legs; ++l) {
    const FootObservation& f = feet[static_cast<std::size_t>(l)];
    if (!in_contact(f)) continue;
    const Vec3 d = f.position - centre;
    scatter.noalias() += d * d.transpose();
  }
  scatter /= static_cast<double>(out.feet);
  // The plane's normal is the direction of least spread; the feet must spread in the other two
  // (eigenvalues in increasing order).
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  if (eig.info() != Eigen::Success ||
      !(eig.eigenvalues()(1) >= params.min_feet_spread_m * params.min_feet_spread_m)) {
    out.outcome = MountLevellingOutcome::kFeetInALine;
    return out;
  }
  Vec3 normal = eig.eigenvectors().col(0).normalized();
  if (normal.dot(up) < 0.0) normal = -normal;
  return rotate_onto_up(normal, up, params, out);
}

const char* mount_levelling_name(MountLevellingOutcome o) {
  switch (o) {
    case MountLevellingOutcome::kOff:
      return "off";
    case MountLevellingOutcome::kApplied:
      return "applied";
    case MountLevellingOutcome::kTooFewFeet:
      return "too few feet in contact (three points or a flat sole)";
    case MountLevellingOutcome::kFeetInALine:
      return "stance feet in a line";
    case MountLevellingOutcome::kTooLarge:
      return "feet plane too far from level";
  }
  return "unknown";
}

}  // namespace legato
