#include "common/selection/selector_weights.h"

#include "common/config/config_file.h"

namespace actformer::selection {

// Defined by the build (embed_weights.cmake): the bytes of models/selector.pb.
const std::string& shipped_selector_bytes();

Result<config::SelectorWeights> parse_selector_weights(const std::string& bytes, const std::string& origin) {
  config::SelectorWeights weights;
  if (!weights.ParseFromString(bytes)) return Status::invalid_argument(origin + ": not a SelectorWeights message");
  return weights;
}

Result<config::SelectorWeights> read_selector_weights(const std::string& path) {
  auto bytes = config::read_config_file(path);
  if (!bytes.is_ok()) return bytes.status();  // names the path
  return parse_selector_weights(*bytes, path);
}

Result<config::SelectorWeights> shipped_selector_weights() { return parse_selector_weights(shipped_selector_bytes(), "shipped weights"); }

}  // namespace actformer::selection
