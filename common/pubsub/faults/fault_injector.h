#pragma once
// The decisions of the transport fault injector, apart from any transport:
// for each datagram, drop it, corrupt one byte (of a user sample's payload
// for `corrupt`, anywhere for `corrupt_any`), duplicate it, or hold it
// back, drawn from one random stream seeded by the spec's seed and the node
// name, plus the partition window.
// With `from=`, only datagrams whose sender is one of the named nodes are
// faulted; the injector learns senders' names from the SPDP announcements
// it receives (at most kMaxKnownSenders). Sends are then never blocked.
// Counts what it did. Thread-safe: transports receive on several threads.

#include <atomic>
#include <chrono>
#include <map>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "common/pubsub/faults/fault_spec.h"
#include "common/pubsub/faults/rtps_payload.h"
#include "common/pubsub/faults/rtps_sender.h"

namespace actformer::pubsub {

struct FaultCounts {
  uint64_t received = 0, sent = 0;
  uint64_t dropped = 0, duplicated = 0, corrupted = 0, delayed = 0;
  uint64_t partitioned_in = 0, partitioned_out = 0;
  uint64_t delay_overflow = 0;  // held back beyond the delay line's bound: dropped
  uint64_t spared = 0;          // with from=: datagrams of other senders, passed intact
};

class FaultInjector {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kMaxKnownSenders = 1024;

  struct Verdict {
    bool drop = false;
    bool duplicate = false;
    std::size_t corrupt_at = SIZE_MAX;  // SIZE_MAX: intact
    uint8_t corrupt_xor = 0;            // non-zero: the byte at corrupt_at is xor-ed with it
    Clock::duration delay{0};
  };

  FaultInjector(FaultSpec spec, std::string node_name, Clock::time_point start = Clock::now());

  // With spec.signals: SIGUSR1 starts a partition of this process, SIGUSR2
  // heals it (handlers installed by the first such injector).
  static void partition_by_signal(bool partitioned);

  // What to do with one received datagram. A `corrupt` draw on a datagram
  // without user payload (rtps_payload.h) leaves it intact and uncounted.
  Verdict on_receive(const uint8_t* datagram, std::size_t size, Clock::time_point now = Clock::now());
  // True when a datagram sent now must be swallowed (partition).
  bool blocks_send(Clock::time_point now = Clock::now());
  void count_delay_overflow();

  FaultCounts counts() const;
  // One line: the spec and the counts, for the log.
  std::string summary() const;
  const FaultSpec& spec() const { return spec_; }

 private:
  bool partitioned(Clock::time_point now);
  // False when `from=` names senders and this datagram's is none of them.
  bool aimed_at(const uint8_t* datagram, std::size_t size);
  // A uniform byte of the ranges; SIZE_MAX when they are empty.
  std::size_t pick_payload_byte(const std::vector<ByteRange>& ranges);

  const FaultSpec spec_;
  const std::string node_name_;
  const Clock::time_point start_;
  mutable std::mutex mutex_;
  std::mt19937_64 random_;
  FaultCounts counts_;
  std::map<RtpsGuidPrefix, std::string> sender_names_;  // learned from SPDP, with from=
  int partition_phase_ = 0;  // 0 before, 1 during, 2 healed (for the log)
};

}  // namespace actformer::pubsub
