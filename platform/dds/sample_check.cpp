#include "platform/dds/sample_check.h"

#include <cmath>

#include "memory/plan_event.h"
#include "memory/stage_table.h"

namespace adit::dds {
namespace {
// Times and sizes beyond these bounds are garbage, not telemetry (1e9 ms is 11 days).
constexpr float kMaxTime = 1e9f;
constexpr float kMaxCoordinate_m = 1e7f;

bool time_ok(float v) noexcept { return std::isfinite(v) && v >= 0.0f && v <= kMaxTime; }
bool coordinate_ok(float v) noexcept { return std::isfinite(v) && std::fabs(v) <= kMaxCoordinate_m; }
}  // namespace

bool stats_sample_ok(const adit_msg_dds__DeadlineStats_& s) noexcept {
  if (s.completed > s.frames || s.misses > s.frames || s.drops > s.frames) return false;
  if (!(std::isfinite(s.period_ms) && s.period_ms > 0.0f && s.period_ms <= kMaxTime)) return false;
  const float times[] = {s.window_s,      s.latency_p50_ms, s.latency_p99_ms, s.latency_max_ms,
                         s.jitter_p99_us, s.jitter_max_us};
  for (float v : times) {
    if (!time_ok(v)) return false;
  }
  for (float v : s.stage_max_ms) {
    if (!time_ok(v)) return false;
  }
  return s.latency_p50_ms <= s.latency_p99_ms && s.latency_p99_ms <= s.latency_max_ms;
}

bool miss_sample_ok(const adit_msg_dds__DeadlineMiss_& s) noexcept {
  // Any stage of the stage table, the release (4) included; nothing else.
  const auto stage = static_cast<StageId>(s.stage);
  const bool known = stage == StageId::kRelease || stage_position_of_wire(s.stage) < kFrameStageCount;
  return known && time_ok(s.latency_ms) && time_ok(s.budget_ms);
}

bool plan_sample_ok(const adit_msg_dds__Plan_& s) noexcept {
  if (s.count > kPlanEventPoints) return false;
  for (int i = 0; i < 3; ++i) {
    if (!coordinate_ok(s.vehicle_m[i]) || !coordinate_ok(s.end_point_m[i])) return false;
  }
  for (uint32_t i = 0; i < 3 * s.count; ++i) {
    if (!coordinate_ok(s.points_m[i])) return false;
  }
  return true;
}

bool stage_stats_sample_ok(const adit_msg_dds__StageStats_& s) noexcept {
  constexpr uint32_t kEntries = sizeof s.stages / sizeof s.stages[0];
  if (s.count > kEntries || !time_ok(s.window_s)) return false;
  for (uint32_t i = 0; i < s.count; ++i) {
    const adit_msg_dds__StageFigure_& f = s.stages[i];
    bool terminated = false;
    for (char c : f.name) terminated = terminated || c == '\0';
    if (!terminated || f.name[0] == '\0') return false;
    if (!time_ok(f.p50_ms) || !time_ok(f.p99_ms) || !time_ok(f.max_ms) || !time_ok(f.budget_ms)) return false;
  }
  return true;
}

}  // namespace adit::dds
