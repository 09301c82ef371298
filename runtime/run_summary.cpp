#include "runtime/run_summary.h"

#include <cmath>
#include <cstdio>

#include "runtime/fault_injection.h"

namespace adit {
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string percentiles(const Percentiles& p) {
  return "{\"p50\": " + number(p.p50) + ", \"p99\": " + number(p.p99) +
         ", \"p999\": " + number(p.p999) + ", \"max\": " + number(p.max) +
         ", \"count\": " + std::to_string(p.count) + "}";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

template <class Array>
std::string per_stage(const Array& a) {
  std::string out = "{";
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    if (i) out += ", ";
    out += quoted(kFrameStages[i].name) + ": " + std::to_string(a[i]);
  }
  return out + "}";
}

}  // namespace

Percentiles summarize(const LatencyHistogram& h, double ns_per_unit) noexcept {
  Percentiles p;
  p.count = h.count();
  p.p50 = static_cast<double>(h.percentile(50.0)) / ns_per_unit;
  p.p99 = static_cast<double>(h.percentile(99.0)) / ns_per_unit;
  p.p999 = static_cast<double>(h.percentile(99.9)) / ns_per_unit;
  p.max = static_cast<double>(h.max()) / ns_per_unit;
  return p;
}

std::string to_json(const RunSummary& s) {
  std::string j = "{\n";
  j += "  \"frames\": " + std::to_string(s.frames) + ",\n";
  j += "  \"completed\": " + std::to_string(s.completed) + ",\n";
  j += "  \"misses\": " + std::to_string(s.misses) + ",\n";
  j += "  \"drops\": " + std::to_string(s.drops) + ",\n";
  j += "  \"bad\": " + std::to_string(s.bad) + ",\n";
  j += "  \"misses_by_stage\": " + per_stage(s.misses_by_stage) + ",\n";
  j += "  \"overruns\": " + per_stage(s.overruns) + ",\n";
  j += "  \"plan_status\": {";
  static constexpr const char* kPlan[] = {"found", "goal_moved", "partial", "start_blocked",
                                          "goal_blocked", "no_path", "path_too_long", "bad_input"};
  for (std::size_t i = 0; i < s.plan_status.size(); ++i) {
    j += (i ? ", " : "") + quoted(kPlan[i]) + ": " + std::to_string(s.plan_status[i]);
  }
  j += "},\n  \"endpoint_status\": {";
  static constexpr const char* kEnd[] = {"ok", "no_candidate", "bad_scan", "bad_pose"};
  for (std::size_t i = 0; i < s.endpoint_status.size(); ++i) {
    j += (i ? ", " : "") + quoted(kEnd[i]) + ": " + std::to_string(s.endpoint_status[i]);
  }
  j += "},\n";
  j += "  \"explore_steps\": " + std::to_string(s.explore_steps) + ",\n";
  j += "  \"explore_overruns\": " + std::to_string(s.explore_overruns) + ",\n";
  j += "  \"map\": {\"blocks_used\": " + std::to_string(s.map_blocks_used) +
       ", \"blocks_capacity\": " + std::to_string(s.map_blocks_capacity) +
       ", \"cells_dropped\": " + std::to_string(s.map_cells_dropped) +
       ", \"full_frames\": " + std::to_string(s.map_full_frames) + "},\n";
  j += "  \"events_lost\": " + std::to_string(s.events_lost) + ",\n";
  j += "  \"heap_allocs_after_start\": " + std::to_string(s.heap_allocs_after_start) + ",\n";
  j += std::string("  \"alloc_counting\": ") + (s.alloc_counting ? "true" : "false") + ",\n";
  j += std::string("  \"realtime\": ") + (s.realtime ? "true" : "false") + ",\n";
  j += std::string("  \"memory_locked\": ") + (s.memory_locked ? "true" : "false") + ",\n";
  j += "  \"period_ms\": " + number(s.period_ms) + ",\n";
  j += "  \"deadline_ms\": " + number(s.deadline_ms) + ",\n";
  j += "  \"resolution_m\": " + number(s.resolution_m) + ",\n";
  j += "  \"threads\": [";
  for (std::size_t i = 0; i < s.threads.size(); ++i) {
    const rt::AppliedThread& t = s.threads[i];
    j += i ? ",\n    " : "\n    ";
    j += "{\"name\": " + quoted(t.name) + ", \"cpu\": " + std::to_string(t.cpu) +
         ", \"policy\": " + quoted(rt::to_string(t.policy)) +
         ", \"priority\": " + std::to_string(t.priority) + "}";
  }
  j += "\n  ],\n";
  j += "  \"latency_ms\": {\n";
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    j += "    " + quoted(kFrameStages[i].name) + ": " + percentiles(s.stage_latency_ms[i]) + ",\n";
  }
  j += "    " + quoted(kExploreStage.name) + ": " + percentiles(s.explore_latency_ms) + ",\n";
  j += "    \"frame\": " + percentiles(s.frame_latency_ms) + "\n  },\n";
  j += "  \"jitter_us\": " + percentiles(s.jitter_us) + "\n";
  j += "}\n";
  return j;
}

}  // namespace adit
