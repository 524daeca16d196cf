#include "common/pubsub/dds/dds_profiles.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>

#include "common/pubsub/faults/fault_transport.h"

namespace actformer::pubsub::dds_profiles {
namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

constexpr uint32_t kUdpMaxMessage = 65500;
constexpr const char* kLinkPacer = "link_pacer";
constexpr uint64_t kPacerPeriodMs = 10;
constexpr int32_t kMaxInstances = 256;  // agents one reader can hear
constexpr std::size_t kInitialSendBuffers = 2;  // participant_qos

struct Profile {
  bool reliable;
  bool transient_local;
  int32_t depth;        // writer history (what a late joiner gets)
  bool liveliness;
  int32_t reader_depth = 0;  // 0: as the writer  // automatic liveliness with a short lease, so a dead writer is noticed
  // Samples whose payloads an endpoint allocates up front, each of the
  // type's maximum serialized size (Fast DDS: min(allocated_samples,
  // depth)); more are allocated when needed. 0: Fast DDS's default.
  int32_t preallocated = 0;
};

// Requests, responses and FrameDone are transient-local: discovery matches
// endpoints topic by topic, and a reader matched a moment after a write must
// still get it (a volatile request written just before the match is lost for
// good). Reliable writers keep that history anyway, so it costs no memory.
Profile profile_of(TopicQos qos) {
  switch (qos) {
    case TopicQos::kWorldState: return {true, false, 4, false};
    // Each agent its own writer keeping its last pose; one reader hears them
    // all, so its history must hold a burst from every agent.
    case TopicQos::kAgentPose: return {true, true, 1, true, 256};
    case TopicQos::kQueryRequest: return {true, true, 16, false};
    // An answer is one sample per camera (docs/WIRE.md, "Recovery within the
    // frame"): the writer keeps 4 answers of 6 cameras (as much as 4 whole
    // answers did), the reader a burst of 6 parts from 40 partners. Only 4
    // are preallocated, as before the cut: a writer per ego preallocating
    // 24 maximum-size samples cost an agent under a flood of stranger egos
    // (tests/hostile) 78 MB.
    case TopicQos::kFeatureResponse: return {true, true, 24, false, 256, 4};
    case TopicQos::kDetections: return {false, false, 1, false};
    case TopicQos::kLinkStats: return {false, false, 1, false};
    case TopicQos::kFrameDone: return {true, true, 16, false};
    // Like poses: each node's writer keeps its last report, for a late world.
    case TopicQos::kNodeReady: return {true, true, 1, false, 256};
  }
  return {true, false, 1, false};
}

template <class EntityQos>
void apply(const Profile& p, EntityQos& qos) {
  qos.reliability().kind = p.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = p.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = p.depth;
  if (p.liveliness) {
    qos.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(2, 0);
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(0, 500'000'000);
  }
  // Fast DDS defaults to 10 instances per keyed reader; no topic is keyed
  // today (see idl/agent_pose.idl), the limit stays for any that will be.
  qos.resource_limits().max_instances = kMaxInstances;
  qos.resource_limits().max_samples_per_instance = p.depth;
  qos.resource_limits().max_samples = kMaxInstances * p.depth;
  if (p.preallocated > 0) qos.resource_limits().allocated_samples = p.preallocated;
  // Samples are unbounded sequences: size payloads per sample.
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // No data sharing, which Fast DDS turns on by itself for plain types
  // (FrameDone) between processes of one host. Its segments hold
  // interprocess mutexes: a peer killed while holding one made a reader
  // throw from a Fast DDS thread and abort the ego (restart world in the
  // fault suite). It would also bypass the transport, so faults and the
  // byte accounting would not see those samples.
  qos.data_sharing().off();
}

rtps::Locator_t udp_locator(const std::string& address) {
  rtps::Locator_t locator;
  rtps::IPLocator::setIPv4(locator, address);
  return locator;
}

// The transport itself, or wrapped by the fault injector when the config's
// faults apply to this node.
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> faulty(
    std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> transport, const std::string& node_name,
    const TransportConfig& config) {
  if (!config.faults.any() || !config.faults.applies_to(node_name)) return transport;
  return with_faults(std::move(transport), config.faults, node_name);
}

// Discovery through the Discovery Server with id 0 at `address` (IPv4:port,
// validated), unicast only.
void become_discovery_client(const std::string& address, dds::DomainParticipantQos& qos) {
  const auto [ip, port] = *split_host_port(address);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  rtps::RemoteServerAttributes server;
  rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
  rtps::Locator_t locator = udp_locator(ip);
  locator.port = port;
  server.metatrafficUnicastLocatorList.push_back(locator);
  discovery.m_DiscoveryServers.push_back(server);
  qos.wire_protocol().builtin.metatrafficMulticastLocatorList.clear();
}

// DDS-Security's builtin plugins with the node's files (checked by the caller).
void secure(const SecurityFiles& files, dds::DomainParticipantQos& qos) {
  auto& properties = qos.properties().properties();
  auto set = [&](const char* name, const std::string& value) { properties.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + files.ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + files.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + files.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + files.ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + files.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + files.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

dds::DomainParticipantQos participant_qos(const std::string& node_name, const TransportConfig& config) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(node_name);
  if (!config.security_dir.empty()) {
    if (auto files = security_files(config.security_dir, node_name); files.is_ok()) secure(*files, qos);
  }
  if (config.rate_limit_mbps > 0) {
    auto pacer = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
    pacer->name = kLinkPacer;
    pacer->period_ms = kPacerPeriodMs;
    pacer->max_bytes_per_period = static_cast<int32_t>(config.rate_limit_mbps * 1e6 / 8 * kPacerPeriodMs / 1000);
    qos.flow_controllers().push_back(pacer);
  }
  qos.transport().use_builtin_transports = false;
  // Fast DDS sizes each send buffer to the largest message a transport takes
  // (16 MiB on shared memory) and by default preallocates, and zeroes, one
  // per thread that might send: 160 MiB per participant before the first
  // sample. Start with a few and let the pool grow when senders overlap.
  qos.allocation().send_buffers.preallocated_number = kInitialSendBuffers;
  qos.allocation().send_buffers.dynamic = true;
  if (config.kind == TransportConfig::Kind::kSharedMemory) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(config.shm_segment_bytes);
    shm->max_message_size(config.shm_max_message_bytes);
    qos.transport().user_transports.push_back(faulty(shm, node_name, config));
    return qos;
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = config.udp_socket_buffer_bytes;
  udp->receiveBufferSize = config.udp_socket_buffer_bytes;
  udp->maxInitialPeersRange = config.max_participants_per_host;
  for (const std::string& address : config.interfaces) udp->interfaceWhiteList.push_back(address);
  qos.transport().user_transports.push_back(faulty(udp, node_name, config));
  qos.transport().send_socket_buffer_size = config.udp_socket_buffer_bytes;
  qos.transport().listen_socket_buffer_size = config.udp_socket_buffer_bytes;
  if (!config.discovery_server.empty()) {
    become_discovery_client(config.discovery_server, qos);
    return qos;
  }
  for (const std::string& peer : config.initial_peers) {
    qos.wire_protocol().builtin.initialPeersList.push_back(udp_locator(peer));
  }
  return qos;
}

dds::DataWriterQos writer_qos(TopicQos profile, const TransportConfig& config) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  apply(profile_of(profile), qos);
  // Only the bulk topic is paced: poses, requests and world states are small
  // and must not queue behind megabytes of features.
  if (config.rate_limit_mbps > 0 && profile == TopicQos::kFeatureResponse) {
    qos.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
    qos.publish_mode().flow_controller_name = kLinkPacer;
  }
  // Frames last 200 ms: a lost fragment must be repaired well within a frame,
  // not after the default 3 s heartbeat.
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  return qos;
}

void set_lifespan(std::chrono::milliseconds lifespan, dds::DataWriterQos& qos) {
  const auto ms = lifespan.count();
  qos.lifespan().duration = ms <= 0 ? eprosima::fastrtps::c_TimeInfinite
                                    : eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms / 1000), static_cast<uint32_t>((ms % 1000) * 1'000'000));
}

dds::DataReaderQos reader_qos(TopicQos profile) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  Profile p = profile_of(profile);
  if (p.reader_depth > 0) p.depth = p.reader_depth;
  apply(p, qos);
  return qos;
}

accounting::WireModel wire_model(const TransportConfig& config) {
  if (config.kind == TransportConfig::Kind::kSharedMemory) {
    return accounting::WireModel::shared_memory(config.shm_max_message_bytes);
  }
  return accounting::WireModel{kUdpMaxMessage, 28};
}

}  // namespace actformer::pubsub::dds_profiles
