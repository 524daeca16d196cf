#pragma once
// Samples a test's bus callbacks hand to the test thread, by key; the test
// waits for one key or for any sample, with a timeout.

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>

namespace actformer::testing {

template <class T>
class Inbox {
 public:
  void put(uint64_t key, const T& value) {
    std::lock_guard lock(mutex_);
    items_[key] = value;
    cv_.notify_all();
  }
  std::optional<T> wait_any(std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return !items_.empty(); })) return std::nullopt;
    return items_.rbegin()->second;
  }
  std::optional<T> wait_for(uint64_t key, std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return items_.count(key) > 0; })) return std::nullopt;
    return items_.at(key);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<uint64_t, T> items_;
};

}  // namespace actformer::testing
