#include "platform/dds/window_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace adit::dds {
namespace {
float ns_to_ms(int64_t ns) noexcept { return static_cast<float>(static_cast<double>(ns) * 1e-6); }
float ns_to_us(int64_t ns) noexcept { return static_cast<float>(static_cast<double>(ns) * 1e-3); }
int64_t non_negative(int64_t v) noexcept { return v < 0 ? 0 : v; }
}  // namespace

int64_t percentile_in_place(int64_t* values, std::size_t n, double p) noexcept {
  if (n == 0) return 0;
  auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(n)));
  rank = std::clamp<std::size_t>(rank, 1, n);
  std::nth_element(values, values + (rank - 1), values + n);
  return values[rank - 1];
}

WindowStats::WindowStats(std::size_t max_frames)
    : latency_ns_(std::max<std::size_t>(max_frames, 1)),
      jitter_ns_(std::max<std::size_t>(max_frames, 1)) {
  for (auto& v : stage_samples_) v.assign(std::max<std::size_t>(max_frames, 1), 0);
}

void WindowStats::add(const TelemetryEvent& event) noexcept {
  const bool done = event.kind == TelemetryKind::kFrameDone;
  if (done || event.kind == TelemetryKind::kDeadlineMiss ||
      event.kind == TelemetryKind::kStageOverrun) {
    for (std::size_t s = 0; s < kFrameStageCount; ++s) {
      stage_max_ns_[s] = std::max(stage_max_ns_[s], non_negative(event.stage_ns[s]));
    }
  }
  if (event.kind == TelemetryKind::kExploreStep) {
    const int64_t took = non_negative(event.latency_ns);
    explore_max_ns_ = std::max(explore_max_ns_, took);
    add_stage_sample(kFrameStageCount, took);
    if (took > event.budget_ns) ++stage_overruns_[kFrameStageCount];
  }
  if (event.kind == TelemetryKind::kStageOverrun) {
    const std::size_t at = stage_position(event.stage);
    if (at < kFrameStageCount) ++stage_overruns_[at];
  }
  // Every frame that ran its stages (done or late) gives each stage one sample.
  if (event.kind == TelemetryKind::kFrameDone) {
    for (std::size_t s = 0; s < kFrameStageCount; ++s) add_stage_sample(s, non_negative(event.stage_ns[s]));
  }
  if (done) {
    ++frames_;
    const int64_t latency = non_negative(event.latency_ns);
    latency_max_ns_ = std::max(latency_max_ns_, latency);
    if (latency_count_ < latency_ns_.size()) {
      latency_ns_[latency_count_++] = latency;
    } else {
      ++truncated_;
    }
  }
  if (done || event.kind == TelemetryKind::kFrameDropped) {
    // Release jitter is a property of every release, also of dropped frames.
    const int64_t jitter = event.jitter_ns < 0 ? -event.jitter_ns : event.jitter_ns;
    jitter_max_ns_ = std::max(jitter_max_ns_, jitter);
    if (jitter_count_ < jitter_ns_.size()) jitter_ns_[jitter_count_++] = jitter;
  }
}

void WindowStats::add_stage_sample(std::size_t stage, int64_t ns) noexcept {
  // Beyond max_frames the samples are dropped (the frames are counted in truncated_ once,
  // by the latency samples of the same events).
  if (stage_count_[stage] < stage_samples_[stage].size()) stage_samples_[stage][stage_count_[stage]++] = ns;
}

WindowSummary WindowStats::summarize() noexcept {
  WindowSummary s;
  s.frames = frames_;
  s.latency_p50_ms = ns_to_ms(percentile_in_place(latency_ns_.data(), latency_count_, 0.50));
  s.latency_p99_ms = ns_to_ms(percentile_in_place(latency_ns_.data(), latency_count_, 0.99));
  s.latency_max_ms = ns_to_ms(latency_max_ns_);
  s.jitter_p99_us = ns_to_us(percentile_in_place(jitter_ns_.data(), jitter_count_, 0.99));
  s.jitter_max_us = ns_to_us(jitter_max_ns_);
  for (std::size_t i = 0; i < kFrameStageCount; ++i) s.stage_max_ms[i] = ns_to_ms(stage_max_ns_[i]);
  s.explore_max_ms = ns_to_ms(explore_max_ns_);
  for (std::size_t i = 0; i <= kFrameStageCount; ++i) {
    std::vector<int64_t>& v = stage_samples_[i];
    StageWindow& w = s.stages[i];
    w.runs = static_cast<uint32_t>(stage_count_[i]);
    w.p50_ms = ns_to_ms(percentile_in_place(v.data(), stage_count_[i], 0.50));
    w.p99_ms = ns_to_ms(percentile_in_place(v.data(), stage_count_[i], 0.99));
    w.max_ms = ns_to_ms(percentile_in_place(v.data(), stage_count_[i], 1.0));
    w.overruns = stage_overruns_[i];
  }
  return s;
}

void WindowStats::reset() noexcept {
  latency_count_ = jitter_count_ = 0;
  latency_max_ns_ = jitter_max_ns_ = 0;
  for (int64_t& v : stage_max_ns_) v = 0;
  explore_max_ns_ = 0;
  for (std::size_t i = 0; i <= kFrameStageCount; ++i) {
    stage_count_[i] = 0;
    stage_overruns_[i] = 0;
  }
  frames_ = 0;
}

}  // namespace adit::dds
