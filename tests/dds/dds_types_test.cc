// The DDS type objects put on the wire exactly the bytes the generated
// Fast DDS type support does (the independent oracle here), with the
// checksum in the last four bytes, and read back what they wrote.

#include <gtest/gtest.h>

#include <memory>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "actformer/msg/agent_posePubSubTypes.h"
#include "actformer/msg/queryPubSubTypes.h"
#include "common/pubsub/dds/dds_types.h"
#include "common/pubsub/messages.h"
#include "common/pubsub/payload_crc.h"

namespace actformer::pubsub {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class DdsType, class T>
std::vector<uint8_t> generated_bytes(T sample) {
  DdsType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

template <class T>
std::vector<uint8_t> dds_type_bytes(T sample) {
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(new_topic_data_type(type_support<T>()));
  EXPECT_NE(type, nullptr);
  SerializedPayload_t payload(type->getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type->serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

msg::FeatureResponse a_response() {
  msg::FeatureResponse response;
  response.ego_id(3);
  response.request_id(7);
  response.frame_id(42);
  msg::CameraFeatures camera;
  camera.camera_id(4);
  camera.payload(std::vector<uint8_t>(1001, 0x5a));
  response.cameras({camera});
  return response;
}

TEST(DdsTypes, WriteTheGeneratedBytesWithTheChecksumLast) {
  const msg::FeatureResponse response = a_response();
  std::vector<uint8_t> expected = generated_bytes<msg::FeatureResponsePubSubType>(response);
  const std::vector<uint8_t> actual = dds_type_bytes(response);
  ASSERT_EQ(actual.size(), expected.size());
  ASSERT_EQ(actual.size(), type_support<msg::FeatureResponse>().serialized_size(&response));
  // The generated support leaves the crc32 field as the sample holds it (0).
  EXPECT_EQ(stored_crc(expected.data(), expected.size()), 0u);
  EXPECT_EQ(stored_crc(actual.data(), actual.size()), payload_crc(actual.data(), actual.size()));
  store_crc(expected.data(), expected.size(), payload_crc(expected.data(), expected.size()));
  EXPECT_EQ(actual, expected);
  EXPECT_EQ(actual, type_support<msg::FeatureResponse>().serialize(&response));
}

TEST(DdsTypes, CarryTheGeneratedNamesAndKeys) {
  EXPECT_EQ(type_support<msg::AgentPose>().type_name(), msg::AgentPosePubSubType().getName());
  EXPECT_EQ(type_support<msg::FeatureResponse>().type_name(), msg::FeatureResponsePubSubType().getName());
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(new_topic_data_type(type_support<msg::AgentPose>()));
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->getName(), type_support<msg::AgentPose>().type_name());
  EXPECT_EQ(type->m_isGetKeyDefined, msg::AgentPosePubSubType().m_isGetKeyDefined);
}

TEST(DdsTypes, ReadBackWhatTheyWroteAndDropCorruptSamples) {
  const msg::FeatureResponse response = a_response();
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(new_topic_data_type(type_support<msg::FeatureResponse>()));
  SerializedPayload_t payload(type->getSerializedSizeProvider(const_cast<msg::FeatureResponse*>(&response))());
  ASSERT_TRUE(type->serialize(const_cast<msg::FeatureResponse*>(&response), &payload));
  msg::FeatureResponse back;
  ASSERT_TRUE(type->deserialize(&payload, &back));
  EXPECT_EQ(back.frame_id(), 42u);
  EXPECT_EQ(back.cameras().at(0).payload(), response.cameras().at(0).payload());

  const uint64_t corrupt_before = type_support<msg::FeatureResponse>().corrupt_samples();
  payload.data[40] ^= 0x10;
  EXPECT_FALSE(type->deserialize(&payload, &back));
  EXPECT_EQ(type_support<msg::FeatureResponse>().corrupt_samples(), corrupt_before + 1);
}

}  // namespace
}  // namespace actformer::pubsub
