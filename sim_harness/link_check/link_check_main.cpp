// actformer_link_check: check that two processes can exchange a large
// FeatureResponse over Fast DDS and what the accounting layer counts.
//
//   actformer_link_check pair --transport shm --bytes 4194304
//   actformer_link_check recv --transport udp --report r.json   (on one host)
//   actformer_link_check send --transport udp --report s.json   (on another)

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/pubsub/dds/transport_cli.h"
#include "sim_harness/link_check/link_check.h"

int main(int argc, char** argv) {
  using actformer::link_check::Options;
  CLI::App app{"Exchange one large FeatureResponse between two processes over Fast DDS"};
  app.require_subcommand(1);
  Options options;
  actformer::pubsub::TransportOptions transport;
  std::string out_dir = "link_check_out";

  auto add_common = [&](CLI::App* cmd) {
    transport.add_to(*cmd);
    cmd->add_option("--topic", options.topic, "topic name");
    cmd->add_option("--bytes", options.payload_bytes, "payload bytes")->check(CLI::Range(0, 256 << 20));
    cmd->add_option("--seed", options.seed, "payload seed");
    cmd->add_option("--timeout", options.timeout_s, "seconds to wait for the peer")->check(CLI::PositiveNumber);
  };
  CLI::App* send = app.add_subcommand("send", "write one sample and wait for its acknowledgement");
  CLI::App* recv = app.add_subcommand("recv", "wait for one sample");
  CLI::App* pair = app.add_subcommand("pair", "run a sender and a receiver as two child processes");
  for (CLI::App* cmd : {send, recv}) {
    add_common(cmd);
    cmd->add_option("--report", options.report_path, "JSON report path")->required();
    cmd->add_option("--payload-out", options.payload_path, "write the payload bytes here");
  }
  add_common(pair);
  pair->add_option("--out", out_dir, "folder for reports and logs");
  CLI11_PARSE(app, argc, argv);

  auto resolved = transport.resolve();
  if (!resolved.is_ok()) {
    spdlog::error("{}", resolved.status().message());
    return 2;
  }
  options.transport = *resolved;
  if (send->parsed()) return actformer::link_check::run_sender(options);
  if (recv->parsed()) return actformer::link_check::run_receiver(options);
  return actformer::link_check::run_pair(argv[0], options, out_dir);
}
