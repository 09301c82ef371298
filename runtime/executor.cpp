#include "runtime/executor.h"

#include <array>
#include <atomic>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "memory/frame_ring.h"
#include "memory/latest_value.h"
#include "memory/spsc_queue.h"
#include "platform/rt/alloc_counter.h"
#include "platform/rt/clock.h"
#include "platform/rt/memory_lock.h"
#include "platform/rt/rt_thread.h"
#include "runtime/esdt_chunks.h"
#include "runtime/explore_step.h"
#include "runtime/fork_join.h"
#include "runtime/frame_step.h"
#include "runtime/latency_histogram.h"
#include "runtime/pipeline_stages.h"

namespace adit {
namespace {

constexpr std::size_t kStages = kFrameStageCount;
// Event queues: 0 release, 1..kStages the frame stages (queue index = ring cursor
// index), then the explorer.
constexpr std::size_t kExploreQueue = kStages + 1;
constexpr std::size_t kQueues = kStages + 2;
constexpr std::size_t kAstarPosition = stage_position(StageId::kAstar);
static_assert(kAstarPosition + 1 == kStages, "A* is the last frame stage");
// The explorer polls for a new frame this often (normal priority, off the RT core).
constexpr int64_t kExplorePollNs = 2 * rt::kNsPerMs;

int64_t ms_to_ns(double ms) noexcept { return static_cast<int64_t>(std::llround(ms * 1e6)); }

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
  Impl(const PipelineConfig& c, FrameSource& src, PlanSink* plan_sink, TelemetrySink* snk,
       PipelineStages st, std::optional<ExploreStep> ex)
      : config(c), source(src), plans_out(plan_sink), sink(snk), stages(std::move(st)),
        explore(std::move(ex)), esdt_chunks(stages.esdt),
        ring(c.slots, kStages,
             [&c](std::size_t) { return FrameSlot(c.max_shape(), c.path_capacity()); }),
        plans(c.plan_queue_capacity) {
    for (auto& q : events) q = std::make_unique<SpscQueue<TelemetryEvent>>(c.telemetry_queue_capacity);
    if (explore) {
      explore_outcome = explore->outcome_prototype();
      explore_input = std::make_unique<LatestValue<ExploreInputRecord>>();
      explore_goal = std::make_unique<LatestValue<ExplorerGoal>>();
    }
    period_ns = ms_to_ns(c.period_ms);
    deadline_ns = ms_to_ns(c.deadline_ms);
    for (std::size_t i = 0; i < kStages; ++i) budget_ns[i] = ms_to_ns(c.budgets_ms.stage_ms[i]);
    explore_budget_ns = ms_to_ns(c.budgets_ms.explore_ms);
    for (const FaultInjection& f : c.inject_overruns) {
      const std::size_t i = stage_position(f.stage);
      faults[i] = f;
      fault_ns[i] = ms_to_ns(f.extra_ms);
    }
    step_state.now_ns = &rt::now_ns;
    step_state.deadline_ns = deadline_ns;
  }

  void release_loop() noexcept;
  void stage_loop(std::size_t position) noexcept;
  void explore_loop() noexcept;
  void telemetry_loop() noexcept;
  void finish_frame(FrameSlot& slot) noexcept;
  void push(std::size_t queue, const TelemetryEvent& e) noexcept {
    push_or_count_lost(*events[queue], e, counters);
  }
  TelemetryEvent event_for(const FrameSlot& slot, TelemetryKind kind, StageId stage) const noexcept;

  PipelineConfig config;
  FrameSource& source;
  PlanSink* plans_out;
  TelemetrySink* sink;
  PipelineStages stages;
  std::optional<ExploreStep> explore;
  EsdtChunks esdt_chunks;  // refers to stages.esdt (a member above: same lifetime)
  ForkJoin esdt_split;     // the ESDT helper thread, when threads.esdt_helper_enabled
  FrameStepState step_state;  // each field used by its own stage's thread
  MapSample map_sample{};     // the map thread's copy of a backlog scan (FrameSource::take_unmapped)
  FrameRing<FrameSlot> ring;
  std::array<std::unique_ptr<SpscQueue<TelemetryEvent>>, kQueues> events;
  SpscQueue<PlanEvent> plans;
  PlanEvent plan_scratch{};            // A* thread only: built here, copied into the queue
  PlanEvent plan_scratch_telemetry{};  // telemetry thread only
  // A* -> explorer (the finished frame) and explorer -> release (the next goal).
  std::unique_ptr<LatestValue<ExploreInputRecord>> explore_input;
  std::unique_ptr<LatestValue<ExplorerGoal>> explore_goal;
  ExploreOutcome explore_outcome;      // explorer thread only
  std::atomic<bool> astar_done{false}; // the A* thread has left: nothing more for the explorer

  std::array<LatencyHistogram, kStages> stage_hist;
  std::array<LatencyHistogram, kStages> deferred_hist;  // work after the hand-off (frame_step.h)
  LatencyHistogram explore_hist;
  LatencyHistogram frame_hist;
  LatencyHistogram jitter_hist;
  LatencyHistogram astar_expansions_hist;  // A* thread: expansions of each good frame

  PipelineCounters counters;                     // frames/drops: release; the rest: A*
  std::array<Counter, kStages> misses_by_stage;  // A* thread
  std::array<Counter, kStages> overruns;         // each stage thread its own
  Counter explore_overruns;                      // explorer thread
  std::array<Counter, 8> plan_status;            // A* thread, per AstarStatus
  std::array<Counter, 4> endpoint_status;        // A* thread, per EndpointStatus
  Counter map_full_frames;                       // A* thread
  std::atomic<uint64_t> heap_allocs{0};          // summed by the RT threads as they end

  int64_t period_ns = 0;
  int64_t deadline_ns = 0;
  std::array<int64_t, kStages> budget_ns{};
  int64_t explore_budget_ns = 0;
  std::array<FaultInjection, kStages> faults{};
  std::array<int64_t, kStages> fault_ns{};

  int64_t t0_ns = 0;  // release thread only: time of release 0
  uint64_t max_frames = 0;
  std::atomic<bool> stop{false};
  std::atomic<int> rt_running{0};  // release, stages and explorer still in their loops
  bool started = false;
  bool joined = false;
  bool memory_locked = false;
  rt::RtThread release_thread;
  std::array<rt::RtThread, kStages> stage_threads;
  rt::RtThread explore_thread;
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
    slot.reset(seq, n, scheduled, actual);
    if (!source.take_latest(scheduled, slot.sample_stamp_ns, slot.pose, slot.scan)) {
      slot.mark_bad(BadReason::kSource);
    }
    if (explore_goal) {
      explore_goal->take();
      if (explore_goal->has_value() && explore_goal->front().goal_override) {
        const Eigen::Vector2d g = explore_goal->front().goal_m;
        slot.goal_override = true;
        slot.goal_override_m = Eigen::Vector3d(g.x(), g.y(), slot.pose.position_m.z());
      }
    }
    ring.publish(0, seq);
    ++seq;
  }
  ring.close(0);
  heap_allocs.fetch_add(rt::thread_heap_allocations() - allocs_at_start, std::memory_order_relaxed);
  rt_running.fetch_sub(1, std::memory_order_release);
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
    if (slot.mapping.status == MappingStatus::kMapFull) map_full_frames.add();
    push(kQueue, event_for(slot, TelemetryKind::kFrameBad, StageId::kRelease));
    return;
  }
  const auto plan = static_cast<std::size_t>(slot.astar.status);
  if (plan < plan_status.size()) plan_status[plan].add();
  astar_expansions_hist.record(slot.astar.expansions);
  const auto ep = static_cast<std::size_t>(slot.endpoint.status);
  if (ep < endpoint_status.size()) endpoint_status[ep].add();
  const int64_t end = slot.stage_end_ns[kAstarPosition];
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
      culprit = kAstarPosition;
      for (std::size_t i = 0; i < kStages; ++i) {
        if (slot.stage_end_ns[i] > due) {
          culprit = i;
          break;
        }
      }
    }
    PipelineCounters::add(counters.misses);
    misses_by_stage[culprit].add();
    TelemetryEvent e = event_for(slot, TelemetryKind::kDeadlineMiss, kFrameStages[culprit].id);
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
void Executor::Impl::stage_loop(std::size_t i) noexcept {
  const uint64_t allocs_at_start = rt::thread_heap_allocations();
  const std::size_t cursor = i + 1;
  const StageId stage = kFrameStages[i].id;
  for (uint64_t seq = 0;; ++seq) {
    if (!ring.wait_upstream(cursor, seq)) break;
    FrameSlot& slot = ring.slot(seq);
    const int64_t start = rt::now_ns();
    slot.stage_start_ns[i] = start;
    run_frame_stage(i, stages, slot, step_state);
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
    if (i == kAstarPosition) {
      finish_frame(slot);
      if (plans_out != nullptr) plans_out->on_plan(slot);
      // The explorer needs a pose and a scan: every frame the source gave one.
      if (explore_input && slot.bad_reason != BadReason::kSource) {
        record_for_explorer(slot, explore_input->back());
        explore_input->publish();
      }
    }
    ring.publish(cursor, seq);
    // Off the frame's path: the slot is downstream's now; the next frame waits for this.
    const int64_t deferred_start = rt::now_ns();
    if (run_deferred_stage_work(i, stages)) deferred_hist[i].record(rt::now_ns() - deferred_start);
  }
  ring.close(cursor);
  if (i == kAstarPosition) astar_done.store(true, std::memory_order_release);
  heap_allocs.fetch_add(rt::thread_heap_allocations() - allocs_at_start, std::memory_order_relaxed);
  rt_running.fetch_sub(1, std::memory_order_release);
}

// Normal priority, off the frame path: one explorer step per finished frame it sees (it
// skips frames when it falls behind: only the newest counts), its goal to the next
// release, its decision to the PlanSink.
void Executor::Impl::explore_loop() noexcept {
  const uint64_t allocs_at_start = rt::thread_heap_allocations();
  for (;;) {
    const bool last_round = astar_done.load(std::memory_order_acquire);
    if (explore_input->take()) {
      const ExploreInputRecord& in = explore_input->front();
      const int64_t start = rt::now_ns();
      explore->run(in, stages.map.map(), explore_outcome);
      ExplorerGoal& g = explore_goal->back();
      g.frame = explore_outcome.frame;
      g.goal_override = explore_outcome.goal_override;
      g.goal_m = explore_outcome.goal_m;
      explore_goal->publish();
      if (plans_out != nullptr) plans_out->on_explore(explore_outcome);
      const int64_t took = rt::now_ns() - start;
      explore_hist.record(took);
      TelemetryEvent e;
      e.kind = TelemetryKind::kExploreStep;
      e.stage = StageId::kExplore;
      e.frame = in.frame;
      e.latency_ns = took;
      e.budget_ns = explore_budget_ns;
      push(kExploreQueue, e);
      if (took > explore_budget_ns) explore_overruns.add();
      continue;
    }
    if (last_round) break;
    rt::sleep_until_ns(rt::now_ns() + kExplorePollNs);
  }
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
                                                     FrameSource& source, PlanSink* plans,
                                                     TelemetrySink* telemetry) {
  if (Status s = config.validate(); !s) return s.error();
  // One ESDT scratch set for the helper thread too.
  auto stages = PipelineStages::create(config, ForkJoin::kParticipants);
  if (!stages) return stages.error();
  std::optional<ExploreStep> explore;
  if (config.explore_enabled) {
    auto e = ExploreStep::create(config);
    if (!e) return e.error();
    explore.emplace(std::move(*e));
  }
  auto impl = std::make_unique<Impl>(config, source, plans, telemetry, std::move(*stages),
                                     std::move(explore));
  {  // The ESDT always runs through ForkJoin: without a helper thread it runs every chunk itself.
    impl->step_state.esdt_split = &impl->esdt_split;
    impl->step_state.esdt_chunks = &impl->esdt_chunks;
  }
  impl->step_state.map_backlog = &impl->source;
  impl->step_state.map_sample = &impl->map_sample;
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
  const bool with_explorer = m.explore.has_value();
  const int loops = static_cast<int>(1 + kStages) + (with_explorer ? 1 : 0);
  m.rt_running.store(loops, std::memory_order_relaxed);

  const PipelineThreads& t = m.config.threads;
  // Telemetry first so that nothing queued is ever without a reader; the explorer; then
  // the stages downstream-first, so every stage is waiting before its upstream can publish.
  Status s = m.telemetry_thread.start(t.telemetry, [&m] { m.telemetry_loop(); });
  if (s && t.esdt_helper_enabled) {
    const rt::ThreadConfig& esdt = t.stage(StageId::kEsdt);
    const rt::ThreadConfig helper{"adit-esdt-help", t.esdt_helper_cpu, esdt.policy, esdt.priority};
    s = m.esdt_split.start(helper);
  }
  int started_loops = 0;
  if (s && with_explorer) {
    s = m.explore_thread.start(t.explore, [&m] { m.explore_loop(); });
    if (s) ++started_loops;
  }
  for (std::size_t k = kStages; k-- > 0;) {
    if (!s) break;
    s = m.stage_threads[k].start(t.stages[k], [&m, k] { m.stage_loop(k); });
    if (s) ++started_loops;
  }
  if (s) {
    s = m.release_thread.start(t.release, [&m] { m.release_loop(); });
    if (s) ++started_loops;
  }
  if (!s) {
    // Unwind: threads that never started will not decrement rt_running.
    m.rt_running.fetch_sub(loops - started_loops);
    m.stop.store(true);
    m.ring.abort();
    m.astar_done.store(true);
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
  m.explore_thread.join();
  m.telemetry_thread.join();
  m.joined = true;
}

bool Executor::running() const noexcept {
  return impl_->started && impl_->rt_running.load(std::memory_order_acquire) > 0;
}

const PipelineConfig& Executor::config() const noexcept { return impl_->config; }

PipelineCounters& Executor::counters() noexcept { return impl_->counters; }

const OccupancyMap& Executor::map() const noexcept { return impl_->stages.map.map(); }

const Explorer* Executor::explorer() const noexcept {
  return impl_->explore ? &impl_->explore->explorer() : nullptr;
}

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
    s.deferred_ms[i] = summarize(m.deferred_hist[i], 1e6);
  }
  s.explore_latency_ms = summarize(m.explore_hist, 1e6);
  s.explore_steps = m.explore_hist.count();
  s.explore_overruns = m.explore_overruns.get();
  const OccupancyMap& map = m.stages.map.map();
  s.map_blocks_used = map.blocks_used();
  s.map_blocks_capacity = map.config().pool_blocks;
  s.map_cells_dropped = m.joined ? m.stages.map.cells_dropped() : 0;
  s.map_full_frames = m.map_full_frames.get();
  s.map_backlog_scans = m.step_state.backlog_scans_mapped;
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
  s.astar_expansions = summarize(m.astar_expansions_hist, 1.0);
  s.jitter_us = summarize(m.jitter_hist, 1e3);
  if (m.started) {
    s.realtime = m.release_thread.applied().realtime;
    s.threads.push_back(m.release_thread.applied());
    for (const rt::RtThread& th : m.stage_threads) {
      s.realtime = s.realtime && th.applied().realtime;
      s.threads.push_back(th.applied());
    }
    if (m.explore) s.threads.push_back(m.explore_thread.applied());
    s.threads.push_back(m.telemetry_thread.applied());
  }
  return s;
}

}  // namespace adit
