#pragma once
// The command-line options every process shares: --transport, --domain,
// --peers, --faults, --security, --traffic-json, on top of the environment (TransportConfig::
// from_env); flags win. And SIGINT/SIGTERM as a stop request.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/pubsub/dds/transport_config.h"

namespace actformer::pubsub {

struct TransportOptions {
  std::string kind;  // empty: keep the environment's
  std::string traffic_json;  // where to write this process's traffic totals at exit

  // Adds the options; call before parsing.
  void add_to(CLI::App& app);
  // The environment's config with the flags applied; an error names the bad value.
  Result<TransportConfig> resolve() const;

 private:
  std::optional<uint32_t> domain_;
  std::vector<std::string> peers_;
  std::optional<std::string> faults_;
  std::optional<std::string> security_;
};

// Installs SIGINT and SIGTERM handlers that set the flag stop_requested() reads.
void install_stop_handlers();
bool stop_requested();

}  // namespace actformer::pubsub
