#pragma once
// Probabilistic contact (Camurri et al., RA-L 2017, used by paper §V-A): the vertical ground
// reaction force of each foot, estimated from joint torques or measured by a foot sensor
// (contact.force_source), is mapped to a contact probability; a fast change of that force marks
// an impact. A contact switch gives the probability directly.
#include <array>

#include "legato/estimator/params.hpp"
#include "legato/estimator/types.hpp"

namespace legato {

struct FootContact {
  double force_z = 0.0;      // N, vertical ground reaction force (world z, positive = pushing up)
  double probability = 0.0;  // of stable contact, in [0, 1]
  bool impact = false;       // an impact happened within impact_hold_s
};

class ContactClassifier {
 public:
  explicit ContactClassifier(const ContactParams& params) : params_(params) {}

  /// Classifies one foot from its vertical force; dt is the time since its previous call.
  FootContact update(int leg, double force_z, double dt);
  /// A contact switch: probability 1 when closed, 0 when open; no force, no impact.
  [[nodiscard]] static FootContact from_flag(bool in_contact) {
    FootContact c;
    c.probability = in_contact ? 1.0 : 0.0;
    return c;
  }
  /// Forgets the history of one leg (after it was stale).
  void reset(int leg);

 private:
  struct LegState {
    bool has_previous = false;
    double previous_force_z = 0.0;
    bool schmitt_in_contact = false;
    double impact_time_left = 0.0;
  };
  ContactParams params_;
  std::array<LegState, kMaxLegs> legs_{};
};

/// Ground reaction force on the foot in the frame of J from joint torques:
///   f = -J^-T (tau - tau_g),   via the damped normal equations (J J^T + lambda I) f = -J (tau -
///   tau_g)
/// so that legs with more or fewer than 3 joints work too. tau_g holds the leg's own weight.
Vec3 ground_reaction_force(const LegJacobian& J, const LegJointVec& tau,
                           const LegJointVec& tau_gravity, int num_joints);

}  // namespace legato
