#pragma once
// Executor: the fixed-rate real-time pipeline.
//
// adit-release wakes on an absolute schedule t0 + n * period (clock_nanosleep
// TIMER_ABSTIME, so it never drifts), claims the next free ring slot (none free: the frame
// is dropped and counted; the release thread never blocks), fills it from the FrameSource
// and publishes it. adit-threshold, adit-esdt, adit-endpoint and adit-astar each wait for
// their upstream cursor, run their stage on the slot, time it, and publish. After A* the
// frame is accounted exactly once:
//   - bad   (source returned false, bad shape, threshold kBadValue/kShapeMismatch, ESDT
//            error, end-point kBadScan/kBadPose): later stages skip it;
//   - miss  (A* ended after scheduled release + deadline): blamed on the stage that
//            exceeded its budget by the most, or, when none did (the frame was delayed by
//            a previous one), on the stage whose end first crossed the deadline. A frame
//            still in flight at its deadline is counted when it completes, once, as late;
//   - completed otherwise.
// So once the run has ended, frames = completed + misses + drops + bad.
//
// Telemetry: each RT thread pushes TelemetryEvents into its own SpscQueue (never blocks: a
// full queue counts events_lost); A* also pushes a PlanEvent per good frame. adit-telemetry
// (normal priority) drains them into the TelemetrySink, if any.
//
// Lifetime: create() (allocates everything, validates), start() (threads, mlockall),
// request_stop() (async-signal-safe), join(). Thread-safety: create/start/join/summary
// from one controlling thread; request_stop from anywhere, including a signal handler.
#include <cstdint>
#include <memory>

#include "memory/expected.h"
#include "runtime/frame_source.h"
#include "runtime/pipeline_counters.h"
#include "runtime/pipeline_config.h"
#include "runtime/plan_event.h"
#include "runtime/run_summary.h"
#include "runtime/telemetry_event.h"

namespace adit {

// Receives the pipeline's events on the adit-telemetry thread (normal priority: may
// allocate, do I/O, publish on DDS). Events arrive in order per producing thread.
class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  virtual void on_event(const TelemetryEvent& event) = 0;
  virtual void on_plan(const PlanEvent& plan) = 0;
};

class Executor {
 public:
  // Validates the config, creates the stages (max_shape of ESDT and A* set from
  // config.max_shape()), the ring, histograms and queues. `source` and `sink` must outlive
  // the executor; sink may be null.
  static Expected<std::unique_ptr<Executor>> create(const PipelineConfig& config,
                                                    FrameSource& source,
                                                    TelemetrySink* sink = nullptr);
  ~Executor();  // request_stop() + join()
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Locks memory (if configured), starts the six threads and the first release about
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

 private:
  struct Impl;
  explicit Executor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit
