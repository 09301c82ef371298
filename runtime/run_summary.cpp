#include "runtime/run_summary.h"

#include <iterator>
#include <tuple>

#include <nlohmann/json.hpp>

#include "runtime/fault_injection.h"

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
  for (int i = 0; i < kStageCount; ++i) out[stage_name(static_cast<StageId>(i))] = a[static_cast<std::size_t>(i)];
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
  static constexpr const char* kPlan[] = {"found", "goal_moved", "partial", "start_blocked",
                                          "goal_blocked", "no_path", "path_too_long", "bad_input"};
  static_assert(std::size(kPlan) == std::tuple_size<decltype(s.plan_status)>::value);
  Json plan = Json::object();
  for (std::size_t i = 0; i < s.plan_status.size(); ++i) plan[kPlan[i]] = s.plan_status[i];
  j["plan_status"] = plan;
  static constexpr const char* kEnd[] = {"ok", "no_candidate", "bad_scan", "bad_pose"};
  static_assert(std::size(kEnd) == std::tuple_size<decltype(s.endpoint_status)>::value);
  Json end = Json::object();
  for (std::size_t i = 0; i < s.endpoint_status.size(); ++i) end[kEnd[i]] = s.endpoint_status[i];
  j["endpoint_status"] = end;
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
  for (int i = 0; i < kStageCount; ++i) {
    latency[stage_name(static_cast<StageId>(i))] = percentiles(s.stage_latency_ms[static_cast<std::size_t>(i)]);
  }
  latency["frame"] = percentiles(s.frame_latency_ms);
  j["latency_ms"] = latency;
  j["jitter_us"] = percentiles(s.jitter_us);
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace adit
