#pragma once
// What the transport fault injector does to one process's datagrams, parsed
// from text such as
//   "drop=0.1,delay_ms=20,jitter_ms=10,dup=0.01,corrupt=0.001,seed=7,peer=agent_2"
// (ACTFORMER_FAULTS or --faults). Keys:
//   drop, dup, corrupt    probability per received datagram, in [0, 1];
//                         corrupt flips one byte of a user sample's payload
//                         (datagrams without one pass intact)
//   corrupt_any           probability per datagram of one flipped byte
//                         anywhere, RTPS headers and discovery included
//                         (can wedge a reliable stream: see rtps_payload.h)
//   delay_ms, jitter_ms   every received datagram is held delay_ms plus a
//                         uniform [0, jitter_ms) before delivery (so jitter
//                         reorders), both in [0, 10000]
//   partition_at_s,       from partition_at_s after the participant starts,
//   partition_s           for partition_s, nothing is sent or received
//   signals=1             SIGUSR1 starts a partition, SIGUSR2 heals it (the
//                         launcher's partition / heal fault events)
//   seed                  the random stream (default 1)
//   peer                  a node name the faults apply to (repeatable);
//                         without one they apply to every process
//   from                  a node name (repeatable): the faults hit only the
//                         datagrams that node's participant sent (known by
//                         its SPDP announcement, rtps_sender.h), so one link
//                         of the process is faulty and its others are not.
//                         A partition then drops what arrives from that
//                         node (its discovery included) and sends everything:
//                         the node cannot be heard, though it hears us
// An empty text is "no faults". Parse errors name the bad key or value.

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/status.h"

namespace actformer::pubsub {

struct FaultSpec {
  double drop = 0, dup = 0, corrupt = 0, corrupt_any = 0;
  double delay_ms = 0, jitter_ms = 0;
  double partition_at_s = 0, partition_s = 0;
  uint64_t seed = 1;
  bool signals = false;
  std::vector<std::string> peers;
  std::vector<std::string> from;

  static Result<FaultSpec> parse(const std::string& text);
  // True when anything at all would be done to datagrams.
  bool any() const;
  // True when the faults are meant for the node called `node_name`.
  bool applies_to(const std::string& node_name) const;
  // True when datagrams from the node called `sender` are to be faulted.
  bool hits_datagrams_of(const std::string& sender) const;
  // The canonical text form; parse(to_string()) gives the same spec.
  std::string to_string() const;
};

}  // namespace actformer::pubsub
