#pragma once
// Unit conversions of the file format (angles in degrees in YAML, radians everywhere else).
#include <numbers>

namespace legato::config::detail {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;

inline constexpr double deg_to_rad(double deg) { return deg * kDegToRad; }

}  // namespace legato::config::detail
