#pragma once
// TelemetryEvent: what the real-time threads tell the telemetry thread, through an
// SpscQueue<TelemetryEvent> per producing thread. Plain data, fixed size, no pointers.
// Times are CLOCK_MONOTONIC nanoseconds unless the name says otherwise.
#include <cstdint>

#include "memory/stage_table.h"

namespace adit {

enum class TelemetryKind : uint8_t {
  kFrameDone,      // a frame left the last stage (on time or late)
  kDeadlineMiss,   // a frame missed its deadline; stage = the stage that overran
  kFrameDropped,   // no free slot at release; stage = kRelease
  kStageOverrun,   // a stage exceeded its own budget (the frame may still be on time)
  kFrameBad,       // the frame's data was bad (scan, pose, occupancy); counted and skipped
  kExploreStep,    // the explorer ran once (stage = kExplore, latency_ns = its run time)
};

struct TelemetryEvent {
  TelemetryKind kind = TelemetryKind::kFrameDone;
  StageId stage = StageId::kRelease;
  uint8_t plan_status = 0;           // AstarStatus of the frame, for kFrameDone
  uint8_t endpoint_status = 0;       // EndpointStatus of the frame, for kFrameDone
  uint64_t frame = 0;                // release count of the frame
  int64_t release_ns = 0;            // scheduled release time
  int64_t jitter_ns = 0;             // actual minus scheduled wake-up of the release thread
  int64_t latency_ns = 0;            // release to end of the frame (or of the overrunning stage)
  int64_t budget_ns = 0;             // the budget that was exceeded (misses, overruns)
  int64_t stage_ns[kFrameStageCount] = {};  // time spent in each stage, by pipeline position
  float end_point_m[3] = {};         // the frame's filtered end-point, world frame
  uint32_t path_voxels = 0;          // path length in voxels (path itself is in the slot)
};

}  // namespace adit
