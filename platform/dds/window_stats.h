#pragma once
// WindowStats: the statistics of one DeadlineStats_ window, from the TelemetryEvents of that
// window. Storage for max_frames latencies and jitters is allocated at construction; add()
// and summarize() never allocate. Beyond max_frames frames in one window, the maxima stay
// exact and the percentiles cover the first max_frames frames (counted in truncated()).
// Percentiles are nearest-rank. Thread-safety: one thread (the telemetry thread).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "memory/telemetry_event.h"

namespace adit::dds {

// One stage over a window: steps, nearest-rank percentiles, overruns.
struct StageWindow {
  uint32_t runs = 0;
  float p50_ms = 0, p99_ms = 0, max_ms = 0;
  uint32_t overruns = 0;
};

struct WindowSummary {
  uint32_t frames = 0;  // kFrameDone events in the window
  float latency_p50_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;
  float jitter_p99_us = 0, jitter_max_us = 0;
  float stage_max_ms[kFrameStageCount] = {};  // by pipeline position (memory/stage_table.h)
  float explore_max_ms = 0;
  // By pipeline position, then the explorer (index kFrameStageCount).
  StageWindow stages[kFrameStageCount + 1] = {};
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
  void add_stage_sample(std::size_t stage, int64_t ns) noexcept;
  std::vector<int64_t> latency_ns_;
  std::vector<int64_t> jitter_ns_;
  std::size_t latency_count_ = 0, jitter_count_ = 0;
  int64_t latency_max_ns_ = 0, jitter_max_ns_ = 0;
  int64_t stage_max_ns_[kFrameStageCount] = {};
  int64_t explore_max_ns_ = 0;
  // Step times per stage (pipeline position, then the explorer), max_frames each.
  std::vector<int64_t> stage_samples_[kFrameStageCount + 1];
  std::size_t stage_count_[kFrameStageCount + 1] = {};
  uint32_t stage_overruns_[kFrameStageCount + 1] = {};
  uint32_t frames_ = 0;
  uint64_t truncated_ = 0;
};

// Nearest-rank percentile (0 < p <= 1) of values[0..n), reordering them; 0 when n == 0.
int64_t percentile_in_place(int64_t* values, std::size_t n, double p) noexcept;

}  // namespace adit::dds
