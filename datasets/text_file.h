#pragma once
// The whole text of a dataset file: not_found naming the path when it is
// absent, io when it cannot be read. And writing one whole (the writers'
// tables and frame files), creating its folders.

#include <string>

#include "common/core/status.h"

namespace actformer::datasets {

Result<std::string> read_text_file(const std::string& path);
Status write_text_file(const std::string& path, const std::string& text);

}  // namespace actformer::datasets
