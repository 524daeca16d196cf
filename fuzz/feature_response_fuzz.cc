// FeatureResponse at the ego: a serialized sample, deserialized as a DDS
// reader does, checked and decoded by decode_response (what
// EgoNode::on_response runs once the request id matched) against the
// ego's frame 3 with a sampled and a whole-map request to agent 1. An
// accepted response must give one sample set per answered camera with
// finite values.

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
  auto samples = ego::decode_response(*response, context.frame, whole ? context.whole : context.sampled, context.pose,
                                      fuzz::grid(), context.model, 0);
  if (!samples.is_ok()) return 0;
  if (samples->size() != response->cameras().size()) std::abort();
  for (const ego::CameraSamples& s : *samples) {
    for (float v : s.semantic) {
      if (!std::isfinite(v)) std::abort();
    }
  }
  return 0;
}
