// A sample recording for checking McapWriter with readers this project did
// not write (tools/node/check_mcap.mjs): Protobuf messages of types that
// ship with protobuf itself, so no .proto of ours is needed.
//
//   write_sample_mcap OUT.mcap [--messages N] [--chunk-size BYTES] [--kill-before-close] [--bad-message]
//
// Channels: /clock/a and /clock/b (google.protobuf.Timestamp, one shared
// schema), /blob (google.protobuf.BytesValue, 1000 bytes) and /descriptor
// (google.protobuf.FileDescriptorProto). N messages round robin (default
// 200), log times 1 ms apart. --kill-before-close sends the process SIGKILL
// after the last write, leaving the file a killed recorder leaves.
// --bad-message adds, last, one message on /clock/a that is no Timestamp
// (a truncated varint) with a log time before that channel's previous one.

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/timestamp.pb.h>
#include <google/protobuf/wrappers.pb.h>

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "recording/mcap/mcap_writer.h"

namespace {

using actformer::recording::Channel;
using actformer::recording::McapWriter;
using actformer::recording::McapWriterOptions;
using actformer::recording::Schema;

// Adds `file` after everything it imports.
void add_file(const google::protobuf::FileDescriptor* file, std::set<std::string>& added,
              google::protobuf::FileDescriptorSet& set) {
  if (!added.insert(file->name()).second) return;
  for (int i = 0; i < file->dependency_count(); ++i) add_file(file->dependency(i), added, set);
  file->CopyTo(set.add_file());
}

Channel protobuf_channel(const std::string& topic, const google::protobuf::Descriptor* type) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> added;
  add_file(type->file(), added, set);
  return Channel{topic, "protobuf", Schema{type->full_name(), "protobuf", set.SerializeAsString()}};
}

struct Options {
  std::string path;
  int messages = 200;
  std::size_t chunk_size = 1 << 20;
  bool kill_before_close = false;
  bool bad_message = false;
};

bool parse(int argc, char** argv, Options& options) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--messages" && has_value) options.messages = std::atoi(argv[++i]);
    else if (arg == "--chunk-size" && has_value) options.chunk_size = std::strtoull(argv[++i], nullptr, 10);
    else if (arg == "--kill-before-close") options.kill_before_close = true;
    else if (arg == "--bad-message") options.bad_message = true;
    else if (options.path.empty() && arg.rfind("--", 0) != 0) options.path = arg;
    else return false;
  }
  return !options.path.empty() && options.messages >= 0;
}

// The payload of message `i` on channel `index`, logged at `log_time`.
std::string payload(int index, int i, uint64_t log_time) {
  if (index <= 1) {
    google::protobuf::Timestamp stamp;
    stamp.set_seconds(static_cast<int64_t>(log_time / 1'000'000'000));
    stamp.set_nanos(static_cast<int32_t>(log_time % 1'000'000'000));
    return stamp.SerializeAsString();
  }
  if (index == 2) {
    google::protobuf::BytesValue blob;
    blob.set_value(std::string(1000, static_cast<char>(i % 256)));
    return blob.SerializeAsString();
  }
  google::protobuf::FileDescriptorProto file;
  google::protobuf::Timestamp::descriptor()->file()->CopyTo(&file);
  return file.SerializeAsString();
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse(argc, argv, options)) {
    std::cerr << "usage: write_sample_mcap OUT.mcap [--messages N] [--chunk-size BYTES] [--kill-before-close] "
                 "[--bad-message]\n";
    return 2;
  }
  McapWriterOptions writer_options;
  writer_options.chunk_size = options.chunk_size;
  auto writer = McapWriter::open(options.path, writer_options);
  if (!writer.is_ok()) {
    std::cerr << writer.status().to_string() << "\n";
    return 1;
  }
  const std::vector<Channel> channels = {
      protobuf_channel("/clock/a", google::protobuf::Timestamp::descriptor()),
      protobuf_channel("/clock/b", google::protobuf::Timestamp::descriptor()),
      protobuf_channel("/blob", google::protobuf::BytesValue::descriptor()),
      protobuf_channel("/descriptor", google::protobuf::FileDescriptorProto::descriptor())};
  std::vector<uint16_t> ids;
  for (const Channel& channel : channels) {
    auto id = (*writer)->add_channel(channel);
    if (!id.is_ok()) {
      std::cerr << id.status().to_string() << "\n";
      return 1;
    }
    ids.push_back(*id);
  }
  for (int i = 0; i < options.messages; ++i) {
    const int index = i % static_cast<int>(ids.size());
    const uint64_t log_time = 1'700'000'000'000'000'000ull + 1'000'000ull * static_cast<uint64_t>(i);
    if (auto status = (*writer)->write(ids[static_cast<std::size_t>(index)], log_time, payload(index, i, log_time));
        !status.is_ok()) {
      std::cerr << status.to_string() << "\n";
      return 1;
    }
  }
  if (options.bad_message) {
    if (auto status = (*writer)->write(ids[0], 1'600'000'000'000'000'000ull, "\x08\xff"); !status.is_ok()) {
      std::cerr << status.to_string() << "\n";
      return 1;
    }
  }
  const auto counters = (*writer)->counters();
  std::cerr << "messages " << counters.messages << ", chunks written " << counters.chunks << ", bytes "
            << counters.bytes_written << "\n";
  if (options.kill_before_close) std::raise(SIGKILL);
  if (auto status = (*writer)->close(); !status.is_ok()) {
    std::cerr << status.to_string() << "\n";
    return 1;
  }
  return 0;
}
