#include "agent/response_parts.h"

#include <utility>

namespace actformer::agent {

std::vector<msg::FeatureResponse> split_into_parts(msg::FeatureResponse answer) {
  std::vector<msg::CameraFeatures> cameras = std::move(answer.cameras());
  answer.cameras().clear();
  if (answer.status() != msg::RESPONSE_OK || cameras.empty()) {
    answer.part(0);
    answer.parts(1);
    answer.cameras(std::move(cameras));  // an error carries none; an OK answer none either
    return {std::move(answer)};
  }
  std::vector<msg::FeatureResponse> parts;
  parts.reserve(cameras.size());
  const auto n = static_cast<uint32_t>(cameras.size());
  for (uint32_t k = 0; k < n; ++k) {
    msg::FeatureResponse part = answer;  // the header, cameras already moved out
    part.part(k);
    part.parts(n);
    part.cameras().push_back(std::move(cameras[k]));
    parts.push_back(std::move(part));
  }
  return parts;
}

}  // namespace actformer::agent
