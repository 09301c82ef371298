#pragma once
// WindowStats: the statistics of one DeadlineStats_ window, from the TelemetryEvents of that
// window. Storage for max_frames latencies and jitters is allocated at construction; add()
// and summarize() never allocate. Beyond max_frames frames in one window, the maxima stay
// exact and the percentiles cover the first max_frames frames (counted in truncated()).
// Percentiles are nearest-rank. Thread-safety: one thread (the telemetry thread).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "runtime/telemetry_event.h"

namespace adit::dds {

struct WindowSummary {
  uint32_t frames = 0;  // kFrameDone events in the window
  float latency_p50_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;
  float jitter_p99_us = 0, jitter_max_us = 0;
  float stage_max_ms[kStageCount] = {};
};

class WindowStats {
 public:
  explicit WindowStats(std::size_t max_frames);

  void add(const TelemetryEvent& event) noexcept;
  // Summary of the events since the last reset (0 everywhere for an empty window).
  // Reorders the stored samples.
  WindowSummary summarize() noexcept;
  void reset() noexcept;
  uint64_t truncated() const noexcept { return truncated_; }

 private:
  std::vector<int64_t> latency_ns_;
  std::vector<int64_t> jitter_ns_;
  std::size_t latency_count_ = 0, jitter_count_ = 0;
  int64_t latency_max_ns_ = 0, jitter_max_ns_ = 0;
  int64_t stage_max_ns_[kStageCount] = {};
  uint32_t frames_ = 0;
  uint64_t truncated_ = 0;
};

// Nearest-rank percentile (0 < p <= 1) of values[0..n), reordering them; 0 when n == 0.
int64_t percentile_in_place(int64_t* values, std::size_t n, double p) noexcept;

}  // namespace adit::dds
