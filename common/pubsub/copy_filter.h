#pragma once
// The reader's half of copies_of (topic.h): a sample written twice arrives
// twice, back to back from its writer, and the second must not reach node
// code. A CopyFilter remembers, per source node, the digest of the last
// sample it let through (CRC-32 of its serialization) and refuses one with
// the same digest: the copy, or a replay of the very same sample. A copy
// whose original was lost (corrupt, refused before this filter) differs
// from the last sample let through and goes on. Different samples always
// differ (every one names its frame, and WorldState its run).
//
// Memory: one digest per source; past max_sources the table is cleared
// (a copy may then pass once). Thread-safe.

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "common/pubsub/type_support.h"

namespace actformer::pubsub {

class CopyFilter {
 public:
  explicit CopyFilter(const TypeSupport& type, std::size_t max_sources = 1024) : type_(type), max_sources_(max_sources) {}
  // True if `sample` from `source` should be delivered; false for a copy.
  bool admit(const void* sample, const std::string& source);

 private:
  const TypeSupport& type_;
  std::size_t max_sources_;
  std::mutex mutex_;
  std::map<std::string, uint32_t> last_;
};

}  // namespace actformer::pubsub
