#pragma once
// A Fast DDS writer of raw bytes under a project type name: what a hostile
// peer with its own serializer sends. The bytes go out as the serialized
// payload unchanged (encapsulation included), on the project's QoS.

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/pubsub/dds/dds_profiles.h"

namespace actformer::testing {

class RawType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 4u << 20;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<std::vector<uint8_t>*>(data);
    if (bytes.size() > payload->max_size) return false;
    if (!bytes.empty()) std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<uint32_t>(static_cast<std::vector<uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<uint8_t>*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

class RawWriter {
 public:
  RawWriter(const pubsub::TransportConfig& config, const std::string& topic, const std::string& type_name, pubsub::TopicQos qos) {
    namespace dds = eprosima::fastdds::dds;
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
        config.domain_id, pubsub::dds_profiles::participant_qos("hostile_raw", config));
    dds::TypeSupport type(new RawType(type_name));
    type.register_type(participant_);
    auto* t = participant_->create_topic(topic, type_name, dds::TOPIC_QOS_DEFAULT);
    auto* publisher = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    writer_ = publisher->create_datawriter(t, pubsub::dds_profiles::writer_qos(qos));
  }
  ~RawWriter() {
    participant_->delete_contained_entities();
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool write(std::vector<uint8_t> bytes) { return writer_ != nullptr && writer_->write(&bytes); }
  std::size_t matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace actformer::testing
