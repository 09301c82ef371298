#include "runtime/latency_histogram.h"

#include <cmath>

namespace adit {
namespace {
// Single-writer increment: a load and a store, no read-modify-write needed.
template <class T>
void bump(std::atomic<T>& a, T by) noexcept {
  a.store(a.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}
int msb(uint64_t v) noexcept { return 63 - __builtin_clzll(v); }
}  // namespace

std::size_t LatencyHistogram::bucket_of(int64_t value_ns) noexcept {
  if (value_ns < kSubCount) return static_cast<std::size_t>(value_ns < 0 ? 0 : value_ns);
  const auto v = static_cast<uint64_t>(value_ns);
  const int shift = msb(v) - (kSubBits - 1);  // >= 1: v >> shift is in [64, 128)
  const auto sub = static_cast<std::size_t>(v >> shift) - static_cast<std::size_t>(kHalfCount);
  return static_cast<std::size_t>(kSubCount) +
         static_cast<std::size_t>(shift - 1) * static_cast<std::size_t>(kHalfCount) + sub;
}

int64_t LatencyHistogram::bucket_lowest(std::size_t bucket) noexcept {
  if (bucket < static_cast<std::size_t>(kSubCount)) return static_cast<int64_t>(bucket);
  const std::size_t rel = bucket - static_cast<std::size_t>(kSubCount);
  const int shift = static_cast<int>(rel / static_cast<std::size_t>(kHalfCount)) + 1;
  const auto sub = static_cast<int64_t>(rel % static_cast<std::size_t>(kHalfCount)) + kHalfCount;
  return sub << shift;
}

int64_t LatencyHistogram::bucket_highest(std::size_t bucket) noexcept {
  if (bucket < static_cast<std::size_t>(kSubCount)) return static_cast<int64_t>(bucket);
  const std::size_t rel = bucket - static_cast<std::size_t>(kSubCount);
  const int shift = static_cast<int>(rel / static_cast<std::size_t>(kHalfCount)) + 1;
  return bucket_lowest(bucket) + ((int64_t{1} << shift) - 1);
}

void LatencyHistogram::record(int64_t value_ns) noexcept {
  if (value_ns < 0) {
    bump<uint64_t>(clamped_, 1);
    value_ns = 0;
  }
  bump<uint64_t>(counts_[bucket_of(value_ns)], 1);
  bump<uint64_t>(count_, 1);
  bump<int64_t>(sum_, value_ns);
  if (value_ns > max_.load(std::memory_order_relaxed)) max_.store(value_ns, std::memory_order_relaxed);
  if (value_ns < min_.load(std::memory_order_relaxed)) min_.store(value_ns, std::memory_order_relaxed);
}

int64_t LatencyHistogram::min() const noexcept {
  return count() == 0 ? 0 : min_.load(std::memory_order_relaxed);
}

double LatencyHistogram::mean() const noexcept {
  const uint64_t n = count();
  return n == 0 ? 0.0
                : static_cast<double>(sum_.load(std::memory_order_relaxed)) / static_cast<double>(n);
}

int64_t LatencyHistogram::percentile(double p) const noexcept {
  const uint64_t n = count();
  if (n == 0) return 0;
  if (!(p > 0.0)) p = 0.0;  // also NaN
  if (p >= 100.0) return max();
  auto rank = static_cast<uint64_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  if (rank < 1) rank = 1;
  if (rank > n) rank = n;
  uint64_t seen = 0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += counts_[b].load(std::memory_order_relaxed);
    if (seen >= rank) {
      const int64_t high = bucket_highest(b);
      const int64_t top = max();
      return high < top ? high : top;
    }
  }
  return max();
}

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
  for (std::size_t b = 0; b < kBuckets; ++b) {
    bump<uint64_t>(counts_[b], other.counts_[b].load(std::memory_order_relaxed));
  }
  bump<uint64_t>(count_, other.count());
  bump<uint64_t>(clamped_, other.clamped());
  bump<int64_t>(sum_, other.sum_.load(std::memory_order_relaxed));
  if (other.count() != 0) {
    if (other.max() > max()) max_.store(other.max(), std::memory_order_relaxed);
    const int64_t omin = other.min_.load(std::memory_order_relaxed);
    if (omin < min_.load(std::memory_order_relaxed)) min_.store(omin, std::memory_order_relaxed);
  }
}

void LatencyHistogram::reset() noexcept {
  for (auto& c : counts_) c.store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  clamped_.store(0, std::memory_order_relaxed);
  sum_.store(0, std::memory_order_relaxed);
  max_.store(0, std::memory_order_relaxed);
  min_.store(INT64_MAX, std::memory_order_relaxed);
}

}  // namespace adit
