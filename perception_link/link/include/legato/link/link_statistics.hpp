#pragma once
// What the link counted. Written by the link's threads, read by anyone (relaxed atomics: these
// are counters for reports, not synchronisation).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "legato/wire/codec.hpp"

namespace legato::link {

/// Why a datagram was refused, beyond the decoder's own reasons.
enum class Refusal : std::uint8_t {
  kSourceNotAllowed = 0,  // sender address not on the allow-list
  kUnauthenticated,       // no tag, or another algorithm, while a key is configured
  kBadTag,                // the tag does not match (forged, or another key)
  kReplayed,              // a packet sequence already accepted (replay, or a duplicate)
  kOutOfWindow,           // a packet sequence older than the replay window
  kTooManySources,        // more distinct source ids than the link tracks
  kOwnSource,             // carries our own source id: one of our packets reflected back
  kUnmappedTime,          // a correction whose time cannot be mapped into our clock (yet)
  kUnsolicitedReply,      // a heartbeat reply to no request of ours
  kCount
};
[[nodiscard]] const char* refusal_name(Refusal r);

struct LinkStatistics {
  using Counter = std::atomic<std::uint64_t>;
  Counter datagrams{0};  // received
  Counter accepted{0};   // passed every check
  std::array<Counter, static_cast<std::size_t>(wire::DecodeError::kCount)> decode_errors{};
  std::array<Counter, static_cast<std::size_t>(Refusal::kCount)> refusals{};
  Counter corrections_queued{0};      // handed to the RT ring
  Counter correction_copies{0};       // a resent correction that was already queued: acked again
  Counter corrections_ring_full{0};   // the RT ring was full: not acked, the sender resends
  Counter correction_id_restarts{0};  // ids started again (a restarted perception process)
  Counter states_received{0};
  Counter states_unmapped{0};  // arrived before the clock offset was known: dropped, not refused
  Counter states_sent{0};
  Counter heartbeats_sent{0};
  Counter heartbeat_replies{0};
  Counter acks_sent{0};
  Counter corrections_sent{0};    // first transmissions
  Counter corrections_resent{0};  // retransmissions
  Counter corrections_acked{0};
  Counter corrections_expired{0};  // never acknowledged within resend_timeout
  Counter send_errors{0};
  Counter clock_steps{0};
  Counter priority_refused{0};  // threads that could not take link.thread_priority

  void count(wire::DecodeError e) {
    decode_errors[static_cast<std::size_t>(e)].fetch_add(1, std::memory_order_relaxed);
  }
  void count(Refusal r) {
    refusals[static_cast<std::size_t>(r)].fetch_add(1, std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t decode_error(wire::DecodeError e) const {
    return decode_errors[static_cast<std::size_t>(e)].load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t refused(Refusal r) const {
    return refusals[static_cast<std::size_t>(r)].load(std::memory_order_relaxed);
  }
  /// Every refusal, of the decoder and of the link.
  [[nodiscard]] std::uint64_t refused_total() const;
  /// One line per non-zero counter, "name value", for shutdown summaries and tests.
  [[nodiscard]] std::string summary() const;
};

}  // namespace legato::link
