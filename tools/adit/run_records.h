#pragma once
// What `adit profile` and `adit soak` read back from their children: the per-frame trace
// CSV of `adit run --trace`, and cyclictest's histogram output (-h US -q). Plus exact
// percentiles of a sample vector. Tool use only: allocates. Thread-safety: reentrant.
#include <cstdint>
#include <string>
#include <vector>

#include "memory/stage_table.h"

#include "memory/expected.h"

namespace adit::cli {

enum class FrameOutcome : uint8_t { kCompleted, kMiss, kDrop, kBad };

struct TraceRow {
  uint64_t frame = 0;
  int64_t release_ns = 0, jitter_ns = 0;
  int64_t stage_ns[kFrameStageCount] = {};  // by pipeline position (memory/stage_table.h)
  int64_t latency_ns = 0;
  FrameOutcome outcome = FrameOutcome::kCompleted;
};

// The trace file: header trace_header() ("frame,release_ns,jitter_ns", then NAME_ns for
// each frame stage in pipeline order, then "latency_ns,outcome"), then one line per frame.
// Errors name the file and line.
std::string trace_header();
Expected<std::vector<TraceRow>> read_trace(const std::string& path);
Expected<std::vector<TraceRow>> parse_trace(const std::string& text, const std::string& name);

struct SamplePercentiles {
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
  uint64_t count = 0;
};
// Nearest-rank percentiles of `v` (sorted copy); all zero for an empty vector.
SamplePercentiles percentiles_of(std::vector<double> v);

// cyclictest -q -h US output: "# Histogram" then "%06d %06d" bucket/count lines (one
// thread), "# Total:", "# Min Latencies:", "# Avg Latencies:", "# Max Latencies:",
// "# Histogram Overflows:". Buckets are 1 us wide.
struct CyclictestResult {
  std::vector<uint64_t> histogram_us;  // index = latency in us
  uint64_t total = 0;
  uint64_t overflows = 0;              // samples above the histogram's range
  double min_us = 0.0, avg_us = 0.0, max_us = 0.0;
  // Percentiles from the histogram (overflows count as max_us).
  SamplePercentiles percentiles() const;
};
Expected<CyclictestResult> parse_cyclictest(const std::string& text);

}  // namespace adit::cli
