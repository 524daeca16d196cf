#pragma once
// How an answer is cut for the wire (docs/WIRE.md, "Recovery within the
// frame"): one FeatureResponse sample per camera, each with its own crc32,
// so a corrupt datagram costs the ego one camera, which it can ask for
// again, not the whole partner. Part k carries the k-th camera of the
// answer (the request's camera order; whole maps: the frame's), `part` = k
// and `parts` = the number of cameras. Every part repeats the header:
// request, agent, ego and frame ids, status, timing and the clock stamps.
// An error, or an answer without cameras, is one part (0 of 1) without
// cameras. The caller writes the parts in ascending order, so a reader of a
// reliable, ordered stream that got part k knows every missing part below
// k is lost.

#include <vector>

#include "actformer/msg/query.h"

namespace actformer::agent {

std::vector<msg::FeatureResponse> split_into_parts(msg::FeatureResponse answer);

}  // namespace actformer::agent
