#pragma once
// A process's node on Fast DDS: its bus, with the transport its flags and
// the environment chose (transport_cli.h), and its LinkStats publisher,
// started. At exit, the process's traffic totals go where --traffic-json
// says.

#include <memory>
#include <string>

#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/dds/transport_cli.h"
#include "common/pubsub/link_stats_publisher.h"

namespace actformer::pubsub {

struct DdsNode {
  std::string name;
  std::string traffic_json;
  std::unique_ptr<DdsBus> bus;
  std::unique_ptr<LinkStatsPublisher> link_stats;

  // Writes the traffic totals to traffic_json, if one was asked for.
  void write_traffic() const;
};

Result<DdsNode> open_dds_node(const std::string& name, const TransportOptions& transport);

}  // namespace actformer::pubsub
