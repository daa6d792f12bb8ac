#pragma once
// An exteroceptive measurement of the past (VO, AICP), attached at its capture time.
#include <cstdint>

#include "legato/estimator/types.hpp"

namespace legato {

enum class CorrectionSource : std::uint8_t { kVisualOdometry = 0, kAicp = 1 };

struct Correction {
  CorrectionSource source = CorrectionSource::kVisualOdometry;
  std::uint32_t sequence = 0;
  /// VO (paper eq. 5-6): relative motion of the base from t_start to t_end.
  /// AICP: the base pose in the world at t_end (t_start unused).
  TimeNs t_start_ns = 0;
  TimeNs t_end_ns = 0;
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

enum class AttachResult : std::uint8_t {
  kAttached = 0,
  kUnsupported,  // this build keeps no history (delayed corrections come with it)
};

}  // namespace legato
