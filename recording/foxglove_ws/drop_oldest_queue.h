#pragma once
// A FIFO of at most `capacity` items that never refuses a push: when full,
// the oldest item is dropped to make room, and the push says so. Not
// thread-safe: its owner guards it.

#include <cstddef>
#include <deque>
#include <optional>
#include <utility>

namespace actformer::recording {

template <class T>
class DropOldestQueue {
 public:
  explicit DropOldestQueue(std::size_t capacity) : capacity_(capacity) {}

  // Appends `item`; true when the oldest item had to go to make room.
  // A queue of capacity 0 keeps nothing: every push is a drop.
  bool push(T item) {
    if (capacity_ == 0) return true;
    bool dropped = false;
    if (items_.size() >= capacity_) {
      items_.pop_front();
      dropped = true;
    }
    items_.push_back(std::move(item));
    return dropped;
  }

  // The oldest item, or nothing when empty.
  std::optional<T> pop() {
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

  // Removes every item for which `pred` holds; returns how many.
  template <class Pred>
  std::size_t erase_if(Pred pred) {
    std::size_t before = items_.size();
    for (auto it = items_.begin(); it != items_.end();) {
      it = pred(*it) ? items_.erase(it) : it + 1;
    }
    return before - items_.size();
  }

  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::deque<T> items_;
};

}  // namespace actformer::recording
