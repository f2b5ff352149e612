// A bounded single-producer single-consumer queue: a device's reader thread pushes, the task's
// evaluate() pops, and neither blocks nor allocates after construction. When the consumer falls
// behind (a task in STANDBY), new items are dropped and counted rather than waited for.
#ifndef LIVE_CAPTURE_EVENT_QUEUE_HPP
#define LIVE_CAPTURE_EVENT_QUEUE_HPP

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace live::capture {

template <class T>
class EventQueue {
 public:
  // Holds up to `capacity` items (at least 1).
  explicit EventQueue(size_t capacity) : slots_(capacity + 1) {}

  // Producer side. Returns false, and counts the item as dropped, when the queue is full.
  bool push(const T& item) {
    const size_t tail = tail_.load(std::memory_order_relaxed);
    const size_t next = (tail + 1) % slots_.size();
    if (next == head_.load(std::memory_order_acquire)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[tail] = item;
    tail_.store(next, std::memory_order_release);
    return true;
  }

  // Consumer side. Returns false when the queue is empty.
  bool pop(T& item) {
    const size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    item = slots_[head];
    head_.store((head + 1) % slots_.size(), std::memory_order_release);
    return true;
  }

  size_t capacity() const { return slots_.size() - 1; }
  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<T> slots_;  // one slot stays free, to tell full from empty
  std::atomic<size_t> head_{0};
  std::atomic<size_t> tail_{0};
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace live::capture

#endif  // LIVE_CAPTURE_EVENT_QUEUE_HPP
