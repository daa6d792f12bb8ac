#pragma once
// `legato replay`: runs the estimator offline over a run's inputs.bin (+ corrections.bin) with the
// configuration stored in the log, and compares the state sequence with the run's states.bin.
// The estimator is deterministic, so a correct replay is identical bit for bit. A replay may
// leave out the corrections of one source (or all): the same run's inputs then give what the
// estimator would have published without them (IMU-LO, IMU-LO-VO, IMU-LO-AICP from a run with
// both VO and AICP; docs/hil.md).
#include <cstdint>
#include <string>
#include <vector>

#include "legato/state_client.hpp"

namespace legato::runtime {

/// Which of the logged corrections a replay attaches.
struct ReplayOptions {
  bool visual_odometry = true;
  bool aicp = true;
};

struct ReplayResult {
  std::uint64_t ticks = 0;
  std::uint64_t corrections = 0;              // attached
  std::uint64_t left_out = 0;                 // logged, left out by ReplayOptions
  std::uint64_t compared = 0;                 // records compared with states.bin
  std::uint64_t first_mismatch = UINT64_MAX;  // tick of the first differing record
  std::uint64_t tick_gaps = 0;                // ticks missing from the input log (ring overflow)
  bool have_reference = false;
  std::vector<StateRecord> states;  // the replayed sequence
};

/// Replays the run in `dir`. Throws std::runtime_error on a missing or corrupt log.
ReplayResult replay_run(const std::string& dir, const ReplayOptions& options = {});

/// Writes states as legato-state-reader's CSV (its columns; publish_ns is 0 in a replay), for
/// `legato-sim hil-compare`. Throws std::runtime_error when the file cannot be written.
void write_states_csv(const std::vector<StateRecord>& states, const std::string& path);

/// The estimator's part of a record (runtime-only fields cleared) for bitwise comparison.
[[nodiscard]] StateRecord estimator_fields(StateRecord r);

/// Reads every record of a states.bin.
std::vector<StateRecord> read_states(const std::string& path);

}  // namespace legato::runtime
