#pragma once
// Reading length-delimited FrameRecord files (what the ego writes).

#include <string>
#include <vector>

#include "actformer/config/record.pb.h"
#include "common/core/status.h"

namespace actformer::config {

// Every record of the file; an error names the file and where it broke.
Result<std::vector<FrameRecord>> read_records(const std::string& path);

}  // namespace actformer::config
