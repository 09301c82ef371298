#include "runtime/executor.h"

#include <array>
#include <atomic>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "memory/frame_ring.h"
#include "memory/spsc_queue.h"
#include "platform/rt/alloc_counter.h"
#include "platform/rt/clock.h"
#include "platform/rt/memory_lock.h"
#include "platform/rt/rt_thread.h"
#include "runtime/esdt_chunks.h"
#include "runtime/fork_join.h"
#include "runtime/latency_histogram.h"
#include "runtime/pipeline_stages.h"
#include "runtime/pipeline_counters.h"
#include "runtime/plan_frame.h"

namespace adit {
namespace {

constexpr std::size_t kStages = static_cast<std::size_t>(kStageCount);
constexpr std::size_t kRtThreads = kStages + 1;  // release + stages; queue index = cursor index

int64_t ms_to_ns(double ms) noexcept { return static_cast<int64_t>(std::llround(ms * 1e6)); }

std::size_t index_of(StageId s) noexcept { return static_cast<std::size_t>(s); }

// A counter with one writing thread, on its own cache line, readable from anywhere.
struct alignas(kCacheLine) Counter {
  std::atomic<uint64_t> value{0};
  void add(uint64_t n = 1) noexcept {
    value.store(value.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
  uint64_t get() const noexcept { return value.load(std::memory_order_relaxed); }
};

}  // namespace

struct Executor::Impl {
  Impl(const PipelineConfig& c, FrameSource& src, TelemetrySink* snk, PipelineStages stages)
      : config(c), source(src), sink(snk), threshold(std::move(stages.threshold)),
        esdt(std::move(stages.esdt)), endpoint(std::move(stages.endpoint)),
        astar(std::move(stages.astar)), esdt_chunks(esdt),
        ring(c.slots, kStages,
             [&c](std::size_t) { return FrameSlot(c.max_shape(), c.path_capacity()); }),
        plans(c.plan_queue_capacity) {
    for (auto& q : events) q = std::make_unique<SpscQueue<TelemetryEvent>>(c.telemetry_queue_capacity);
    period_ns = ms_to_ns(c.period_ms);
    deadline_ns = ms_to_ns(c.deadline_ms);
    budget_ns[index_of(StageId::kThreshold)] = ms_to_ns(c.budgets_ms.threshold_ms);
    budget_ns[index_of(StageId::kEsdt)] = ms_to_ns(c.budgets_ms.esdt_ms);
    budget_ns[index_of(StageId::kEndpoint)] = ms_to_ns(c.budgets_ms.endpoint_ms);
    budget_ns[index_of(StageId::kAstar)] = ms_to_ns(c.budgets_ms.astar_ms);
    for (const FaultInjection& f : c.inject_overruns) {
      faults[index_of(f.stage)] = f;
      fault_ns[index_of(f.stage)] = ms_to_ns(f.extra_ms);
    }
  }

  void release_loop() noexcept;
  void stage_loop(StageId stage) noexcept;
  void telemetry_loop() noexcept;
  void run_stage(StageId stage, FrameSlot& slot) noexcept;
  void finish_frame(FrameSlot& slot) noexcept;
  void push(std::size_t queue, const TelemetryEvent& e) noexcept {
    push_or_count_lost(*events[queue], e, counters);
  }
  TelemetryEvent event_for(const FrameSlot& slot, TelemetryKind kind, StageId stage) const noexcept;

  PipelineConfig config;
  FrameSource& source;
  TelemetrySink* sink;
  ThresholdStage threshold;
  EsdtStage esdt;
  EndpointStage endpoint;
  AstarStage astar;
  EsdtChunks esdt_chunks;  // refers to esdt (a member above: same lifetime)
  ForkJoin esdt_split;     // the ESDT helper thread, when threads.esdt_helper_enabled
  FrameRing<FrameSlot> ring;
  std::array<std::unique_ptr<SpscQueue<TelemetryEvent>>, kRtThreads> events;
  SpscQueue<PlanEvent> plans;
  PlanEvent plan_scratch{};            // A* thread only: built here, copied into the queue
  PlanEvent plan_scratch_telemetry{};  // telemetry thread only
  int64_t endpoint_previous_release_ns = 0;  // end-point thread only

  std::array<LatencyHistogram, kStages> stage_hist;
  LatencyHistogram frame_hist;
  LatencyHistogram jitter_hist;

  PipelineCounters counters;                     // frames/drops: release; the rest: A*
  std::array<Counter, kStages> misses_by_stage;  // A* thread
  std::array<Counter, kStages> overruns;         // each stage thread its own
  std::array<Counter, 8> plan_status;            // A* thread, per AstarStatus
  std::array<Counter, 4> endpoint_status;        // A* thread, per EndpointStatus
  std::atomic<uint64_t> heap_allocs{0};          // summed by the RT threads as they end

  int64_t period_ns = 0;
  int64_t deadline_ns = 0;
  std::array<int64_t, kStages> budget_ns{};
  std::array<FaultInjection, kStages> faults{};
  std::array<int64_t, kStages> fault_ns{};

  int64_t t0_ns = 0;  // release thread only: time of release 0
  uint64_t max_frames = 0;
  std::atomic<bool> stop{false};
  std::atomic<int> rt_running{0};
  bool started = false;
  bool joined = false;
  bool memory_locked = false;
  rt::RtThread release_thread;
  std::array<rt::RtThread, kStages> stage_threads;
  rt::RtThread telemetry_thread;
};

// ---------------------------------------------------------------------------------------
// Release: absolute schedule, never blocks on the stages.
void Executor::Impl::release_loop() noexcept {
  const uint64_t allocs_at_start = rt::thread_heap_allocations();
  // The schedule starts here, once this thread is set up (its stack prefaulted and, with
  // mlockall, locked), so that start-up does not show as jitter of the first release.
  t0_ns = rt::now_ns() + rt::kNsPerMs;
  uint64_t seq = 0;
  for (uint64_t n = 0; max_frames == 0 || n < max_frames; ++n) {
    if (stop.load(std::memory_order_relaxed)) break;
    const int64_t scheduled = t0_ns + static_cast<int64_t>(n) * period_ns;
    rt::sleep_until_ns(scheduled);
    if (stop.load(std::memory_order_relaxed)) break;
    const int64_t actual = rt::now_ns();
    jitter_hist.record(actual - scheduled);
    PipelineCounters::add(counters.frames);
    if (!ring.can_claim(seq)) {
      PipelineCounters::add(counters.drops);
      TelemetryEvent e;
      e.kind = TelemetryKind::kFrameDropped;
      e.stage = StageId::kRelease;
      e.frame = n;
      e.release_ns = scheduled;
      e.jitter_ns = actual - scheduled;
      push(0, e);
      continue;
    }
    FrameSlot& slot = ring.slot(seq);
    slot.seq = seq;
    slot.frame_number = n;
    slot.scheduled_release_ns = scheduled;
    slot.actual_release_ns = actual;
    slot.flags = 0;
    slot.bad_reason = BadReason::kNone;
    slot.endpoint = EndpointResult{};
    slot.astar = AstarResult{};
    slot.path.count = 0;
    slot.goal_override = false;
    slot.stage_start_ns.fill(0);
    slot.stage_end_ns.fill(0);
    slot.stage_status.fill(0);
    if (!source.fill(slot, scheduled, n)) {
      slot.mark_bad(BadReason::kSource);
    } else if (slot.occupancy.shape() != slot.frame.shape || slot.frame.shape.empty() ||
               !slot.frame.shape.fits_in(slot.occupancy.capacity()) ||
               !(slot.frame.resolution_m > 0.0) || !std::isfinite(slot.frame.resolution_m)) {
      slot.mark_bad(BadReason::kShape);
    } else {
      slot.occupied.reshape(slot.frame.shape);
      slot.esdf_m.reshape(slot.frame.shape);
    }
    ring.publish(0, seq);
    ++seq;
  }
  ring.close(0);
  heap_allocs.fetch_add(rt::thread_heap_allocations() - allocs_at_start, std::memory_order_relaxed);
  rt_running.fetch_sub(1, std::memory_order_release);
}

// ---------------------------------------------------------------------------------------
// One stage on one slot. Bad frames are skipped (times are still recorded as ~0).
void Executor::Impl::run_stage(StageId stage, FrameSlot& slot) noexcept {
  switch (stage) {
    case StageId::kThreshold: {
      if (slot.bad()) break;
      const ThresholdResult r = threshold.step(slot.occupancy.view(), slot.occupied.view());
      slot.stage_status[index_of(stage)] = static_cast<uint8_t>(r.status);
      if (r.status != ThresholdStatus::kOk) slot.mark_bad(BadReason::kThreshold);
      break;
    }
    case StageId::kEsdt: {
      if (slot.bad()) break;
      // prepare + every chunk, shared with the helper thread when it runs (else all here).
      const EsdtStatus r = esdt.prepare(slot.occupied.view(), slot.frame.resolution_m, slot.esdf_m.view());
      // run() refuses only a task of more than ForkJoin::kMaxChunks chunks, which a frame of
      // at most 1024 voxels per edge never has; the ESDF would be unwritten, so bad then.
      const bool ran = r != EsdtStatus::kOk || esdt_split.run(esdt_chunks);
      slot.stage_status[index_of(stage)] = static_cast<uint8_t>(r);
      if (r != EsdtStatus::kOk || !ran) slot.mark_bad(BadReason::kEsdt);
      break;
    }
    case StageId::kEndpoint: {
      // The filter's dt is the release interval of the frames this stage actually saw.
      if (slot.bad()) break;
      const int64_t dt_ns = endpoint_previous_release_ns == 0
                                ? period_ns
                                : slot.scheduled_release_ns - endpoint_previous_release_ns;
      endpoint_previous_release_ns = slot.scheduled_release_ns;
      slot.endpoint = endpoint.step(slot.scan, slot.pose, static_cast<double>(dt_ns) * 1e-9);
      slot.stage_status[index_of(stage)] = static_cast<uint8_t>(slot.endpoint.status);
      if (slot.endpoint.status == EndpointStatus::kBadScan ||
          slot.endpoint.status == EndpointStatus::kBadPose) {
        slot.mark_bad(BadReason::kEndpoint);
      }
      break;
    }
    case StageId::kAstar: {
      if (slot.bad()) break;
      AstarBudget budget;
      budget.deadline_ns = slot.scheduled_release_ns + deadline_ns;
      budget.now_ns = &rt::now_ns;
      slot.astar = plan_frame(astar, slot, budget);
      slot.stage_status[index_of(stage)] = static_cast<uint8_t>(slot.astar.status);
      break;
    }
    case StageId::kRelease:
      break;
  }
}

TelemetryEvent Executor::Impl::event_for(const FrameSlot& slot, TelemetryKind kind,
                                         StageId stage) const noexcept {
  TelemetryEvent e;
  e.kind = kind;
  e.stage = stage;
  e.plan_status = static_cast<uint8_t>(slot.astar.status);
  e.endpoint_status = static_cast<uint8_t>(slot.endpoint.status);
  e.frame = slot.frame_number;
  e.release_ns = slot.scheduled_release_ns;
  e.jitter_ns = slot.actual_release_ns - slot.scheduled_release_ns;
  for (std::size_t i = 0; i < kStages; ++i) {
    e.stage_ns[i] = slot.stage_end_ns[i] - slot.stage_start_ns[i];
  }
  e.end_point_m[0] = static_cast<float>(slot.endpoint.filtered_m.x());
  e.end_point_m[1] = static_cast<float>(slot.endpoint.filtered_m.y());
  e.end_point_m[2] = static_cast<float>(slot.pose.position_m.z());
  e.path_voxels = slot.path.count;
  return e;
}

// On the A* thread after A*: the frame's one and only accounting.
void Executor::Impl::finish_frame(FrameSlot& slot) noexcept {
  constexpr std::size_t kQueue = kStages;  // the A* thread's queue
  if (slot.bad()) {
    PipelineCounters::add(counters.bad);
    push(kQueue, event_for(slot, TelemetryKind::kFrameBad, StageId::kRelease));
    return;
  }
  const auto plan = static_cast<std::size_t>(slot.astar.status);
  if (plan < plan_status.size()) plan_status[plan].add();
  const auto ep = static_cast<std::size_t>(slot.endpoint.status);
  if (ep < endpoint_status.size()) endpoint_status[ep].add();
  const int64_t end = slot.stage_end_ns[index_of(StageId::kAstar)];
  const int64_t latency = end - slot.scheduled_release_ns;
  frame_hist.record(latency);
  if (latency > deadline_ns) {
    slot.flags = static_cast<uint8_t>(slot.flags | kFrameLate);
    // Blame: the stage most over its budget; if none was over budget, the frame was
    // delayed upstream of its own work, so blame the stage whose end crossed the deadline.
    std::size_t culprit = kStages;
    int64_t worst = 0;
    for (std::size_t i = 0; i < kStages; ++i) {
      const int64_t over = (slot.stage_end_ns[i] - slot.stage_start_ns[i]) - budget_ns[i];
      if (over > worst) {
        worst = over;
        culprit = i;
      }
    }
    if (culprit == kStages) {
      const int64_t due = slot.scheduled_release_ns + deadline_ns;
      culprit = index_of(StageId::kAstar);
      for (std::size_t i = 0; i < kStages; ++i) {
        if (slot.stage_end_ns[i] > due) {
          culprit = i;
          break;
        }
      }
    }
    PipelineCounters::add(counters.misses);
    misses_by_stage[culprit].add();
    TelemetryEvent e = event_for(slot, TelemetryKind::kDeadlineMiss, static_cast<StageId>(culprit));
    e.latency_ns = latency;
    e.budget_ns = deadline_ns;
    push(kQueue, e);
  } else {
    PipelineCounters::add(counters.completed);
  }
  TelemetryEvent done = event_for(slot, TelemetryKind::kFrameDone, StageId::kAstar);
  done.latency_ns = latency;
  push(kQueue, done);

  PlanEvent& p = plan_scratch;
  p.frame = slot.frame_number;
  p.release_ns = slot.scheduled_release_ns;
  p.plan_status = static_cast<uint8_t>(slot.astar.status);
  p.endpoint_status = static_cast<uint8_t>(slot.endpoint.status);
  for (int k = 0; k < 3; ++k) p.vehicle_m[k] = static_cast<float>(slot.pose.position_m[k]);
  p.end_point_m[0] = done.end_point_m[0];
  p.end_point_m[1] = done.end_point_m[1];
  p.end_point_m[2] = done.end_point_m[2];
  const uint32_t count = slot.path.count;
  p.count = count < kPlanEventPoints ? count : kPlanEventPoints;
  for (uint32_t i = 0; i < p.count; ++i) {
    // Even subsampling that keeps both ends: i -> round(i * (count-1) / (points-1)).
    const uint64_t src = p.count <= 1 ? 0
                                      : (static_cast<uint64_t>(i) * (count - 1) + (p.count - 1) / 2) /
                                            (p.count - 1);
    const Eigen::Vector3d w = slot.frame.center_of(slot.path.voxels[src]);
    for (int k = 0; k < 3; ++k) p.points_m[i][k] = static_cast<float>(w[k]);
  }
  push_or_count_lost(plans, p, counters);
}

// ---------------------------------------------------------------------------------------
void Executor::Impl::stage_loop(StageId stage) noexcept {
  const uint64_t allocs_at_start = rt::thread_heap_allocations();
  const std::size_t i = index_of(stage);
  const std::size_t cursor = i + 1;
  for (uint64_t seq = 0;; ++seq) {
    if (!ring.wait_upstream(cursor, seq)) break;
    FrameSlot& slot = ring.slot(seq);
    const int64_t start = rt::now_ns();
    slot.stage_start_ns[i] = start;
    run_stage(stage, slot);
    if (faults[i].hits(slot.frame_number)) rt::busy_wait_until_ns(rt::now_ns() + fault_ns[i]);
    const int64_t end = rt::now_ns();
    slot.stage_end_ns[i] = end;
    const int64_t took = end - start;
    stage_hist[i].record(took);
    if (took > budget_ns[i]) {
      overruns[i].add();
      TelemetryEvent e = event_for(slot, TelemetryKind::kStageOverrun, stage);
      e.latency_ns = end - slot.scheduled_release_ns;
      e.budget_ns = budget_ns[i];
      push(cursor, e);
    }
    if (stage == StageId::kAstar) {
      finish_frame(slot);
      if (!slot.bad()) source.on_plan(slot);
    }
    ring.publish(cursor, seq);
  }
  ring.close(cursor);
  heap_allocs.fetch_add(rt::thread_heap_allocations() - allocs_at_start, std::memory_order_relaxed);
  rt_running.fetch_sub(1, std::memory_order_release);
}

// Normal priority: polls the queues every 10 ms and hands events to the sink. At 10 Hz a
// frame makes a handful of events, so a poll finds at most about one frame's worth (the
// queues hold telemetry_queue_capacity each) and the thread wakes 100 times a second.
void Executor::Impl::telemetry_loop() noexcept {
  TelemetryEvent e;
  for (;;) {
    // Read before draining: once it reads 0, every event pushed before is visible below.
    const bool last_round = rt_running.load(std::memory_order_acquire) == 0;
    for (auto& q : events) {
      while (q->try_pop(e)) {
        if (sink != nullptr) sink->on_event(e);
      }
    }
    while (plans.try_pop(plan_scratch_telemetry)) {
      if (sink != nullptr) sink->on_plan(plan_scratch_telemetry);
    }
    if (last_round) break;
    rt::sleep_until_ns(rt::now_ns() + 10 * rt::kNsPerMs);
  }
}

// ---------------------------------------------------------------------------------------
Expected<std::unique_ptr<Executor>> Executor::create(const PipelineConfig& config,
                                                     FrameSource& source, TelemetrySink* sink) {
  if (Status s = config.validate(); !s) return s.error();
  // One ESDT scratch set for the helper thread too.
  auto stages = PipelineStages::create(config, ForkJoin::kParticipants);
  if (!stages) return stages.error();
  auto impl = std::make_unique<Impl>(config, source, sink, std::move(*stages));
  return std::unique_ptr<Executor>(new Executor(std::move(impl)));
}

Executor::Executor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Executor::~Executor() {
  request_stop();
  join();
}

Status Executor::start(uint64_t max_frames) {
  Impl& m = *impl_;
  if (m.started) return make_error("executor: start() called twice");
  m.started = true;
  m.max_frames = max_frames;
  if (m.config.lock_memory) m.memory_locked = rt::lock_memory();
  m.rt_running.store(static_cast<int>(kRtThreads), std::memory_order_relaxed);

  const PipelineThreads& t = m.config.threads;
  // Telemetry first so that nothing queued is ever without a reader; then the stages
  // downstream-first, so every stage is waiting before its upstream can publish.
  Status s = m.telemetry_thread.start(t.telemetry, [&m] { m.telemetry_loop(); });
  if (s && t.esdt_helper_enabled) {
    const rt::ThreadConfig helper{"adit-esdt-help", t.esdt_helper_cpu, t.esdt.policy, t.esdt.priority};
    s = m.esdt_split.start(helper);
  }
  const std::array<std::pair<StageId, const rt::ThreadConfig*>, kStages> stages{{
      {StageId::kAstar, &t.astar},
      {StageId::kEndpoint, &t.endpoint},
      {StageId::kEsdt, &t.esdt},
      {StageId::kThreshold, &t.threshold},
  }};
  int started_rt = 0;
  for (const auto& [id, cfg] : stages) {
    if (!s) break;
    const StageId stage = id;
    s = m.stage_threads[index_of(stage)].start(*cfg, [&m, stage] { m.stage_loop(stage); });
    if (s) ++started_rt;
  }
  if (s) {
    s = m.release_thread.start(t.release, [&m] { m.release_loop(); });
    if (s) ++started_rt;
  }
  if (!s) {
    // Unwind: threads that never started will not decrement rt_running.
    m.rt_running.fetch_sub(static_cast<int>(kRtThreads) - started_rt);
    m.stop.store(true);
    m.ring.abort();
    join();
    return s;
  }
  return {};
}

void Executor::request_stop() noexcept { impl_->stop.store(true, std::memory_order_relaxed); }

void Executor::join() {
  Impl& m = *impl_;
  if (!m.started || m.joined) return;
  m.release_thread.join();
  for (auto& th : m.stage_threads) th.join();
  const bool helper = m.esdt_split.started();
  m.esdt_split.stop_and_join();  // after the ESDT thread: no run() is in progress
  if (helper) m.heap_allocs.fetch_add(m.esdt_split.helper_heap_allocs(), std::memory_order_relaxed);
  m.telemetry_thread.join();
  m.joined = true;
}

bool Executor::running() const noexcept {
  return impl_->started && impl_->rt_running.load(std::memory_order_acquire) > 0;
}

const PipelineConfig& Executor::config() const noexcept { return impl_->config; }

PipelineCounters& Executor::counters() noexcept { return impl_->counters; }

RunSummary Executor::summary() const {
  const Impl& m = *impl_;
  RunSummary s;
  s.frames = PipelineCounters::get(m.counters.frames);
  s.completed = PipelineCounters::get(m.counters.completed);
  s.misses = PipelineCounters::get(m.counters.misses);
  s.drops = PipelineCounters::get(m.counters.drops);
  s.bad = PipelineCounters::get(m.counters.bad);
  for (std::size_t i = 0; i < kStages; ++i) {
    s.misses_by_stage[i] = m.misses_by_stage[i].get();
    s.overruns[i] = m.overruns[i].get();
    s.stage_latency_ms[i] = summarize(m.stage_hist[i], 1e6);
  }
  s.events_lost = PipelineCounters::get(m.counters.events_lost);
  for (std::size_t i = 0; i < s.plan_status.size(); ++i) s.plan_status[i] = m.plan_status[i].get();
  for (std::size_t i = 0; i < s.endpoint_status.size(); ++i) {
    s.endpoint_status[i] = m.endpoint_status[i].get();
  }
  s.heap_allocs_after_start = m.heap_allocs.load(std::memory_order_relaxed);
  s.alloc_counting = rt::alloc_hooks_installed();
  s.memory_locked = m.memory_locked;
  s.period_ms = m.config.period_ms;
  s.deadline_ms = m.config.deadline_ms;
  s.resolution_m = m.config.resolution_m;
  s.frame_latency_ms = summarize(m.frame_hist, 1e6);
  s.jitter_us = summarize(m.jitter_hist, 1e3);
  if (m.started) {
    s.realtime = m.release_thread.applied().realtime;
    s.threads.push_back(m.release_thread.applied());
    for (StageId id : {StageId::kThreshold, StageId::kEsdt, StageId::kEndpoint, StageId::kAstar}) {
      const rt::AppliedThread& a = m.stage_threads[index_of(id)].applied();
      s.realtime = s.realtime && a.realtime;
      s.threads.push_back(a);
    }
    s.threads.push_back(m.telemetry_thread.applied());
  }
  return s;
}

}  // namespace adit
