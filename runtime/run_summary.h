#pragma once
// RunSummary: what a pipeline run did, filled by Executor::summary() (at the end, or as a
// snapshot while running), written as JSON by `adit run --summary`.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "platform/rt/rt_thread.h"
#include "runtime/latency_histogram.h"
#include "memory/telemetry_event.h"

namespace adit {

struct Percentiles {
  double p50 = 0.0;
  double p99 = 0.0;
  double p999 = 0.0;
  double max = 0.0;
  uint64_t count = 0;
};

// Percentiles of `h` (ns) divided by `ns_per_unit` (1e6 for ms, 1e3 for us).
Percentiles summarize(const LatencyHistogram& h, double ns_per_unit) noexcept;

struct RunSummary {
  // frames = completed + misses + drops + bad, once the run has ended.
  uint64_t frames = 0;        // releases (ticks of the clock)
  uint64_t completed = 0;     // plans finished by their deadline
  uint64_t misses = 0;        // frames finished after their deadline (counted once each)
  uint64_t drops = 0;         // no free slot at release
  uint64_t bad = 0;           // bad input data (source, occupancy, scan, pose)
  // Per frame stage, index = pipeline position (memory/stage_table.h).
  std::array<uint64_t, kFrameStageCount> misses_by_stage{};  // the stage blamed for each miss
  std::array<uint64_t, kFrameStageCount> overruns{};         // stage budget exceeded
  std::array<uint64_t, 8> plan_status{};      // frames per AstarStatus (good frames only)
  std::array<uint64_t, 4> endpoint_status{};  // frames per EndpointStatus (good frames only)
  uint64_t events_lost = 0;   // telemetry events dropped because a queue was full
  uint64_t heap_allocs_after_start = 0;  // on the RT threads after their loops began
  bool alloc_counting = false;           // hooks linked, so the count above is meaningful
  bool realtime = false;      // every RT thread got SCHED_FIFO
  bool memory_locked = false;
  std::vector<rt::AppliedThread> threads;
  double period_ms = 0.0;
  double deadline_ms = 0.0;
  double resolution_m = 0.0;
  std::array<Percentiles, kFrameStageCount> stage_latency_ms{};  // index = pipeline position
  // A stage's work after it handed the frame on (runtime/frame_step.h: the map's far cells),
  // which delays no frame; count 0 for stages that have none.
  std::array<Percentiles, kFrameStageCount> deferred_ms{};
  Percentiles explore_latency_ms{};  // one explorer step (adit-explore)
  uint64_t explore_steps = 0;
  uint64_t explore_overruns = 0;     // explorer steps over budgets.explore_ms
  // The vehicle's map (the mapping stage).
  uint32_t map_blocks_used = 0;
  uint32_t map_blocks_capacity = 0;  // map.pool_blocks
  uint64_t map_cells_dropped = 0;    // updates lost to an exhausted pool
  uint64_t map_full_frames = 0;      // frames marked bad for a lost update near the vehicle
  uint64_t map_backlog_scans = 0;    // scans no frame took, integrated into the map alone
  Percentiles frame_latency_ms{};  // scheduled release to end of A*
  Percentiles jitter_us{};         // actual minus scheduled wake-up of the release thread
  Percentiles astar_expansions{};  // voxels A* expanded per good frame (a count, not a time)
};

// The summary as one JSON object (keys of issue 3: frames, completed, misses, drops, bad,
// heap_allocs_after_start, realtime, threads, latency_ms{threshold,esdt,endpoint,astar,frame},
// jitter_us, plus misses_by_stage, overruns, events_lost and the config figures).
std::string to_json(const RunSummary& summary);

}  // namespace adit
