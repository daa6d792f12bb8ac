#pragma once
// A VO window (paper eq. 6, in the base frame by eq. 3) as the link's VO message, and the first
// correction id of a process.
#include <cstdint>

#include "legato/vo/visual_odometry.hpp"
#include "legato/wire/messages.hpp"

namespace legato::perception {

/// `offset_ns` moves the measurement's times into the clock the link speaks (the perception
/// computer's CLOCK_MONOTONIC; a recorded sequence's own times are shifted onto it).
wire::VoMotion to_vo_motion(const vo::VoMeasurement& m, std::uint32_t correction_id,
                            std::int64_t offset_ns);

/// The first correction id of this process: the wall clock in seconds. VO sends one id per
/// window and a window lasts at least 1 s (vo.window_s), so a restarted process starts above
/// every id the previous one used and legato never takes its corrections for copies of old ones.
std::uint32_t first_correction_id();

}  // namespace legato::perception
