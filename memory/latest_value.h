#pragma once
// LatestValue<T>: a lock-free, allocation-free latest-value buffer (a triple buffer) from
// one writer thread to one reader thread. The writer fills back() in place and publish()es
// it; the reader calls take() and reads front(), always the newest value published before
// that take(). Values the reader never took are overwritten, never queued: this is for
// state where only the newest counts (a pose, a scan, the explorer's next goal), not for
// events. Neither side ever waits for the other.
//
// Three buffers of T, constructed once (for a T that owns storage, give the constructor a
// prototype to copy: all allocation happens there). The writer owns one buffer, the
// reader one, and the third sits in `middle_` with a flag saying whether it holds a value
// the reader has not taken. After publish() the writer's new back() holds an old value:
// write every field it needs before the next publish().
//
// Thread-safety: back()/publish() from one writer thread, take()/front() from one reader
// thread (each may be a different thread over the buffer's life if the hand-over is
// synchronised). Memory order: publish's release pairs with take's acquire, so every
// write to back() before publish() is visible in front() after the take() that got it.
#include <atomic>
#include <cstdint>
#include <utility>

#include "memory/cache_line.h"

namespace adit {

template <class T>
class LatestValue {
 public:
  LatestValue() = default;
  // Every buffer a copy of `prototype` (start-up only: a T owning storage allocates here).
  explicit LatestValue(const T& prototype) : buffers_{prototype, prototype, prototype} {}
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  // Writer: the buffer to fill next.
  T& back() noexcept { return buffers_[back_]; }
  // Writer: makes back() the newest value and takes another buffer as back().
  void publish() noexcept {
    const uint8_t old = middle_.exchange(static_cast<uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<uint8_t>(old & kIndexMask);
    published_.store(published_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  // Reader: takes the newest published value if there is one it has not taken yet (true),
  // else keeps front() as it was (false).
  bool take() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = static_cast<uint8_t>(old & kIndexMask);
    has_value_ = true;
    return true;
  }
  // Reader: the value taken last (default or prototype before the first take()).
  const T& front() const noexcept { return buffers_[front_]; }
  T& front() noexcept { return buffers_[front_]; }
  // Reader: whether any take() has succeeded.
  bool has_value() const noexcept { return has_value_; }

  // Any thread: publish() calls so far (relaxed; a statistic).
  uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr uint8_t kFresh = 4;
  static constexpr uint8_t kIndexMask = 3;
  T buffers_[3]{};
  uint8_t back_ = 0;   // writer only
  alignas(kCacheLine) uint8_t front_ = 1;  // reader only
  bool has_value_ = false;                 // reader only
  alignas(kCacheLine) std::atomic<uint8_t> middle_{2};
  alignas(kCacheLine) std::atomic<uint64_t> published_{0};  // writer writes, anyone reads
};

}  // namespace adit
