#include "common/pubsub/dds/dds_node.h"

#include "common/accounting/traffic_report.h"

namespace actformer::pubsub {

void DdsNode::write_traffic() const {
  if (!traffic_json.empty()) (void)accounting::write_traffic_json(bus->meter(), name, traffic_json);
}

Result<DdsNode> open_dds_node(const std::string& name, const TransportOptions& transport) {
  auto config = transport.resolve();
  if (!config.is_ok()) return config.status();
  auto bus = DdsBus::create(name, *config);
  if (!bus.is_ok()) return bus.status();
  DdsNode node{name, transport.traffic_json, std::move(bus).value(), nullptr};
  auto link_stats = LinkStatsPublisher::create(*node.bus);
  if (link_stats.is_ok()) {
    node.link_stats = std::move(link_stats).value();
    node.link_stats->start();
  }
  return node;
}

}  // namespace actformer::pubsub
