#pragma once
// How a node's DDS participant reaches its peers. This struct and
// dds_profiles.cpp are the one place transport settings live.
//
//   kSharedMemory: one host. Builtin transports off; a shared-memory
//     transport whose segment holds multi-MB samples unfragmented.
//   kUdp: separate hosts (or UDP on purpose). UDPv4 only, unicast discovery
//     to `initial_peers` (default 127.0.0.1), optionally restricted to
//     `interfaces`. With `discovery_server` ("IPv4:port"), discovery goes
//     through that Fast DDS Discovery Server (fast-discovery-server -i 0)
//     as its client instead: no initial peers, no multicast.
//
// from_env() reads ACTFORMER_TRANSPORT (shm|udp), ACTFORMER_DOMAIN,
// ACTFORMER_PEERS and ACTFORMER_INTERFACES (comma-separated IPv4),
// ACTFORMER_DISCOVERY_SERVER (IPv4:port), ACTFORMER_SECURITY (a folder from
// scripts/make-certs: DDS-Security on, see security_files()),
// ACTFORMER_SHM_SEGMENT_MB, ACTFORMER_RATE_LIMIT_MBPS and ACTFORMER_FAULTS (a FaultSpec: injected
// drops, delays, corruption, partitions); unset variables keep the defaults.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/core/status.h"
#include "common/pubsub/faults/fault_spec.h"

namespace actformer::pubsub {

struct TransportConfig {
  enum class Kind { kSharedMemory, kUdp };

  Kind kind = Kind::kSharedMemory;
  uint32_t domain_id = 0;
  uint32_t shm_segment_bytes = 64u << 20;
  uint32_t shm_max_message_bytes = 16u << 20;
  uint32_t udp_socket_buffer_bytes = 4u << 20;
  std::vector<std::string> initial_peers = {"127.0.0.1"};
  std::vector<std::string> interfaces;  // empty: all
  std::string discovery_server;  // "IPv4:port" of a discovery server (id 0); empty: unicast discovery to initial_peers
  uint32_t max_participants_per_host = 64;  // unicast discovery probes this many ports per peer
  double rate_limit_mbps = 0;  // > 0: FeatureResponse writers paced to this many Mbit/s (a shaped link); 0: unpaced
  FaultSpec faults;  // injected on the datagrams of the nodes it applies to; none by default
  // Non-empty: DDS-Security (PKI-DH authentication, signed governance and
  // permissions, AES-GCM-GMAC) with the files of this folder.
  std::string security_dir;

  // Ok iff domain_id <= 232 (the RTPS port formula's limit), the segment
  // holds at least one max-size message, addresses are dotted IPv4, and a
  // discovery server is IPv4:port on the UDP transport.
  Status validate() const;
  static Result<TransportConfig> from_env();
  static Result<Kind> parse_kind(const std::string& name);
};

const char* transport_kind_name(TransportConfig::Kind kind);

// The DDS-Security files of participant `node` in `dir` (scripts/make-certs
// writes them): the CA both identities and permissions chain to, the
// signed governance, and the node's certificate, key and signed
// permissions. An error names the first file missing.
struct SecurityFiles {
  std::string ca, governance, certificate, private_key, permissions;
};
Result<SecurityFiles> security_files(const std::string& dir, const std::string& node);

// "10.0.0.1:11811" as address and port; an error for anything else.
Result<std::pair<std::string, uint16_t>> split_host_port(const std::string& text);

}  // namespace actformer::pubsub
