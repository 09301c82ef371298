#pragma once
// PlanEvent: the plan of one frame for the telemetry thread (DDS topic rt/adit/plan),
// through its own SpscQueue<PlanEvent>. The path is in world metres, at most
// kPlanEventPoints points (longer paths are subsampled evenly, keeping both ends).
#include <cstdint>

namespace adit {

inline constexpr uint32_t kPlanEventPoints = 256;

struct PlanEvent {
  uint64_t frame = 0;
  int64_t release_ns = 0;         // CLOCK_MONOTONIC
  uint8_t plan_status = 0;        // AstarStatus
  uint8_t endpoint_status = 0;    // EndpointStatus
  float vehicle_m[3] = {};
  float end_point_m[3] = {};
  uint32_t count = 0;
  float points_m[kPlanEventPoints][3] = {};
};

}  // namespace adit
