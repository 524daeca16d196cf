#include "agent/request_queue.h"

namespace actformer::agent {

RequestQueue::Clock::time_point RequestQueue::deadline_of(const msg::QueryRequest& request, Clock::time_point arrival) {
  if (request.answer_within_ms() == 0) return Clock::time_point::max();
  return arrival + std::chrono::milliseconds(request.answer_within_ms());
}

std::optional<RequestQueue::Item> RequestQueue::push(msg::QueryRequest request, Stopwatch received, Clock::time_point arrival,
                                                     int64_t received_stamp_ns) {
  std::lock_guard lock(mutex_);
  Item item{std::move(request), received, Clock::time_point::max(), next_order_++, received_stamp_ns};
  item.deadline = deadline_of(item.request, arrival);
  items_.insert(std::move(item));
  std::optional<Item> dropped;
  if (items_.size() > capacity_) {
    auto last = std::prev(items_.end());
    dropped = std::move(items_.extract(last).value());
  }
  wake_.notify_one();
  return dropped;
}

std::optional<RequestQueue::Item> RequestQueue::pop() {
  std::unique_lock lock(mutex_);
  wake_.wait(lock, [this] { return stopped_ || !items_.empty(); });
  if (stopped_) return std::nullopt;
  return std::move(items_.extract(items_.begin()).value());
}

void RequestQueue::stop() {
  std::lock_guard lock(mutex_);
  stopped_ = true;
  wake_.notify_all();
}

std::size_t RequestQueue::size() const {
  std::lock_guard lock(mutex_);
  return items_.size();
}

}  // namespace actformer::agent
