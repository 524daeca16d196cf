#include "recording/run/frame_writer.h"

#include <algorithm>
#include <future>

#include <spdlog/spdlog.h>

#include "common/core/idle_thread.h"

namespace actformer::recording {
namespace {

std::vector<ChannelSink*> borrowed(const std::vector<std::shared_ptr<ChannelSink>>& sinks) {
  std::vector<ChannelSink*> out;
  for (const auto& sink : sinks) out.push_back(sink.get());
  return out;
}

}  // namespace

FrameWriter::FrameWriter(std::vector<std::shared_ptr<ChannelSink>> sinks, FrameWriterOptions options)
    : sinks_(std::move(sinks)), channels_(borrowed(sinks_)), options_(options) {
  if (options_.background) {
    worker_ = std::make_unique<Worker>();
    if (options_.background_idle) {
      worker_->post([this] {
        idle_ = run_this_thread_when_idle();
        if (!idle_) spdlog::debug("recording: the writer's thread keeps its priority");
      });
    }
  }
}

FrameWriter::~FrameWriter() { flush(); }

RecordingCounters FrameWriter::counters() const {
  return {frames_, messages_, write_errors_ + image_errors_, dropped_, images_unwatched_, raised_, held_until_done_, written_before_done_};
}

void FrameWriter::keep_up() {
  if (!options_.background_idle) return;
  const std::size_t waiting = pending_.load();
  if (idle_ && waiting >= options_.catch_up_at) {
    if (run_this_thread_normally()) {
      idle_ = false;
      ++raised_;
    }
  } else if (!idle_ && waiting <= 1) {
    idle_ = run_this_thread_when_idle();
  }
}

void FrameWriter::flush() {
  if (!worker_) return;
  {
    std::lock_guard lock(hold_mutex_);
    if (held_) enqueue(std::move(held_));
  }
  std::promise<void> drained;
  std::future<void> done = drained.get_future();
  worker_->post([&drained] { drained.set_value(); });
  done.wait();
}

void FrameWriter::submit(std::shared_ptr<const RecordedFrame> frame) {
  if (!worker_) return write(*frame);
  if (!options_.hold_until_done) return enqueue(std::move(frame));
  // Under the lock, so that frames reach the writer in the order they came.
  std::lock_guard lock(hold_mutex_);
  if (!saw_done_ || frame->frame_id <= last_done_) return enqueue(std::move(frame));
  if (held_) {
    ++written_before_done_;
    enqueue(std::move(held_));
  }
  held_ = std::move(frame);
}

void FrameWriter::frame_done(uint64_t frame_id) {
  if (!worker_ || !options_.hold_until_done) return;
  std::lock_guard lock(hold_mutex_);
  saw_done_ = true;
  last_done_ = std::max(last_done_, frame_id);
  if (held_ && held_->frame_id <= last_done_) {
    ++held_until_done_;
    enqueue(std::move(held_));
  }
}

void FrameWriter::enqueue(std::shared_ptr<const RecordedFrame> frame) {
  if (pending_.load() >= options_.max_pending) {
    ++dropped_;
    return;
  }
  ++pending_;
  worker_->post([this, frame = std::move(frame)] {
    keep_up();
    write(*frame);
    --pending_;
  });
}

void FrameWriter::publish(const std::string& topic, const google::protobuf::Message& message, uint64_t stamp_ns) {
  const Status published = channels_.publish(topic, message, stamp_ns);
  if (!published.is_ok() && !failure_logged_) {
    failure_logged_ = true;
    spdlog::warn("recording: {}: {}", topic, published.message());
  }
}

bool FrameWriter::publish_image(const RecordedItem& item, uint64_t stamp_ns) {
  if (!channels_.wanted(item.topic)) {
    ++images_unwatched_;
    return true;
  }
  auto image = jpeg_image(item.image, options_.images, item.image_frame, stamp_ns);
  if (image.is_ok()) publish(item.topic, *image, stamp_ns);
  return image.is_ok();
}

void FrameWriter::write(const RecordedFrame& frame) {
  for (const RecordedItem& item : frame.items) {
    if (item.message) {
      publish(item.topic, *item.message, frame.stamp_ns);
      continue;
    }
    if (!publish_image(item, frame.stamp_ns)) ++image_errors_;
  }
  messages_ = channels_.counters().messages;
  write_errors_ = channels_.counters().write_errors;
  ++frames_;
}

}  // namespace actformer::recording
