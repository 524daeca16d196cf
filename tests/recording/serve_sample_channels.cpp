// A FoxgloveServer with sample channels, for checking the server with a
// client the project did not write (tools/node/check_foxglove_ws.mjs).
// Two channels, /sample/a and /sample/b, carry google.protobuf.Timestamp
// messages (schema: Timestamp's FileDescriptorSet), one on each every
// 50 ms for the given number of seconds; the bound port is printed on
// stdout as soon as the server listens.
//
// usage: serve_sample_channels [--port P] [--seconds S]

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/timestamp.pb.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <thread>

#include "recording/foxglove_ws/foxglove_server.h"

namespace {

using actformer::recording::Channel;
using actformer::recording::FoxgloveServer;

// Timestamp's file (it imports nothing) as a FileDescriptorSet.
std::string timestamp_descriptor_set() {
  google::protobuf::FileDescriptorSet set;
  google::protobuf::Timestamp::descriptor()->file()->CopyTo(set.add_file());
  return set.SerializeAsString();
}

uint64_t now_ns() {
  auto now = std::chrono::system_clock::now().time_since_epoch();
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
}

}  // namespace

int main(int argc, char** argv) {
  actformer::recording::FoxgloveServerOptions options;
  int seconds = 10;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--port") == 0) options.port = static_cast<uint16_t>(std::atoi(argv[i + 1]));
    else if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atoi(argv[i + 1]);
    else return std::fprintf(stderr, "usage: %s [--port P] [--seconds S]\n", argv[0]), 2;
  }
  auto server = FoxgloveServer::start(options);
  if (!server.is_ok()) return std::fprintf(stderr, "%s\n", server.status().to_string().c_str()), 1;
  const std::string schema = timestamp_descriptor_set();
  uint16_t ids[2] = {};
  const char* topics[2] = {"/sample/a", "/sample/b"};
  for (int i = 0; i < 2; ++i) {
    auto id = (*server)->add_channel(Channel{topics[i], "protobuf", {"google.protobuf.Timestamp", "protobuf", schema}});
    if (!id.is_ok()) return std::fprintf(stderr, "%s\n", id.status().to_string().c_str()), 1;
    ids[i] = *id;
  }
  std::cout << (*server)->port() << std::endl;

  auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < end) {
    uint64_t t = now_ns();
    google::protobuf::Timestamp stamp;
    stamp.set_seconds(static_cast<int64_t>(t / 1'000'000'000));
    stamp.set_nanos(static_cast<int32_t>(t % 1'000'000'000));
    for (uint16_t id : ids) {
      if (auto s = (*server)->write(id, t, stamp.SerializeAsString()); !s.is_ok()) {
        return std::fprintf(stderr, "%s\n", s.to_string().c_str()), 1;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  auto c = (*server)->counters();
  std::fprintf(stderr, "clients %zu sent %llu dropped %llu protocol_errors %llu\n", c.clients_connected,
               static_cast<unsigned long long>(c.messages_sent), static_cast<unsigned long long>(c.messages_dropped),
               static_cast<unsigned long long>(c.protocol_errors));
  return 0;
}
