#pragma once
// Several MCAP recordings of one run as one file: every message of every
// input, in log-time order (a stable k-way merge: each input is read in its
// own order, and of equal log times the earlier input's message goes
// first), written by McapWriter (indexed, with its own summary). A topic in
// several inputs is one channel when its encoding and schema are the same
// everywhere; otherwise the merge fails. Channels without messages are
// kept.
//
// The inputs are read with McapReader: a bad input is the merge's error
// (naming the file and byte) and nothing is written; a truncated input (its
// recorder was killed) gives the messages of its whole chunks and is
// listed. The output is written to `output` + ".part" and renamed over
// `output` once whole, so an input may be the output itself, and a failed
// merge leaves every file as it was.

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/status.h"
#include "recording/mcap/mcap_writer.h"

namespace actformer::recording {

struct McapMergeResult {
  uint64_t inputs = 0, messages = 0, channels = 0, bytes = 0;
  std::vector<std::string> truncated;  // inputs that ended before their Data End
};

Result<McapMergeResult> merge_mcap_files(const std::vector<std::string>& inputs, const std::string& output,
                                         McapWriterOptions options = {});

}  // namespace actformer::recording
