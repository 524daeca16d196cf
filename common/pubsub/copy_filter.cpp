#include "common/pubsub/copy_filter.h"

#include <vector>

#include "common/pubsub/payload_crc.h"

namespace actformer::pubsub {

bool CopyFilter::admit(const void* sample, const std::string& source) {
  const std::vector<uint8_t> bytes = type_.serialize(sample);
  const uint32_t digest = payload_crc(bytes.data(), bytes.size());
  std::lock_guard lock(mutex_);
  const auto it = last_.find(source);
  if (it != last_.end() && it->second == digest) return false;
  if (it == last_.end() && last_.size() >= max_sources_) last_.clear();
  last_[source] = digest;
  return true;
}

}  // namespace actformer::pubsub
