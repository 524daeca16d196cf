#pragma once
// The ego's modes: whom it asks and for what (single: nobody; all_hit: every
// hit pair; active: the selected pairs; feature_map: whole maps), and their
// names on command lines and in records.

#include <string>

#include "common/core/status.h"

namespace actformer::ego {

enum class Mode { kSingle, kAllHit, kActive, kFeatureMap };
const char* mode_name(Mode mode);
// The mode of a name; an error that lists the names otherwise.
Result<Mode> parse_mode(const std::string& name);

}  // namespace actformer::ego
