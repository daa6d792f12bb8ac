#pragma once
// Checks of a codec's configuration at construction, shared by the codecs. Private to
// legato_drivers.
#include <cmath>
#include <stdexcept>
#include <string>

#include "legato/estimator/types.hpp"

namespace legato::drivers::detail {

/// Throws std::invalid_argument("<codec>: <what>") unless `ok`.
inline void require(const char* codec, bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string(codec) + ": " + what);
}

inline bool positive(double x) { return std::isfinite(x) && x > 0.0; }

/// Every component of `v` within [-limit, limit] (false for NaN).
inline bool within(const Vec3& v, double limit) {
  return std::abs(v.x()) <= limit && std::abs(v.y()) <= limit && std::abs(v.z()) <= limit;
}

}  // namespace legato::drivers::detail
