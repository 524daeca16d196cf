#include "common/pubsub/bus.h"

#include "common/core/guarded.h"
#include "common/pubsub/copy_filter.h"

namespace actformer::pubsub {

Status CountingWriter::write(const void* sample) {
  for (int copy = 0; copy < copies_of(spec_.qos); ++copy) {
    Status status = raw_->write(sample);
    if (!status.is_ok()) return status;
    meter_->record(accounting::Direction::kSent, spec_.name, spec_.type->destination(sample).value_or("*"),
                   spec_.type->frame_id(sample), spec_.type->serialized_size(sample));
  }
  return Status::ok();
}

RawCallback Bus::counting_callback(const TopicSpec& spec, RawCallback inner) {
  std::shared_ptr<CopyFilter> copies = copies_of(spec.qos) > 1 ? std::make_shared<CopyFilter>(*spec.type) : nullptr;
  return [this, topic = spec.name, type = spec.type, copies, inner = std::move(inner)](const void* sample,
                                                                                      const SampleInfo& info) {
    meter_.record(accounting::Direction::kReceived, topic, info.source, type->frame_id(sample),
                  type->serialized_size(sample));
    if (copies && !copies->admit(sample, info.source)) {
      ++duplicate_copies_;
      return;
    }
    guarded(topic, callback_exceptions_, [&] { inner(sample, info); });
  };
}

}  // namespace actformer::pubsub
