#include "common/config/record_io.h"

#include <fstream>

#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/delimited_message_util.h>

namespace actformer::config {

Result<std::vector<FrameRecord>> read_records(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::io(path + ": cannot open");
  google::protobuf::io::IstreamInputStream stream(&in);
  std::vector<FrameRecord> records;
  while (true) {
    FrameRecord record;
    bool clean_eof = false;
    if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&record, &stream, &clean_eof)) {
      if (clean_eof) return records;
      return Status::io(path + ": corrupt or truncated record after " + std::to_string(records.size()) + " records");
    }
    records.push_back(std::move(record));
  }
}

}  // namespace actformer::config
