#pragma once
// Reads a configuration file (scenario, feature model, selector weights)
// into memory, refusing what is not one: a path that is not a regular file
// (a directory, a device such as /dev/zero, a FIFO) or a file larger than
// max_bytes. Errors name the path.

#include <cstddef>
#include <string>

#include "common/core/status.h"

namespace actformer::config {

inline constexpr std::size_t kMaxConfigFileBytes = 16u << 20;

Result<std::string> read_config_file(const std::string& path, std::size_t max_bytes = kMaxConfigFileBytes);

}  // namespace actformer::config
