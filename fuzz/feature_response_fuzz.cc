// FeatureResponse at the ego: a serialized sample (one part of an answer),
// deserialized as a DDS reader does, checked and decoded by decode_part
// (what EgoNode::accept_response runs once the request id matched) against
// the ego's frame 3 with a sampled and a whole-map request to agent 1. An
// accepted part must give samples with finite values.

#include <cmath>
#include <cstdlib>

#include "ego/response_decoder.h"
#include "fuzz/cdr.h"
#include "fuzz/fuzz_context.h"

using namespace actformer;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fuzz::Context context;
  auto response = fuzz::from_cdr<msg::FeatureResponse>(data, size);
  if (!response) return 0;
  const bool whole = response->request_id() == fuzz::kWholeMapRequestId;
  const ego::PendingRequest& pending = whole ? context.whole : context.sampled;
  auto samples = ego::decode_part(*response, context.frame, pending, pending.answer.asks.front(), context.pose, fuzz::grid(),
                                  context.model, 0);
  if (!samples.is_ok()) return 0;
  if (response->cameras().size() != 1) std::abort();
  for (float v : samples->semantic) {
    if (!std::isfinite(v)) std::abort();
  }
  return 0;
}
