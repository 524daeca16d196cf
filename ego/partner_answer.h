#pragma once
// One partner's answer within one frame, as it arrives in parts (docs/WIRE.md,
// "Recovery within the frame"): the asks sent (the first, attempt 0, then
// re-asks for what is still missing), the cameras the first ask wants, the
// cameras held (parts that passed the crc, which the bus checks before
// anything is delivered, and the ego's checks), and what was recovered or
// duplicated.
//
// The ask a part answers is found by its request id. A part for a camera
// already held is a duplicate: ignored, counted. Because an agent writes an
// ask's parts in ascending order on a reliable, ordered stream, the arrival
// of an ask's last part (part == parts - 1) means every part of it still
// missing is lost (its sample failed the crc, or expired): lost_now().
// Pure bookkeeping, no clock and no I/O: EgoNode decides when to re-ask
// (reask_policy.h).

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "ego/psa_fusion.h"

namespace actformer::ego {

// One request of the frame to the partner.
struct Ask {
  uint64_t request_id = 0;
  uint32_t attempt = 0;           // 0: the first ask
  std::vector<uint32_t> cameras;  // in request order: cameras[k] answers as part k
  int64_t sent_ns = 0;
  bool last_part_seen = false;    // its last part arrived: its parts still missing are lost
};

struct PartnerAnswer {
  std::vector<Ask> asks;                       // asks.front() is the first ask
  std::set<uint32_t> wanted;                   // the cameras the first ask wants
  std::map<uint32_t, CameraSamples> held;      // decoded parts, by camera
  std::size_t held_feature_bytes = 0;          // their payloads, validity bitmaps and scales
  int64_t last_part_ns = 0;                    // when the last part taken arrived
  uint32_t recovered = 0;                      // parts taken that answered a re-ask
  uint32_t duplicates = 0;                     // parts for a camera already held
  bool reasks_stopped = false;                 // a re-ask was answered with an error

  // The ask with this request id, or null (a stray).
  Ask* ask_of(uint64_t request_id);
  // The wanted cameras not held, ascending.
  std::vector<uint32_t> missing() const;
  bool complete() const { return !wanted.empty() && held.size() == wanted.size(); }
  uint32_t reasks() const { return asks.empty() ? 0 : static_cast<uint32_t>(asks.size() - 1); }
  // True when the latest ask's last part arrived and cameras are missing:
  // they are lost, re-asking need not wait.
  bool lost_now() const;
  // A checked part `part` of `parts` of `ask` arrived (before decoding).
  static void saw_part(Ask& ask, uint32_t part, uint32_t parts);
  // True (and counted) if `camera` is held already: the part is ignored.
  bool duplicate(uint32_t camera);
  // Takes the decoded part of `ask` for `camera` (not held).
  void take(const Ask& ask, uint32_t camera, CameraSamples samples, std::size_t feature_bytes, int64_t arrived_ns);
};

}  // namespace actformer::ego
