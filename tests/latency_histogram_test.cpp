// LatencyHistogram against exact percentiles of sorted samples (the oracle shares no code).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "runtime/latency_histogram.h"

namespace adit {
namespace {

// Exact percentile with the same rank rule: the ceil(p/100 * n)-th smallest (1-based).
int64_t exact_percentile(std::vector<int64_t> v, double p) {
  std::sort(v.begin(), v.end());
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  rank = std::clamp<std::size_t>(rank, 1, v.size());
  return v[rank - 1];
}

void expect_close(const LatencyHistogram& h, const std::vector<int64_t>& v, double p) {
  const int64_t exact = exact_percentile(v, p);
  const int64_t got = h.percentile(p);
  EXPECT_GE(got, exact) << "p" << p;
  // Bucket width is at most 1/64 of its lowest value, so got <= exact * (1 + 1/64).
  EXPECT_LE(static_cast<double>(got), static_cast<double>(exact) * (1.0 + 1.0 / 64.0))
      << "p" << p << " exact " << exact;
}

TEST(LatencyHistogram, EmptyReportsZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(50), 0);
  EXPECT_EQ(h.max(), 0);
  EXPECT_EQ(h.min(), 0);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  LatencyHistogram h;
  for (int64_t v = 0; v < 128; ++v) h.record(v);
  EXPECT_EQ(h.percentile(50), 63);
  EXPECT_EQ(h.percentile(100), 127);
  EXPECT_EQ(h.min(), 0);
}

TEST(LatencyHistogram, BucketsTileTheRangeWithBoundedWidth) {
  for (std::size_t b = 0; b + 1 < LatencyHistogram::kBuckets; ++b) {
    const int64_t lo = LatencyHistogram::bucket_lowest(b);
    const int64_t hi = LatencyHistogram::bucket_highest(b);
    ASSERT_EQ(LatencyHistogram::bucket_highest(b) + 1, LatencyHistogram::bucket_lowest(b + 1));
    ASSERT_EQ(LatencyHistogram::bucket_of(lo), b);
    ASSERT_EQ(LatencyHistogram::bucket_of(hi), b);
    ASSERT_LE(static_cast<double>(hi - lo + 1), std::max(1.0, static_cast<double>(lo) / 64.0));
  }
  EXPECT_EQ(LatencyHistogram::bucket_of(INT64_MAX), LatencyHistogram::kBuckets - 1);
  EXPECT_EQ(LatencyHistogram::bucket_highest(LatencyHistogram::kBuckets - 1), INT64_MAX);
}

TEST(LatencyHistogram, PercentilesMatchSortedSamplesWithinOneSixtyFourth) {
  std::mt19937_64 rng(42);
  // Log-normal-ish latencies around 1 ms with a long tail, like stage times.
  std::lognormal_distribution<double> dist(std::log(1e6), 1.0);
  std::vector<int64_t> values;
  LatencyHistogram h;
  for (int i = 0; i < 100'000; ++i) {
    const auto v = static_cast<int64_t>(dist(rng));
    values.push_back(v);
    h.record(v);
  }
  EXPECT_EQ(h.count(), values.size());
  for (double p : {0.0, 1.0, 10.0, 50.0, 90.0, 99.0, 99.9, 99.99}) expect_close(h, values, p);
  EXPECT_EQ(h.max(), *std::max_element(values.begin(), values.end()));
  EXPECT_EQ(h.percentile(100), h.max());
  EXPECT_EQ(h.min(), *std::min_element(values.begin(), values.end()));
}

TEST(LatencyHistogram, MergeEqualsRecordingEverything) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> dist(0, 50'000'000);
  LatencyHistogram a, b, all;
  std::vector<int64_t> values;
  for (int i = 0; i < 20'000; ++i) {
    const int64_t v = dist(rng);
    values.push_back(v);
    (i % 3 == 0 ? a : b).record(v);
    all.record(v);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  for (double p : {50.0, 99.0, 99.9}) {
    EXPECT_EQ(a.percentile(p), all.percentile(p));
    expect_close(a, values, p);
  }
  EXPECT_EQ(a.max(), all.max());
  a.reset();
  EXPECT_EQ(a.count(), 0u);
  EXPECT_EQ(a.percentile(99), 0);
}

TEST(LatencyHistogram, NegativeValuesAreClampedAndCounted) {
  LatencyHistogram h;
  h.record(-5);
  h.record(10);
  EXPECT_EQ(h.clamped(), 1u);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.count(), 2u);
}

}  // namespace
}  // namespace adit
