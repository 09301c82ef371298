#pragma once
// Executor: the fixed-rate real-time pipeline.
//
// adit-release wakes on an absolute schedule t0 + n * period (clock_nanosleep
// TIMER_ABSTIME, so it never drifts), claims the next free ring slot (none free: the frame
// is dropped and counted; the release thread never blocks), stamps the release, takes the
// FrameSource's newest time-stamped pose and scan and the explorer's newest goal, and
// publishes the slot. Then one thread per frame stage (memory/stage_table.h: adit-map,
// adit-threshold, adit-esdt, adit-endpoint, adit-astar) waits for its upstream cursor, runs
// its step (runtime/frame_step.h) on the slot, times it, and publishes. After A* the frame
// is accounted exactly once:
//   - bad   (no sample from the source, the map stage, threshold, ESDT or end-point
//            refused its input): later stages skip it;
//   - miss  (A* ended after scheduled release + deadline): blamed on the stage that
//            exceeded its budget by the most, or, when none did (the frame was delayed by
//            a previous one), on the stage whose end first crossed the deadline. A frame
//            still in flight at its deadline is counted when it completes, once, as late;
//   - completed otherwise.
// So once the run has ended, frames = completed + misses + drops + bad.
// The A* thread hands the plan to the PlanSink and the frame to adit-explore (a
// latest-value buffer); the explorer (normal priority, off the frame path) decides and hands
// its goal to the next release and its decision to the PlanSink.
//
// Telemetry: each RT thread and the explorer push TelemetryEvents into their own SpscQueue
// (never blocks: a full queue counts events_lost); A* also pushes a PlanEvent per good
// frame. adit-telemetry (normal priority) drains them into the TelemetrySink, if any.
//
// Lifetime: create() (allocates everything, validates), start() (threads, mlockall),
// request_stop() (async-signal-safe), join(). Thread-safety: create/start/join/summary
// from one controlling thread; request_stop from anywhere, including a signal handler.
#include <cstdint>
#include <memory>

#include "memory/expected.h"
#include "memory/pipeline_counters.h"
#include "memory/plan_event.h"
#include "memory/telemetry_event.h"
#include "memory/telemetry_sink.h"
#include "runtime/frame_source.h"
#include "runtime/pipeline_config.h"
#include "runtime/plan_sink.h"
#include "runtime/run_summary.h"
#include "stages/exploration.h"
#include "stages/occupancy_map.h"

namespace adit {

class Executor {
 public:
  // Validates the config, creates the stages (max_shape of ESDT and A* set from
  // config.max_shape()), the explorer (config.explore_enabled), the ring, histograms and
  // queues. `source`, `plans` and `telemetry` must outlive the executor; plans and
  // telemetry may be null.
  static Expected<std::unique_ptr<Executor>> create(const PipelineConfig& config,
                                                    FrameSource& source,
                                                    PlanSink* plans = nullptr,
                                                    TelemetrySink* telemetry = nullptr);
  ~Executor();  // request_stop() + join()
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Locks memory (if configured), starts the threads and the first release about
  // 1 ms later. max_frames: stop after that many releases (0 = until request_stop()).
  // Errors: already started, thread start failure.
  Status start(uint64_t max_frames = 0);
  // Stops releasing at the next tick; frames already released finish. Async-signal-safe
  // (an atomic store only).
  void request_stop() noexcept;
  // Waits until the release thread has stopped and every released frame has finished.
  void join();
  // True between start() and the moment the last real-time thread has finished.
  bool running() const noexcept;

  // Counters, percentiles and what the threads actually run with. Exact after join();
  // a consistent-enough snapshot while running.
  RunSummary summary() const;
  const PipelineConfig& config() const noexcept;
  // The live totals (relaxed atomics), e.g. for the DDS telemetry's DeadlineStats_. The
  // executor's threads write them; readers only read (non-const for that API's sake).
  PipelineCounters& counters() noexcept;
  // The vehicle's map, as the mapping stage builds it (readable from any thread while
  // running: see stages/occupancy_map.h).
  const OccupancyMap& map() const noexcept;
  // The explorer (null when config.explore_enabled is false). Read it after join() only.
  const Explorer* explorer() const noexcept;

 private:
  struct Impl;
  explicit Executor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit
