#include "recording/foxglove_ws/client_session.h"

#include <limits>
#include <utility>

namespace actformer::recording {
namespace {

using ws_protocol::RequestError;
using ws_protocol::StatusLevel;

// "<what>: <n> of <m> refused (first: <first>)", or nothing when none was.
std::optional<RequestError> summary(const char* what, StatusLevel level, std::size_t refused, std::size_t total,
                                    const std::string& first) {
  if (refused == 0) return std::nullopt;
  return RequestError{level, std::string(what) + ": " + std::to_string(refused) + " of " + std::to_string(total) +
                                 " refused (first: " + first + ")"};
}

}  // namespace

ClientSession::ClientSession(uint64_t id, std::string remote, std::size_t queue_messages)
    : id_(id), remote_(std::move(remote)), queue_(queue_messages) {}

std::optional<RequestError> ClientSession::subscribe(const ws_protocol::SubscribeRequest& request,
                                                     const std::function<bool(uint32_t)>& channel_exists) {
  std::size_t refused = 0;
  std::string first;
  StatusLevel level = StatusLevel::kWarning;
  auto refuse = [&](StatusLevel l, std::string why) {
    if (refused++ == 0) first = std::move(why);
    if (l == StatusLevel::kError) level = l;
  };
  for (const auto& [subscription_id, channel_id] : request.subscriptions) {
    std::string sub = "subscription " + std::to_string(subscription_id);
    if (channel_of_.size() >= kMaxSubscriptions) {
      refuse(StatusLevel::kError, sub + ": over " + std::to_string(kMaxSubscriptions) + " subscriptions");
    } else if (channel_id > std::numeric_limits<uint16_t>::max() || !channel_exists(channel_id)) {
      refuse(StatusLevel::kWarning, sub + ": unknown channel " + std::to_string(channel_id));
    } else if (channel_of_.count(subscription_id) != 0) {
      refuse(StatusLevel::kError, sub + ": id already in use");
    } else if (subscription_of_.count(static_cast<uint16_t>(channel_id)) != 0) {
      refuse(StatusLevel::kError, sub + ": channel " + std::to_string(channel_id) + " already subscribed");
    } else {
      channel_of_[subscription_id] = static_cast<uint16_t>(channel_id);
      subscription_of_[static_cast<uint16_t>(channel_id)] = subscription_id;
    }
  }
  return summary("subscribe", level, refused, request.subscriptions.size(), first);
}

std::optional<RequestError> ClientSession::unsubscribe(const ws_protocol::UnsubscribeRequest& request) {
  std::size_t refused = 0;
  std::string first;
  for (uint32_t subscription_id : request.subscription_ids) {
    auto it = channel_of_.find(subscription_id);
    if (it == channel_of_.end()) {
      if (refused++ == 0) first = "unknown subscription " + std::to_string(subscription_id);
      continue;
    }
    subscription_of_.erase(it->second);
    channel_of_.erase(it);
    queue_.erase_if([subscription_id](const Frame& f) { return f.subscription_id == subscription_id; });
  }
  return summary("unsubscribe", StatusLevel::kWarning, refused, request.subscription_ids.size(), first);
}

bool ClientSession::enqueue(uint16_t channel_id, uint64_t log_time_ns, std::string_view payload) {
  auto it = subscription_of_.find(channel_id);
  if (it == subscription_of_.end()) return false;
  Frame frame{it->second, ws_protocol::message_data_frame(it->second, log_time_ns, payload)};
  if (queue_.push(std::move(frame))) ++dropped_;
  return true;
}

std::optional<std::string> ClientSession::take_frame() {
  std::optional<Frame> frame = queue_.pop();
  if (!frame) return std::nullopt;
  ++sent_;
  return std::move(frame->bytes);
}

}  // namespace actformer::recording
