#include "common/pubsub/dds/transport_config.h"

#include "common/core/comma_list.h"

#include <arpa/inet.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace actformer::pubsub {
namespace {

bool is_ipv4(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

Result<uint32_t> parse_uint(const char* name, const std::string& text) {
  char* end = nullptr;
  const unsigned long value = std::strtoul(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value > 0xffffffffUL) {
    return Status::invalid_argument(std::string(name) + " must be a non-negative integer, got '" + text + "'");
  }
  return static_cast<uint32_t>(value);
}

}  // namespace

Result<std::pair<std::string, uint16_t>> split_host_port(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || !is_ipv4(text.substr(0, colon))) {
    return Status::invalid_argument("discovery server must be IPv4:port, got '" + text + "'");
  }
  auto port = parse_uint("discovery server port", text.substr(colon + 1));
  if (!port.is_ok() || *port == 0 || *port > 65535) return Status::invalid_argument("discovery server port must be in [1, 65535], got '" + text + "'");
  return std::make_pair(text.substr(0, colon), static_cast<uint16_t>(*port));
}

Result<SecurityFiles> security_files(const std::string& relative_dir, const std::string& node) {
  const std::string dir = std::filesystem::absolute(relative_dir).lexically_normal().string();
  SecurityFiles files{dir + "/ca.pem", dir + "/governance.p7s", dir + "/" + node + ".pem", dir + "/" + node + ".key",
                      dir + "/" + node + ".permissions.p7s"};
  for (const std::string* path : {&files.ca, &files.governance, &files.certificate, &files.private_key, &files.permissions}) {
    if (::access(path->c_str(), R_OK) != 0) {
      return Status::invalid_argument("DDS-Security: no readable " + *path + " for participant '" + node +
                                      "' (scripts/make-certs writes one per participant)");
    }
  }
  return files;
}

const char* transport_kind_name(TransportConfig::Kind kind) {
  return kind == TransportConfig::Kind::kSharedMemory ? "shm" : "udp";
}

Result<TransportConfig::Kind> TransportConfig::parse_kind(const std::string& name) {
  if (name == "shm") return Kind::kSharedMemory;
  if (name == "udp") return Kind::kUdp;
  return Status::invalid_argument("transport must be 'shm' or 'udp', got '" + name + "'");
}

Status TransportConfig::validate() const {
  if (domain_id > 232) return Status::invalid_argument("DDS domain id must be <= 232, got " + std::to_string(domain_id));
  if (shm_max_message_bytes < 65536 || shm_segment_bytes < shm_max_message_bytes) {
    return Status::invalid_argument("shared-memory segment must hold at least one max-size message (>= 64 KiB)");
  }
  if (faults.any() && kind == Kind::kSharedMemory) {
    // Fast DDS 2.9 does not discover over a shared-memory transport that is
    // wrapped in a ChainingTransport; faults act on UDP datagrams.
    return Status::invalid_argument("transport faults need the UDP transport (--transport udp)");
  }
  if (!discovery_server.empty()) {
    if (kind != Kind::kUdp) return Status::invalid_argument("a discovery server needs the UDP transport");
    if (auto parsed = split_host_port(discovery_server); !parsed.is_ok()) return parsed.status();
  }
  for (const auto& list : {initial_peers, interfaces}) {
    for (const std::string& address : list) {
      if (!is_ipv4(address)) return Status::invalid_argument("not a dotted IPv4 address: '" + address + "'");
    }
  }
  return Status::ok();
}

Result<TransportConfig> TransportConfig::from_env() {
  TransportConfig config;
  if (const char* kind = std::getenv("ACTFORMER_TRANSPORT")) {
    auto parsed = parse_kind(kind);
    if (!parsed.is_ok()) return parsed.status();
    config.kind = *parsed;
  }
  if (const char* domain = std::getenv("ACTFORMER_DOMAIN")) {
    auto parsed = parse_uint("ACTFORMER_DOMAIN", domain);
    if (!parsed.is_ok()) return parsed.status();
    config.domain_id = *parsed;
  }
  if (const char* segment = std::getenv("ACTFORMER_SHM_SEGMENT_MB")) {
    auto parsed = parse_uint("ACTFORMER_SHM_SEGMENT_MB", segment);
    if (!parsed.is_ok()) return parsed.status();
    if (*parsed == 0 || *parsed > 2048) return Status::invalid_argument("ACTFORMER_SHM_SEGMENT_MB must be in [1, 2048]");
    config.shm_segment_bytes = *parsed << 20;
    config.shm_max_message_bytes = std::min(config.shm_max_message_bytes, config.shm_segment_bytes / 4);
  }
  if (const char* peers = std::getenv("ACTFORMER_PEERS")) config.initial_peers = split_comma_list(peers);
  if (const char* interfaces = std::getenv("ACTFORMER_INTERFACES")) config.interfaces = split_comma_list(interfaces);
  if (const char* server = std::getenv("ACTFORMER_DISCOVERY_SERVER")) config.discovery_server = server;
  if (const char* security = std::getenv("ACTFORMER_SECURITY")) config.security_dir = security;
  if (const char* rate = std::getenv("ACTFORMER_RATE_LIMIT_MBPS")) {
    char* end = nullptr;
    config.rate_limit_mbps = std::strtod(rate, &end);
    if (*rate == '\0' || *end != '\0' || !(config.rate_limit_mbps >= 0 && config.rate_limit_mbps <= 100000)) {
      return Status::invalid_argument(std::string("ACTFORMER_RATE_LIMIT_MBPS must be a number in [0, 100000], got '") + rate + "'");
    }
  }
  if (const char* faults = std::getenv("ACTFORMER_FAULTS")) {
    auto parsed = FaultSpec::parse(faults);
    if (!parsed.is_ok()) return Status::invalid_argument("ACTFORMER_FAULTS: " + parsed.status().message());
    config.faults = *parsed;
  }
  if (Status s = config.validate(); !s.is_ok()) return s;
  return config;
}

}  // namespace actformer::pubsub
