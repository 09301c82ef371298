#pragma once
// LatencyHistogram: a log-linear histogram of non-negative int64 nanosecond values with
// fixed memory (after HdrHistogram): values below 2^kSubBits are counted exactly; above,
// each power of two [2^e, 2^(e+1)) is split into 2^(kSubBits-1) equal buckets, so a bucket
// is never wider than 1/2^(kSubBits-1) = 1/64 of its lower bound. percentile() reports the
// highest value of the bucket it lands in (capped at max()): never below the exact
// percentile, at most 1/64 above it.
//
// Thread-safety: one writer thread calls record(); any thread may read concurrently
// (counters are relaxed atomics: a reading during writes is a consistent-enough snapshot,
// exact once the writer is quiet). merge/reset: no concurrent record() on the target.
// Memory: kBuckets counters, about 29 KiB, held inline (no allocation at all).
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace adit {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 7;
  static constexpr int64_t kSubCount = int64_t{1} << kSubBits;   // 128 exact values
  static constexpr int64_t kHalfCount = kSubCount / 2;          // buckets per power of two
  // Exact values 0..127, then powers 2^7 .. 2^62 (56 of them) at 64 buckets each.
  static constexpr std::size_t kBuckets = static_cast<std::size_t>(kSubCount + 56 * kHalfCount);

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  // Records one value (ns). Negative values are recorded as 0 and counted in clamped().
  // Wait-free, noexcept, no allocation.
  void record(int64_t value_ns) noexcept;

  uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
  uint64_t clamped() const noexcept { return clamped_.load(std::memory_order_relaxed); }
  int64_t max() const noexcept { return max_.load(std::memory_order_relaxed); }  // 0 if empty
  int64_t min() const noexcept;                                                // 0 if empty
  double mean() const noexcept;                                                // 0 if empty
  // The value at percentile p in [0, 100] (p < 0 reads as 0, p > 100 as 100); 0 if empty.
  // Smallest bucket whose cumulative count reaches ceil(p/100 * count), reported as the
  // bucket's highest value capped at max(); p = 100 gives max() exactly.
  int64_t percentile(double p) const noexcept;

  // Adds other's counts to this one (for window statistics).
  void merge(const LatencyHistogram& other) noexcept;
  void reset() noexcept;

  // Bucket mapping, exposed for tests.
  static std::size_t bucket_of(int64_t value_ns) noexcept;
  static int64_t bucket_lowest(std::size_t bucket) noexcept;
  static int64_t bucket_highest(std::size_t bucket) noexcept;

 private:
  std::atomic<uint64_t> counts_[kBuckets] = {};
  std::atomic<uint64_t> count_{0};
  std::atomic<uint64_t> clamped_{0};
  std::atomic<int64_t> max_{0};
  std::atomic<int64_t> min_{INT64_MAX};
  std::atomic<int64_t> sum_{0};  // saturating is not needed: 2^63 ns is 292 years
};

}  // namespace adit
