#pragma once
// One background thread running posted tasks in order. With keep_latest,
// a post replaces any task still waiting, so a slow consumer skips to the
// newest input instead of falling behind. The destructor finishes the
// running task, drops the waiting ones and joins.

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace actformer {

class Worker {
 public:
  explicit Worker(bool keep_latest = false) : keep_latest_(keep_latest), thread_([this] { loop(); }) {}
  ~Worker() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
      tasks_.clear();
    }
    cv_.notify_all();
    thread_.join();
  }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Returns the number of tasks this post displaced (keep_latest only).
  std::size_t post(std::function<void()> task) {
    std::size_t dropped = 0;
    {
      std::lock_guard lock(mutex_);
      if (keep_latest_) {
        dropped = tasks_.size();
        tasks_.clear();
      }
      tasks_.push_back(std::move(task));
    }
    cv_.notify_one();
    return dropped;
  }

 private:
  void loop() {
    while (true) {
      std::function<void()> task;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
        if (stopping_) return;
        task = std::move(tasks_.front());
        tasks_.pop_front();
      }
      task();
    }
  }

  bool keep_latest_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace actformer
