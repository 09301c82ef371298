#include "runtime/run_summary.h"

#include <iterator>
#include <tuple>

#include <nlohmann/json.hpp>

#include "runtime/fault_injection.h"
#include "stages/astar.h"

namespace adit {
namespace {

using Json = nlohmann::ordered_json;

Json percentiles(const Percentiles& p) {
  // nlohmann writes NaN and infinities as null (JSON has neither).
  return Json{{"p50", p.p50}, {"p99", p.p99}, {"p999", p.p999}, {"max", p.max}, {"count", p.count}};
}

template <class Array>
Json per_stage(const Array& a) {
  Json out = Json::object();
  for (std::size_t i = 0; i < kFrameStageCount; ++i) out[kFrameStages[i].name] = a[i];
  return out;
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
  Json j;
  j["frames"] = s.frames;
  j["completed"] = s.completed;
  j["misses"] = s.misses;
  j["drops"] = s.drops;
  j["bad"] = s.bad;
  j["misses_by_stage"] = per_stage(s.misses_by_stage);
  j["overruns"] = per_stage(s.overruns);
  static_assert(kAstarStatusCount == std::tuple_size<decltype(s.plan_status)>::value);
  Json plan = Json::object();
  for (std::size_t i = 0; i < s.plan_status.size(); ++i) {
    plan[astar_status_name(static_cast<AstarStatus>(i))] = s.plan_status[i];
  }
  j["plan_status"] = plan;
  j["astar_expansions"] = percentiles(s.astar_expansions);
  static constexpr const char* kEnd[] = {"ok", "no_candidate", "bad_scan", "bad_pose"};
  static_assert(std::size(kEnd) == std::tuple_size<decltype(s.endpoint_status)>::value);
  Json end = Json::object();
  for (std::size_t i = 0; i < s.endpoint_status.size(); ++i) end[kEnd[i]] = s.endpoint_status[i];
  j["endpoint_status"] = end;
  j["explore_steps"] = s.explore_steps;
  j["explore_overruns"] = s.explore_overruns;
  j["map"] = Json{{"blocks_used", s.map_blocks_used}, {"blocks_capacity", s.map_blocks_capacity},
                  {"cells_dropped", s.map_cells_dropped}, {"full_frames", s.map_full_frames},
                  {"backlog_scans", s.map_backlog_scans}};
  j["events_lost"] = s.events_lost;
  j["heap_allocs_after_start"] = s.heap_allocs_after_start;
  j["alloc_counting"] = s.alloc_counting;
  j["realtime"] = s.realtime;
  j["memory_locked"] = s.memory_locked;
  j["period_ms"] = s.period_ms;
  j["deadline_ms"] = s.deadline_ms;
  j["resolution_m"] = s.resolution_m;
  Json threads = Json::array();
  for (const rt::AppliedThread& t : s.threads) {
    threads.push_back(Json{{"name", t.name}, {"cpu", t.cpu}, {"policy", rt::to_string(t.policy)},
                           {"priority", t.priority}});
  }
  j["threads"] = threads;
  Json latency = Json::object();
  for (std::size_t i = 0; i < kFrameStageCount; ++i) latency[kFrameStages[i].name] = percentiles(s.stage_latency_ms[i]);
  latency[kExploreStage.name] = percentiles(s.explore_latency_ms);
  latency["frame"] = percentiles(s.frame_latency_ms);
  j["latency_ms"] = latency;
  Json deferred = Json::object();  // only the stages that have work after the hand-off
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    if (s.deferred_ms[i].count > 0) deferred[kFrameStages[i].name] = percentiles(s.deferred_ms[i]);
  }
  j["deferred_ms"] = deferred;
  j["jitter_us"] = percentiles(s.jitter_us);
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace adit
