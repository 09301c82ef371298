#pragma once
// TelemetryPublisher: the adit-telemetry thread. Drains the real-time threads' SPSC queues
// and publishes on the three DDS topics (platform/dds/topics.h):
//  - one DeadlineMiss_ per kDeadlineMiss / kFrameDropped event, as soon as it is drained;
//  - one Plan_ per PlanEvent;
//  - every window_s a DeadlineStats_: totals since start (from the executor's
//    PipelineCounters, or counted from the events when none are given) and the window's
//    latency/jitter percentiles and per-stage worst times.
// All DDS entities are created in create() (after a RouDi crash, creating one aborts the
// process); the thread only calls dds_write, and a failed write is counted, never retried.
// RT threads never touch this class: they push into the queues (push_or_count_lost).
// When the transport is shared memory, the thread re-checks RouDi every roudi_check_s and
// reports roudi_lost; the existing endpoints keep working without it.
// Thread-safety: create/start/stop from one control thread; status() from any thread.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "memory/expected.h"
#include "memory/spsc_queue.h"
#include "platform/dds/topics.h"
#include "platform/dds/transport.h"
#include "platform/dds/window_stats.h"
#include "platform/rt/rt_thread.h"
#include "memory/pipeline_counters.h"
#include "memory/plan_event.h"
#include "memory/telemetry_event.h"

namespace adit::dds {

struct TelemetryConfig {
  DomainConfig domain{};           // domain id (-1: ROS_DOMAIN_ID), SHM mode, logging
  std::string ros_namespace;       // topics under rt/NS/adit/... (normalised, ros_names.h); "": root
  float period_ms = 100.0f;        // the pipeline's period, copied into DeadlineStats_
  float deadline_ms = 0.0f;        // release-to-plan deadline; 0: period_ms (own counting)
  uint32_t sink_queue_capacity = 4096;  // on_event()/on_plan() hand-over queues, events
  float window_s = 1.0f;           // statistics window, s, (0, 3600]
  uint32_t max_frames_per_window = 4096;  // preallocated percentile storage
  float poll_ms = 2.0f;            // sleep when all queues are empty, ms, (0, 1000]
  float roudi_check_s = 2.0f;      // RouDi liveness re-check period with SHM, s, > 0
  int cpu_core = 0;                // telemetry thread affinity; -1 leaves it unpinned
  // Budgets copied into StageStats_ (ms): the frame stages by pipeline position, then the
  // explorer (memory/stage_table.h). 0: not given.
  float stage_budget_ms[kFrameStageCount + 1] = {};
};

struct TelemetryStatus {
  bool shm = false;          // every writer goes through iceoryx
  bool roudi_lost = false;   // SHM transport and RouDi was seen dead since start
  ConfigSource source = ConfigSource::kBuiltin;
  int domain_id = 0;
  uint64_t events = 0;       // TelemetryEvents drained
  uint64_t plans = 0;        // PlanEvents drained
  uint64_t stats_written = 0, misses_written = 0, plans_written = 0, stage_stats_written = 0;
  uint64_t write_failures = 0;   // dds_write returned an error
  uint64_t events_lost = 0;      // counters->events_lost (queues full) + sink-mode losses
  uint64_t window_truncated = 0; // frames beyond max_frames_per_window (percentiles only)
};

const char* transport_name(bool shm) noexcept;  // "shm" / "udp"

class TelemetryPublisher {
 public:
  // event_queues / plan_queue / counters are borrowed and must outlive the publisher;
  // event_queues may be empty, plan_queue and counters null (sink mode: on_event/on_plan).
  // Creates participant, topics and all writers.
  static Expected<std::unique_ptr<TelemetryPublisher>> create(
      const TelemetryConfig& config, std::vector<SpscQueue<TelemetryEvent>*> event_queues,
      SpscQueue<PlanEvent>* plan_queue, PipelineCounters* counters);

  ~TelemetryPublisher();  // stop()s
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;

  // Sink mode, for a caller that already drains the RT queues on its own telemetry thread
  // (Executor's TelemetrySink, see dds_telemetry_sink.h): hands one event over to the
  // publisher thread through an internal queue. Never blocks, never allocates; a full
  // queue counts the event in status().events_lost. One calling thread at a time.
  void on_event(const TelemetryEvent& event) noexcept;
  void on_plan(const PlanEvent& plan) noexcept;

  // Starts the adit-telemetry thread (rt::RtThread: named, SCHED_OTHER, pinned to
  // cpu_core when possible; what was applied is in thread()).
  Status start();
  // Drains what is queued, publishes a last DeadlineStats_ and joins; idempotent.
  void stop();

  TelemetryStatus status() const noexcept;
  // Readers currently matched by the topic's writer (publication_matched.current_count),
  // or < 0 on error. Any thread.
  int32_t matched_readers(Topic topic) const noexcept;
  const DdsParticipant& participant() const noexcept { return participant_; }
  const rt::AppliedThread& thread() const noexcept { return thread_.applied(); }

 private:
  TelemetryPublisher(const TelemetryConfig& config, DdsParticipant participant,
                     std::vector<SpscQueue<TelemetryEvent>*> event_queues,
                     SpscQueue<PlanEvent>* plan_queue, PipelineCounters* counters);
  void run() noexcept;
  bool drain() noexcept;  // true if anything was drained
  void handle(const TelemetryEvent& event) noexcept;
  void publish_plan(const PlanEvent& plan) noexcept;
  void publish_stats(int64_t window_ns) noexcept;
  void publish_stage_stats(int64_t window_ns, const WindowSummary& w) noexcept;
  void write(dds_entity_t writer, const void* sample, std::atomic<uint64_t>& written) noexcept;

  TelemetryConfig config_;
  DdsParticipant participant_;
  std::vector<SpscQueue<TelemetryEvent>*> event_queues_;
  SpscQueue<PlanEvent>* plan_queue_;
  PipelineCounters* counters_;
  SpscQueue<TelemetryEvent> sink_events_;
  SpscQueue<PlanEvent> sink_plans_;
  std::atomic<uint64_t> sink_lost_{0};
  dds_entity_t stats_writer_ = 0, miss_writer_ = 0, plan_writer_ = 0, stage_stats_writer_ = 0;
  bool shm_ = false;
  WindowStats window_;
  // Own totals, used when no PipelineCounters are given.
  uint64_t own_frames_ = 0, own_completed_ = 0, own_misses_ = 0, own_drops_ = 0;
  int64_t mono_to_real_ns_ = 0;  // CLOCK_REALTIME - CLOCK_MONOTONIC at start

  rt::RtThread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> roudi_lost_{false};
  std::atomic<uint64_t> events_{0}, plans_{0};
  std::atomic<uint64_t> stats_written_{0}, misses_written_{0}, plans_written_{0}, stage_stats_written_{0};
  std::atomic<uint64_t> write_failures_{0}, window_truncated_{0};
};

}  // namespace adit::dds
