#pragma once
// An exteroceptive measurement of the past (VO, AICP), attached at its capture time.
#include <cstdint>

#include "legato/estimator/types.hpp"

namespace legato {

enum class CorrectionSource : std::uint8_t { kVisualOdometry = 0, kAicp = 1 };

struct Correction {
  CorrectionSource source = CorrectionSource::kVisualOdometry;
  std::uint32_t sequence = 0;  // per source; the same (source, sequence) is applied once
  /// VO (paper eq. 5-6): relative motion of the base link from t_start to t_end, expressed in the
  /// base frame at t_start (translation is what is fused, as in the paper).
  /// AICP (§V-C): the base link's pose in the world at t_end (t_start unused).
  TimeNs t_start_ns = 0;
  TimeNs t_end_ns = 0;
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();
  /// Covariance of [translation, rotation vector]; the rotation error is a local perturbation
  /// in the base frame (R_true = R Exp(dtheta)).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

enum class AttachResult : std::uint8_t {
  kAttached = 0,
  kNotRunning,  // the estimator has not initialised yet
  kInvalid,     // non-finite values, a covariance that is not positive definite, t_start >= t_end
  kDuplicate,   // this (source, sequence) was attached before
  kTooOld,      // capture time (or VO start) before the oldest history entry
  kInFuture,    // capture time later than the newest tick by more than the tolerance
  kPoolFull,    // max_in_flight corrections are already held
};

}  // namespace legato
