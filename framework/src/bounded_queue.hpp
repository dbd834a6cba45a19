#pragma once
// The queue between two stage threads. Lossless mode blocks the producer when full (offline
// sources: deterministic, nothing lost); keep-latest mode replaces the oldest item and counts
// the drop (live sources: downstream always gets the newest frame).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace yolotag::detail {

template <class T>
class BoundedQueue {
 public:
  BoundedQueue(std::size_t capacity, bool keep_latest)
      : capacity_(capacity == 0 ? 1 : capacity), keep_latest_(keep_latest) {}

  // False when the queue was closed (the consumer gave up): the producer should stop.
  bool push(T item) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (keep_latest_) {
      if (closed_) return false;
      while (items_.size() >= capacity_) {
        items_.pop_front();
        ++dropped_;
      }
    } else {
      not_full_.wait(lock, [&] { return items_.size() < capacity_ || closed_; });
      if (closed_) return false;
    }
    items_.push_back(std::move(item));
    lock.unlock();
    not_empty_.notify_one();
    return true;
  }

  // The next item; nullopt once the queue is closed and empty.
  std::optional<T> pop() {
    std::unique_lock<std::mutex> lock(mutex_);
    not_empty_.wait(lock, [&] { return !items_.empty() || closed_; });
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    lock.unlock();
    not_full_.notify_one();
    return item;
  }

  // End of stream (from the producer) or abandonment (from the consumer). Items already in
  // the queue can still be popped.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    not_empty_.notify_all();
    not_full_.notify_all();
  }

  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  const std::size_t capacity_;
  const bool keep_latest_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<T> items_;
  bool closed_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace yolotag::detail
