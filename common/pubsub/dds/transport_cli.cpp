#include "common/pubsub/dds/transport_cli.h"

#include <atomic>
#include <csignal>

namespace actformer::pubsub {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

void TransportOptions::add_to(CLI::App& app) {
  app.add_option("--transport", kind, "shm (one host) or udp (default: $ACTFORMER_TRANSPORT or shm)")
      ->check(CLI::IsMember({"shm", "udp"}));
  app.add_option("--domain", domain_, "DDS domain id (default: $ACTFORMER_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--peers", peers_, "UDP unicast discovery peers, IPv4 (default: $ACTFORMER_PEERS or 127.0.0.1)");
  app.add_option("--faults", faults_, "inject transport faults, e.g. drop=0.1,delay_ms=20,seed=7 (default: $ACTFORMER_FAULTS)");
  app.add_option("--security", security_, "DDS-Security with this folder of scripts/make-certs (default: $ACTFORMER_SECURITY)");
  app.add_option("--traffic-json", traffic_json, "write this process's traffic totals here at exit");
}

Result<TransportConfig> TransportOptions::resolve() const {
  auto config = TransportConfig::from_env();
  if (!config.is_ok()) return config.status();
  if (!kind.empty()) {
    auto parsed = TransportConfig::parse_kind(kind);
    if (!parsed.is_ok()) return parsed.status();
    config->kind = *parsed;
  }
  if (domain_) config->domain_id = *domain_;
  if (!peers_.empty()) config->initial_peers = peers_;
  if (faults_) {
    auto parsed = FaultSpec::parse(*faults_);
    if (!parsed.is_ok()) return Status::invalid_argument("--faults: " + parsed.status().message());
    config->faults = *parsed;
  }
  if (security_) config->security_dir = *security_;
  if (Status s = config->validate(); !s.is_ok()) return s;
  return config;
}

void install_stop_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool stop_requested() { return g_stop; }

}  // namespace actformer::pubsub
