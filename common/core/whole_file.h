#pragma once
// Writes a file so that a reader, on this host or another one sharing the
// folder, sees either no file or all of it: the text goes to a temporary
// file beside it (named by host and process), which is then renamed over
// `path`. Writers racing on one path leave one whole copy.

#include <string>

#include "common/core/status.h"

namespace actformer {

Status write_whole_file(const std::string& path, const std::string& text);

}  // namespace actformer
