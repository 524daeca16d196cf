#pragma once
// The transport fault injector as a Fast DDS ChainingTransport: it wraps the
// participant's real transport (shared memory or UDPv4) and applies a
// FaultInjector's verdicts to every datagram. Received datagrams are dropped,
// corrupted, duplicated or held back on a delay line (a thread delivering in
// due-time order, bounded to 256 MiB held; beyond that datagrams are dropped
// and counted). During a partition nothing is sent or received. The counts
// are logged when the participant closes.

#include <memory>
#include <string>

#include <fastdds/rtps/transport/TransportDescriptorInterface.h>

#include "common/pubsub/faults/fault_spec.h"

namespace actformer::pubsub {

// `low_level` wrapped so that `spec` applies to it; the log names `node_name`.
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> with_faults(
    std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level, const FaultSpec& spec,
    const std::string& node_name);

}  // namespace actformer::pubsub
