#pragma once
// SpscQueue<T>: bounded single-producer single-consumer lock-free ring (after rigtorp
// SPSCQueue and iceoryx spsc_fifo). Capacity fixed at construction (the only allocation);
// try_push/try_pop never block, never allocate and are wait-free.
// Thread-safety: exactly one producer thread calls try_push, exactly one consumer thread
// calls try_pop/size_approx; any thread may read capacity().
// T must be trivially copyable (events, not owners), so a slot is plain storage.
#include <atomic>
#include <cstddef>
#include <memory>
#include <type_traits>

#include "memory/cache_line.h"

namespace adit {

template <class T>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "SpscQueue holds trivially copyable values");

 public:
  // capacity >= 1 elements; one extra slot separates full from empty.
  explicit SpscQueue(std::size_t capacity)
      : slots_(capacity + 1), buffer_(new T[capacity + 1]()) {}

  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  // Producer. Returns false (and drops nothing already queued) when the queue is full.
  bool try_push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = head + 1 == slots_ ? 0 : head + 1;
    if (next == tail_cached_) {
      tail_cached_ = tail_.load(std::memory_order_acquire);
      if (next == tail_cached_) return false;
    }
    buffer_[head] = value;
    head_.store(next, std::memory_order_release);
    return true;
  }

  // Consumer. Returns false when the queue is empty.
  bool try_pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cached_) {
      head_cached_ = head_.load(std::memory_order_acquire);
      if (tail == head_cached_) return false;
    }
    out = buffer_[tail];
    tail_.store(tail + 1 == slots_ ? 0 : tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer: the oldest element, left in the queue (nullptr when empty); valid until the
  // consumer's next pop()/try_pop(). For a consumer that takes only what it can use now.
  const T* front() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cached_) {
      head_cached_ = head_.load(std::memory_order_acquire);
      if (tail == head_cached_) return nullptr;
    }
    return &buffer_[tail];
  }
  // Consumer: drops the oldest element (after front() returned it).
  void pop() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (front() == nullptr) return;
    tail_.store(tail + 1 == slots_ ? 0 : tail + 1, std::memory_order_release);
  }

  // Consumer (or a monitor): elements queued, exact only when the producer is idle.
  std::size_t size_approx() const noexcept {
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    return head >= tail ? head - tail : slots_ - tail + head;
  }
  std::size_t capacity() const noexcept { return slots_ - 1; }

 private:
  const std::size_t slots_;
  std::unique_ptr<T[]> buffer_;
  alignas(kCacheLine) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t tail_cached_ = 0;                           // producer's view of tail_
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t head_cached_ = 0;                           // consumer's view of head_
  char pad_[kCacheLine - sizeof(std::size_t)]{};
};

}  // namespace adit
