#include "common/pubsub/bus.h"

#include "common/core/guarded.h"

namespace actformer::pubsub {

Status CountingWriter::write(const void* sample) {
  Status status = raw_->write(sample);
  if (status.is_ok()) {
    meter_->record(accounting::Direction::kSent, spec_.name, spec_.type->destination(sample).value_or("*"),
                   spec_.type->frame_id(sample), spec_.type->serialized_size(sample));
  }
  return status;
}

RawCallback Bus::counting_callback(const TopicSpec& spec, RawCallback inner) {
  return [this, topic = spec.name, type = spec.type, inner = std::move(inner)](const void* sample,
                                                                              const SampleInfo& info) {
    meter_.record(accounting::Direction::kReceived, topic, info.source, type->frame_id(sample),
                  type->serialized_size(sample));
    guarded(topic, callback_exceptions_, [&] { inner(sample, info); });
  };
}

}  // namespace actformer::pubsub
