// actformer_records: prints a length-delimited FrameRecord file, one line of
// JSON per frame (--json) or a short table.
//
//   actformer_records run/records.pb

#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <google/protobuf/util/json_util.h>

#include "actformer/config/record.pb.h"

int main(int argc, char** argv) {
  CLI::App app{"Print ActFormer-DDS per-frame records"};
  std::string path;
  bool json = false;
  app.add_option("records", path, "length-delimited FrameRecord file")->required();
  app.add_flag("--json", json, "one JSON object per frame");
  CLI11_PARSE(app, argc, argv);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << path << ": cannot open\n";
    return 2;
  }
  google::protobuf::io::IstreamInputStream stream(&in);
  actformer::config::FrameRecord record;
  bool clean_eof = false;
  int frames = 0;
  if (!json) std::printf("%8s %-12s %6s %8s %8s %12s %12s %10s %5s %5s\n", "frame", "mode", "cars", "N_ori", "N_act", "req_bytes", "resp_bytes", "total_ms", "dets", "gt");
  while (true) {
    record.Clear();  // parsing merges into the message
    if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&record, &stream, &clean_eof)) break;
    ++frames;
    if (json) {
      std::string line;
      google::protobuf::util::JsonPrintOptions options;
      (void)google::protobuf::util::MessageToJsonString(record, &line, options);
      std::cout << line << "\n";
      continue;
    }
    uint64_t request = 0, response = 0;
    for (const auto& b : record.bytes()) {
      if (b.topic().rfind("QueryRequest", 0) == 0 && b.outgoing()) request += b.payload_bytes() + b.overhead_bytes();
      if (b.topic().rfind("FeatureResponse", 0) == 0 && !b.outgoing()) response += b.payload_bytes() + b.overhead_bytes();
    }
    std::printf("%8llu %-12s %6u %8llu %8llu %12llu %12llu %10.1f %5d %5d\n", static_cast<unsigned long long>(record.frame_id()),
                record.mode().c_str(), record.n_cars(), static_cast<unsigned long long>(record.n_ori()),
                static_cast<unsigned long long>(record.n_act()), static_cast<unsigned long long>(request),
                static_cast<unsigned long long>(response), record.latency().total_ms(), record.detections_size(),
                record.ground_truth_size());
  }
  if (!clean_eof) {
    std::cerr << path << ": truncated or corrupt record after frame " << frames << "\n";
    return 1;
  }
  return 0;
}
