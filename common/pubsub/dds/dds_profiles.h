#pragma once
// Fast DDS QoS for participants and for each TopicQos profile. Together
// with TransportConfig this is the only place DDS settings are made.

#include <chrono>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "common/accounting/wire_model.h"
#include "common/pubsub/dds/transport_config.h"
#include "common/pubsub/topic.h"

namespace actformer::pubsub::dds_profiles {

eprosima::fastdds::dds::DomainParticipantQos participant_qos(const std::string& node_name, const TransportConfig& config);
// With config.rate_limit_mbps, FeatureResponse writers publish
// asynchronously through the participant's flow controller, paced to that
// rate; the small topics stay synchronous.
eprosima::fastdds::dds::DataWriterQos writer_qos(TopicQos profile, const TransportConfig& config = {});
eprosima::fastdds::dds::DataReaderQos reader_qos(TopicQos profile);
// The writer's Lifespan QoS: samples expire `lifespan` after their write
// (0: never, the default of every profile). Readers keep the default
// (infinite): Fast DDS readers would measure a sample's age against the
// writer's source timestamp, which needs synchronized clocks.
void set_lifespan(std::chrono::milliseconds lifespan, eprosima::fastdds::dds::DataWriterQos& qos);
// What one sample costs on this transport (for the bandwidth meter).
accounting::WireModel wire_model(const TransportConfig& config);

}  // namespace actformer::pubsub::dds_profiles
