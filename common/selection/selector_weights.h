#pragma once
// Where the ego's selection-head weights come from: a SelectorWeights file
// (binary Protobuf, what actformer_train_selector writes) or the weights
// shipped with the project (models/selector.pb, embedded at build time, so
// every binary and container has them). Both are checked by
// ActiveMlp::create before use; these only parse.

#include <string>

#include "actformer/config/selector.pb.h"
#include "common/core/status.h"

namespace actformer::selection {

// Errors name `origin` (a path, or "shipped weights").
Result<config::SelectorWeights> parse_selector_weights(const std::string& bytes, const std::string& origin);
Result<config::SelectorWeights> read_selector_weights(const std::string& path);
Result<config::SelectorWeights> shipped_selector_weights();

}  // namespace actformer::selection
