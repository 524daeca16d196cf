#include "ego/mode.h"

namespace actformer::ego {

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::kSingle: return "single";
    case Mode::kAllHit: return "all_hit";
    case Mode::kActive: return "active";
    case Mode::kFeatureMap: return "feature_map";
  }
  return "unknown";
}

Result<Mode> parse_mode(const std::string& name) {
  for (Mode m : {Mode::kSingle, Mode::kAllHit, Mode::kActive, Mode::kFeatureMap}) {
    if (name == mode_name(m)) return m;
  }
  return Status::invalid_argument("mode must be single, all_hit, active or feature_map, got '" + name + "'");
}

}  // namespace actformer::ego
