#pragma once
// Leg odometry (paper §V-A, eq. 2): each foot in stance gives a base velocity
//   v_f = -xdot_b_f - w x x_b_f,
// and the measurement is their combination weighted by each foot's contact probability, with an
// adaptive covariance that grows with impacts and with disagreement between the feet:
//   sigma_k = alpha sigma_{k-1} + (1 - alpha) [ beta sigma0 + (1 - beta) s_k ],
//   s_k = sigma0 + impact_sigma * [impact] + spread_gain * spread_k.
// Feet whose velocity is farther than slip_gate from the consensus are dropped for the tick.
#include <array>

#include "legato/estimator/contact_classifier.hpp"
#include "legato/estimator/params.hpp"
#include "legato/estimator/types.hpp"

namespace legato {

/// One foot's kinematics in the filter's body frame, prepared by the estimator.
struct FootObservation {
  bool valid = false;                       // leg has fresh, finite joint data
  Vec3 position = Vec3::Zero();             // contact point (foot centre - r n), body frame
  Vec3 velocity = Vec3::Zero();             // its velocity relative to the base
  Mat3 velocity_covariance = Mat3::Zero();  // from joint velocity noise: J Sigma_qdot J^T
  FootContact contact{};
  // Flat soles only (LegModel::flat_foot).
  bool flat = false;
  bool rolling = false;           // in contact but turning faster than sole_max_rate: does not vote
  Vec3 sole_rate = Vec3::Zero();  // the sole's angular velocity relative to the base: A qdot
  Mat3 sole_rate_covariance = Mat3::Zero();  // A Sigma_qdot A^T
  Vec3 sole_normal = Vec3::UnitZ();          // the sole's z axis (out of the ground)
};

enum class LegOdometryRefusal : int { kNone = 0, kTooFewStanceLegs, kTooFast, kCount };

struct LegOdometryMeasurement {
  bool valid = false;
  LegOdometryRefusal refusal = LegOdometryRefusal::kNone;
  Vec3 velocity = Vec3::Zero();            // base velocity in the body frame
  Vec3 mean_foot_position = Vec3::Zero();  // weighted mean x_b_f of the voting feet (in w x x)
  Mat3 covariance = Mat3::Identity();      // R of the update
  double sigma = 0.0;                      // current adaptive sigma
  double spread = 0.0;                     // weighted spread of the feet's velocities
  int stance_legs = 0;                     // feet that voted
  std::array<bool, kMaxLegs> used{};       // foot voted this tick
  std::array<bool, kMaxLegs> slipped{};    // foot was dropped by the slip gate
};

class LegOdometry {
 public:
  explicit LegOdometry(const LegOdometryParams& params) : params_(params), sigma_(params.sigma0) {}

  /// Builds the velocity measurement from the feet. `angular_rate` is the body rate (the raw gyro
  /// less a bias fixed at start-up, so that the measurement depends on the inputs only and replays
  /// identically); `gyro_variance` the per-sample variance of its noise. The previous accepted
  /// measurement votes in the slip consensus (it breaks the tie of a trot's two stance feet).
  LegOdometryMeasurement measure(const std::array<FootObservation, kMaxLegs>& feet, int num_legs,
                                 const Vec3& angular_rate, double gyro_variance);

  [[nodiscard]] double sigma() const { return sigma_; }

 private:
  LegOdometryParams params_;
  double sigma_;
  bool has_last_velocity_ = false;
  Vec3 last_velocity_ = Vec3::Zero();
};

}  // namespace legato
