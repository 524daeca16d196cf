#pragma once
// What FoxgloveServer knows of one connected client, apart from its
// socket: its subscriptions, its queue of Message Data frames waiting to
// be sent (drop-oldest, at most queue_messages) and its counters. Not
// thread-safe: the server guards every session with its own mutex.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "recording/foxglove_ws/drop_oldest_queue.h"
#include "recording/foxglove_ws/foxglove_protocol.h"

namespace actformer::recording {

class ClientSession {
 public:
  // At most this many subscriptions at once; more are refused.
  static constexpr std::size_t kMaxSubscriptions = 4096;

  ClientSession(uint64_t id, std::string remote, std::size_t queue_messages);

  // Takes every entry it can: refused are entries over the cap, on a
  // channel for which `channel_exists` is false, reusing an active
  // subscription id or subscribing a channel twice. Returns the error to
  // report when any entry was refused.
  std::optional<ws_protocol::RequestError> subscribe(const ws_protocol::SubscribeRequest& request,
                                                  const std::function<bool(uint32_t)>& channel_exists);
  // Ends the subscriptions and forgets their frames still queued; unknown
  // ids are reported as a warning.
  std::optional<ws_protocol::RequestError> unsubscribe(const ws_protocol::UnsubscribeRequest& request);

  // Queues a Message Data frame when this client subscribes to the
  // channel (dropping the oldest frame when the queue is full). False when
  // it does not subscribe.
  bool enqueue(uint16_t channel_id, uint64_t log_time_ns, std::string_view payload);
  // The oldest queued frame, counted as sent; nothing when none waits.
  std::optional<std::string> take_frame();
  void count_protocol_error() { ++protocol_errors_; }

  uint64_t id() const { return id_; }
  const std::string& remote() const { return remote_; }
  std::size_t subscriptions() const { return channel_of_.size(); }
  bool subscribes(uint16_t channel_id) const { return subscription_of_.count(channel_id) > 0; }
  std::size_t queued() const { return queue_.size(); }
  uint64_t sent() const { return sent_; }
  uint64_t dropped() const { return dropped_; }
  uint64_t protocol_errors() const { return protocol_errors_; }

 private:
  struct Frame {
    uint32_t subscription_id;
    std::string bytes;
  };

  uint64_t id_;
  std::string remote_;
  std::map<uint32_t, uint16_t> channel_of_;       // subscription id -> channel id
  std::map<uint16_t, uint32_t> subscription_of_;  // channel id -> subscription id
  DropOldestQueue<Frame> queue_;
  uint64_t sent_ = 0;
  uint64_t dropped_ = 0;
  uint64_t protocol_errors_ = 0;
};

}  // namespace actformer::recording
