#pragma once
// PipelineCounters: totals since start that the executor owns and increments, and that the
// telemetry thread (or any monitor) reads. One cache line per counter, so the threads that
// write different counters never share a line. All relaxed: they are statistics, not
// synchronisation. push_or_count_lost() is the one way RT threads hand an event over.
#include <atomic>
#include <cstdint>

#include "memory/cache_line.h"
#include "memory/spsc_queue.h"

namespace adit {

struct PipelineCounters {
  alignas(kCacheLine) std::atomic<uint64_t> frames{0};       // frames released (incl. dropped)
  alignas(kCacheLine) std::atomic<uint64_t> completed{0};    // plans produced before the deadline
  alignas(kCacheLine) std::atomic<uint64_t> misses{0};       // frames that missed the deadline
  alignas(kCacheLine) std::atomic<uint64_t> drops{0};        // frames dropped at release
  alignas(kCacheLine) std::atomic<uint64_t> bad{0};          // frames with bad input data
  alignas(kCacheLine) std::atomic<uint64_t> events_lost{0};  // telemetry events not queued

  static uint64_t get(const std::atomic<uint64_t>& c) noexcept {
    return c.load(std::memory_order_relaxed);
  }
  static void add(std::atomic<uint64_t>& c, uint64_t n = 1) noexcept {
    c.fetch_add(n, std::memory_order_relaxed);
  }
};

// Producer side (an RT thread): never blocks, never allocates. A full queue loses the
// event and counts it in counters.events_lost; returns whether the event was queued.
template <class T>
inline bool push_or_count_lost(SpscQueue<T>& queue, const T& event,
                               PipelineCounters& counters) noexcept {
  if (queue.try_push(event)) return true;
  PipelineCounters::add(counters.events_lost);
  return false;
}

}  // namespace adit
