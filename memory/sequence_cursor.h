#pragma once
// SequenceCursor: a monotonically increasing published count (how many sequence numbers a
// producer has finished), on its own cache line, that consumers wait on without burning a
// core: a short bounded spin, then a futex wait on a 32-bit epoch word beside the count.
//
// Memory order: publish() is a release of everything the producer wrote before it (the
// count's store, and the epoch bump after it); a wait that returns true is an acquire of
// it. The waiter/publisher handshake on `waiters_` and `epoch_` is seq_cst so that a
// publish can never slip between a waiter's last check and its futex sleep: a waiter that
// read the epoch before the bump is seen by the publisher's load of `waiters_` (and its
// futex compares that old epoch, so a bump before the sleep makes it return); one that read
// it after the bump sees the count, which the bump releases. So the count itself needs only
// a release store, not a full fence on every publish.
//
// Thread-safety: one publisher thread per cursor (publish/close); any number of waiters.
// Linux only (futex(2)); C++17, so no std::atomic::wait.
#include <atomic>
#include <cstdint>

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "memory/cache_line.h"
#include "memory/cpu_relax.h"

namespace adit {

namespace detail {
// FUTEX_WAIT_PRIVATE: sleeps while *word == expected. Returns on wake, on a changed value
// (EAGAIN), or on a signal (EINTR); callers re-check their condition either way.
inline void futex_wait(std::atomic<uint32_t>& word, uint32_t expected) noexcept {
  static_assert(sizeof(std::atomic<uint32_t>) == sizeof(uint32_t), "futex word layout");
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(&word), FUTEX_WAIT_PRIVATE, expected, nullptr,
          nullptr, 0);
}
// FUTEX_WAKE_PRIVATE: wakes every thread sleeping on `word`.
inline void futex_wake_all(std::atomic<uint32_t>& word) noexcept {
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT32_MAX, nullptr,
          nullptr, 0);
}
}  // namespace detail

class alignas(kCacheLine) SequenceCursor {
 public:
  // Spin iterations (each one load + pause) before sleeping: a few microseconds at most,
  // enough to catch a hand-off already in progress. Kept short because pipeline stages
  // share one core, where spinning only delays the thread being waited for.
  static constexpr int kSpinIterations = 64;

  // Number of sequences published: sequences 0 .. value()-1 are done. Acquire.
  uint64_t value() const noexcept { return count_.load(std::memory_order_acquire); }
  // True once the producer has published its last sequence and left (see close()).
  bool closed() const noexcept { return closed_.load(std::memory_order_acquire); }

  // Producer: marks sequences < count as done and wakes waiters. count must not decrease.
  // No syscall unless a waiter is asleep.
  void publish(uint64_t count) noexcept {
    count_.store(count, std::memory_order_release);
    notify();
  }
  // Producer: no more publishes will come (the producer stopped). Wakes every waiter.
  void close() noexcept {
    closed_.store(true, std::memory_order_seq_cst);
    notify();
  }
  // Wakes every waiter without publishing, e.g. after an external stop flag was set.
  void notify() noexcept {
    epoch_.fetch_add(1, std::memory_order_seq_cst);
    if (waiters_.load(std::memory_order_seq_cst) != 0) detail::futex_wake_all(epoch_);
  }

  // Waits until value() > seq (returns true), or until the cursor is closed with
  // value() <= seq or `stop` (if given) is set (returns false). Never times out.
  bool wait_greater(uint64_t seq, const std::atomic<bool>* stop = nullptr) noexcept {
    for (int i = 0; i < kSpinIterations; ++i) {
      if (count_.load(std::memory_order_acquire) > seq) return true;
      cpu_relax();
    }
    for (;;) {
      waiters_.fetch_add(1, std::memory_order_seq_cst);
      const uint32_t epoch = epoch_.load(std::memory_order_seq_cst);
      const int state = check(seq, stop);
      if (state == 0) detail::futex_wait(epoch_, epoch);
      waiters_.fetch_sub(1, std::memory_order_seq_cst);
      if (state != 0) return state > 0;
      // Woken: nearly always by the publish waited for, so look before registering again.
      if (count_.load(std::memory_order_acquire) > seq) return true;
    }
  }

 private:
  // +1: ready, -1: give up (closed and drained, or stopped), 0: keep waiting.
  int check(uint64_t seq, const std::atomic<bool>* stop) const noexcept {
    if (count_.load(std::memory_order_seq_cst) > seq) return 1;
    if (closed_.load(std::memory_order_seq_cst)) {
      // close() comes after the last publish, so a re-read sees the final count.
      return count_.load(std::memory_order_seq_cst) > seq ? 1 : -1;
    }
    if (stop != nullptr && stop->load(std::memory_order_seq_cst)) return -1;
    return 0;
  }
  std::atomic<uint64_t> count_{0};
  std::atomic<uint32_t> epoch_{0};    // futex word: bumped on every publish/close/notify
  std::atomic<uint32_t> waiters_{0};  // threads inside the sleeping part of wait_greater
  std::atomic<bool> closed_{false};
};

}  // namespace adit
