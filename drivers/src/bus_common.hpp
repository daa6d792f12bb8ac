#pragma once
// Helpers shared by the bus transports (SocketCAN and cannelloni/UDP). Private to legato_drivers.
#include <time.h>

#include <cstring>
#include <string>

#include "legato/estimator/types.hpp"

namespace legato::drivers::detail {

inline constexpr TimeNs kNsPerS = 1'000'000'000;

inline TimeNs to_ns(const timespec& t) {
  return static_cast<TimeNs>(t.tv_sec) * kNsPerS + t.tv_nsec;
}

inline std::string errno_text(int err) { return std::string(std::strerror(err)); }

}  // namespace legato::drivers::detail
