// actformer_records: prints a length-delimited FrameRecord file, one line of
// JSON per frame (--json) or a short table; or converts it to an MCAP file
// (--mcap) with the channels a record holds (detections, ground truth,
// stats; recording/run/records_to_channels.h).
//
//   actformer_records run/records.pb
//   actformer_records run/records.pb --mcap run/records.mcap

#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <google/protobuf/util/json_util.h>

#include "common/config/record_io.h"
#include "recording/mcap/mcap_writer.h"
#include "recording/run/records_to_channels.h"

namespace {

int to_mcap(const std::vector<actformer::config::FrameRecord>& records, const std::string& out, uint32_t ego_id) {
  using namespace actformer::recording;
  auto writer = McapWriter::open(out, {});
  if (!writer.is_ok()) {
    std::cerr << writer.status().message() << "\n";
    return 1;
  }
  auto written = write_record_channels(records, ego_id, **writer);
  actformer::Status closed = (*writer)->close();
  if (!written.is_ok() || !closed.is_ok()) {
    std::cerr << (written.is_ok() ? closed : written.status()).message() << "\n";
    return 1;
  }
  std::printf("%s: %zu frames, %llu messages\n", out.c_str(), records.size(), static_cast<unsigned long long>(*written));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Print ActFormer-DDS per-frame records"};
  std::string path;
  bool json = false;
  std::string mcap_path;
  uint32_t ego_id = 0;
  app.add_option("records", path, "length-delimited FrameRecord file")->required();
  app.add_flag("--json", json, "one JSON object per frame");
  app.add_option("--mcap", mcap_path, "write the records' detections, ground truth and stats to this MCAP file instead");
  app.add_option("--ego-id", ego_id, "the ego the records are of (channel names /ego_<id>/...)");
  CLI11_PARSE(app, argc, argv);
  auto records = actformer::config::read_records(path);
  if (!records.is_ok()) {
    std::cerr << records.status().message() << "\n";
    return 1;
  }
  if (!mcap_path.empty()) return to_mcap(*records, mcap_path, ego_id);
  if (!json) {
    std::printf("%8s %-12s %5s %8s %8s %11s %12s %9s %5s %5s\n", "frame", "mode", "cars", "N_ori", "N_act", "req_bytes",
                "resp_bytes", "total_ms", "dets", "gt");
  }
  for (const auto& record : *records) {
    if (json) {
      std::string line;
      (void)google::protobuf::util::MessageToJsonString(record, &line, google::protobuf::util::JsonPrintOptions());
      std::cout << line << "\n";
      continue;
    }
    uint64_t request = 0, response = 0;
    for (const auto& b : record.bytes()) {
      if (b.topic().rfind("QueryRequest", 0) == 0 && b.outgoing()) request += b.payload_bytes() + b.overhead_bytes();
      if (b.topic().rfind("FeatureResponse", 0) == 0 && !b.outgoing()) response += b.payload_bytes() + b.overhead_bytes();
    }
    std::printf("%8llu %-12s %5u %8llu %8llu %11llu %12llu %9.1f %5d %5d\n", static_cast<unsigned long long>(record.frame_id()),
                record.mode().c_str(), record.n_cars(), static_cast<unsigned long long>(record.n_ori()),
                static_cast<unsigned long long>(record.n_act()), static_cast<unsigned long long>(request),
                static_cast<unsigned long long>(response), record.latency().total_ms(), record.detections_size(),
                record.ground_truth_size());
  }
  return 0;
}
