#pragma once
// The ego's modes are record.proto's RunMode (whom it asks and for what:
// single, nobody; all_hit, every hit pair; active, the selected pairs;
// feature_map, whole maps). Their names: common/config/vocabulary.h.

#include "common/config/vocabulary.h"

namespace actformer::ego {

using Mode = config::RunMode;

}  // namespace actformer::ego
