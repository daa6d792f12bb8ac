#pragma once
// An aligned sweep (paper §V-C) as the link's AICP message: the base pose at the end of the
// accumulation in legato's world, its covariance, the overlap and the residual quantiles of
// eq. 7-9.
#include <cstdint>

#include "legato/aicp/aicp_registrar.hpp"
#include "legato/wire/messages.hpp"

namespace legato::perception {

/// `offset_ns` moves the capture time into the clock the link speaks (a recorded dataset's own
/// times are shifted onto this computer's CLOCK_MONOTONIC).
wire::AicpPose to_aicp_pose(const aicp::AicpResult& r, std::uint32_t correction_id,
                            std::int64_t offset_ns);

}  // namespace legato::perception
