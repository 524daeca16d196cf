#include "common/pubsub/dds/dds_types.h"

#include <map>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "actformer/msg/agent_posePubSubTypes.h"
#include "actformer/msg/detectionsPubSubTypes.h"
#include "actformer/msg/link_statsPubSubTypes.h"
#include "actformer/msg/node_readyPubSubTypes.h"
#include "actformer/msg/queryPubSubTypes.h"
#include "actformer/msg/world_statePubSubTypes.h"
#include "common/pubsub/messages.h"

namespace actformer::pubsub {
namespace {

namespace rtps = eprosima::fastrtps::rtps;

template <class DdsType>
class NeutralDdsType final : public DdsType {
 public:
  explicit NeutralDdsType(const TypeSupport& support) : support_(support) {}

  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const std::size_t length = support_.serialize_to(data, payload->data, payload->max_size);
    if (length == 0) return false;
    payload->length = static_cast<uint32_t>(length);
    payload->encapsulation = (payload->data[1] & 1) != 0 ? CDR_LE : CDR_BE;
    return true;
  }

  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    return support_.deserialize(payload->data, payload->length, data);
  }

 private:
  const TypeSupport& support_;
};

using Factory = eprosima::fastdds::dds::TopicDataType* (*)(const TypeSupport&);

template <class T, class DdsType>
std::pair<const std::string, Factory> entry() {
  return {type_support<T>().type_name(),
          [](const TypeSupport& support) -> eprosima::fastdds::dds::TopicDataType* {
            return new NeutralDdsType<DdsType>(support);
          }};
}

}  // namespace

eprosima::fastdds::dds::TopicDataType* new_topic_data_type(const TypeSupport& support) {
  static const std::map<std::string, Factory> factories = {
      entry<msg::WorldState, msg::WorldStatePubSubType>(),
      entry<msg::AgentPose, msg::AgentPosePubSubType>(),
      entry<msg::QueryRequest, msg::QueryRequestPubSubType>(),
      entry<msg::FeatureResponse, msg::FeatureResponsePubSubType>(),
      entry<msg::Detections, msg::DetectionsPubSubType>(),
      entry<msg::LinkStats, msg::LinkStatsPubSubType>(),
      entry<msg::FrameDone, msg::FrameDonePubSubType>(),
      entry<msg::NodeReady, msg::NodeReadyPubSubType>(),
  };
  const auto it = factories.find(support.type_name());
  return it == factories.end() ? nullptr : it->second(support);
}

}  // namespace actformer::pubsub
