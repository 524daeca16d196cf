#pragma once
// link_check: a sender and a receiver process exchange one FeatureResponse
// of a chosen payload size over Fast DDS. Each side writes a JSON report
// (what its BandwidthMeter counted, the sample's serialized size) and the
// payload bytes it sent or received, so a caller can check delivery is
// byte-exact and accounting matches on both sides.

#include <cstdint>
#include <string>

#include "common/pubsub/dds/transport_config.h"
#include "common/pubsub/messages.h"

namespace actformer::link_check {

struct Options {
  pubsub::TransportConfig transport;
  std::string topic = "LinkCheck";
  std::size_t payload_bytes = 4u << 20;
  uint64_t seed = 1;
  double timeout_s = 30;
  std::string report_path;   // JSON report
  std::string payload_path;  // raw payload bytes sent / received
};

// A deterministic FeatureResponse with one camera whose payload has
// `payload_bytes` pseudo-random bytes derived from `seed`.
msg::FeatureResponse make_probe_response(std::size_t payload_bytes, uint64_t seed);

// Each returns the process exit code: 0 on success, 2 on bad options or a
// transport error, 3 on timeout.
int run_sender(const Options& options);
int run_receiver(const Options& options);
// Starts `self_path send` and `self_path recv` as child processes with the
// same options, waits, and prints a table of what each side accounted.
int run_pair(const std::string& self_path, const Options& options, const std::string& out_dir);

}  // namespace actformer::link_check
