#pragma once
// The Fast DDS type objects of the topic types. Each one is the generated
// type support (its name, key hashing and sample allocation) with its
// serializer and deserializer replaced by the neutral TypeSupport's, so DDS
// writes the checksummed bytes the in-process bus counts, and a malformed
// or corrupt sample is dropped and counted instead of throwing.

#include "common/pubsub/type_support.h"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace actformer::pubsub {

// A new Fast DDS type object for `support`'s topic type (the caller takes
// ownership), or nullptr if it is not one of the topic types.
eprosima::fastdds::dds::TopicDataType* new_topic_data_type(const TypeSupport& support);

}  // namespace actformer::pubsub
