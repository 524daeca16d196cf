#pragma once
// The requests an agent has yet to serve, from any number of egos, earliest
// deadline first. A request's deadline is its arrival plus the
// `answer_within_ms` its ego wrote (docs/WIRE.md); 0 means none, served
// after every request that has one. Ties go in arrival order. The agent
// drops a request it takes past its deadline (AgentNode), so it never
// spends its time on an answer nobody is waiting for. Bounded: at `capacity`, a push drops the request with the
// latest deadline (possibly the new one). Thread-safe.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <set>

#include "actformer/msg/query.h"
#include "common/core/stopwatch.h"

namespace actformer::agent {

class RequestQueue {
 public:
  using Clock = std::chrono::steady_clock;
  struct Item {
    msg::QueryRequest request;
    Stopwatch received;  // since arrival
    Clock::time_point deadline = Clock::time_point::max();
    uint64_t order = 0;  // arrival order
    int64_t received_stamp_ns = 0;  // the agent's clock at arrival (the clock exchange's t1)
  };
  // The deadline of a request that arrived at `arrival`.
  static Clock::time_point deadline_of(const msg::QueryRequest& request, Clock::time_point arrival);

  explicit RequestQueue(std::size_t capacity = 256) : capacity_(capacity == 0 ? 1 : capacity) {}

  // Queues the request; the one dropped to make room, if any.
  std::optional<Item> push(msg::QueryRequest request, Stopwatch received, Clock::time_point arrival = Clock::now(),
                           int64_t received_stamp_ns = 0);
  // The next request (earliest deadline), waiting for one; nullopt once stopped.
  std::optional<Item> pop();
  void stop();
  std::size_t size() const;

 private:
  struct EarlierFirst {
    bool operator()(const Item& a, const Item& b) const { return a.deadline != b.deadline ? a.deadline < b.deadline : a.order < b.order; }
  };
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::multiset<Item, EarlierFirst> items_;
  uint64_t next_order_ = 0;
  bool stopped_ = false;
};

}  // namespace actformer::agent
