#include "platform/dds/telemetry_publisher.h"

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "platform/dds/topics.h"

namespace adit::dds {
namespace {

int64_t now_ns(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}
float ns_to_ms(int64_t ns) noexcept { return static_cast<float>(static_cast<double>(ns) * 1e-6); }
uint64_t as_stamp(int64_t ns) noexcept { return ns < 0 ? 0 : static_cast<uint64_t>(ns); }

Status check_config(const TelemetryConfig& c) {
  auto bad = [](const char* field, double value, const char* range) {
    return make_error(std::string("telemetry config: ") + field + "=" + std::to_string(value) +
                      ": expected " + range);
  };
  if (!(c.period_ms > 0.0f && c.period_ms <= 3.6e6f)) return bad("period_ms", double{c.period_ms}, "(0, 3600000]");
  if (!(c.window_s > 0.0f && c.window_s <= 3600.0f)) return bad("window_s", double{c.window_s}, "(0, 3600]");
  if (!(c.poll_ms > 0.0f && c.poll_ms <= 1000.0f)) return bad("poll_ms", double{c.poll_ms}, "(0, 1000]");
  if (!(c.roudi_check_s > 0.0f && c.roudi_check_s <= 3600.0f)) return bad("roudi_check_s", double{c.roudi_check_s}, "(0, 3600]");
  if (!(c.deadline_ms >= 0.0f && c.deadline_ms <= 3.6e6f)) return bad("deadline_ms", double{c.deadline_ms}, "0 (= period) or (0, 3600000]");
  if (c.sink_queue_capacity < 16 || c.sink_queue_capacity > (1u << 20)) return bad("sink_queue_capacity", c.sink_queue_capacity, "16..1048576");
  if (c.max_frames_per_window == 0 || c.max_frames_per_window > (1u << 24)) return bad("max_frames_per_window", c.max_frames_per_window, "1..16777216");
  if (c.cpu_core < -1 || c.cpu_core >= CPU_SETSIZE) return bad("cpu_core", c.cpu_core, "-1 or a CPU number");
  return {};
}

}  // namespace

const char* transport_name(bool shm) noexcept { return shm ? "shm" : "udp"; }

Expected<std::unique_ptr<TelemetryPublisher>> TelemetryPublisher::create(
    const TelemetryConfig& config, std::vector<SpscQueue<TelemetryEvent>*> event_queues,
    SpscQueue<PlanEvent>* plan_queue, PipelineCounters* counters) {
  if (Status ok = check_config(config); !ok) return ok.error();
  for (const auto* q : event_queues) {
    if (q == nullptr) return make_error("telemetry: null event queue");
  }
  Expected<DdsParticipant> participant = DdsParticipant::open(config.domain);
  if (!participant) return participant.error();
  std::unique_ptr<TelemetryPublisher> p(new TelemetryPublisher(
      config, std::move(participant.value()), std::move(event_queues), plan_queue, counters));

  const dds_entity_t pp = p->participant_.handle();
  dds_entity_t* writers[kTopicCount] = {&p->stats_writer_, &p->miss_writer_, &p->plan_writer_,
                                        &p->stage_stats_writer_};
  bool all_shm = true;
  for (int i = 0; i < kTopicCount; ++i) {
    const auto topic_id = static_cast<Topic>(i);
    const dds_entity_t topic = create_topic(pp, topic_id, config.ros_namespace);
    if (topic < 0) {
      return make_error("DDS topic " + topic_name(topic_id, config.ros_namespace) +
                        ": dds_create_topic failed: " + dds_strretcode(topic));
    }
    dds_qos_t* qos = create_topic_qos(topic_id);
    const dds_entity_t w = dds_create_writer(pp, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (w < 0) {
      return make_error("DDS topic " + topic_name(topic_id, config.ros_namespace) +
                        ": dds_create_writer failed: " + dds_strretcode(w));
    }
    *writers[i] = w;
    all_shm = all_shm && dds_is_shared_memory_available(w);
  }
  p->shm_ = all_shm;
  if (config.domain.log) {
    std::fprintf(stderr, "adit-telemetry: publishing on domain %d, transport %s%s\n",
                 p->participant_.domain_id(), transport_name(p->shm_),
                 p->participant_.shm_configured() && !p->shm_
                     ? " (shared memory configured but not usable by these writers)"
                     : "");
  }
  return p;
}

TelemetryPublisher::TelemetryPublisher(const TelemetryConfig& config, DdsParticipant participant,
                                       std::vector<SpscQueue<TelemetryEvent>*> event_queues,
                                       SpscQueue<PlanEvent>* plan_queue,
                                       PipelineCounters* counters)
    : config_(config),
      participant_(std::move(participant)),
      event_queues_(std::move(event_queues)),
      plan_queue_(plan_queue),
      counters_(counters),
      sink_events_(config.sink_queue_capacity),
      sink_plans_(std::max<uint32_t>(config.sink_queue_capacity / 16, 4)),
      window_(config.max_frames_per_window) {}

void TelemetryPublisher::on_event(const TelemetryEvent& event) noexcept {
  if (!sink_events_.try_push(event)) sink_lost_.fetch_add(1, std::memory_order_relaxed);
}

void TelemetryPublisher::on_plan(const PlanEvent& plan) noexcept {
  if (!sink_plans_.try_push(plan)) sink_lost_.fetch_add(1, std::memory_order_relaxed);
}

TelemetryPublisher::~TelemetryPublisher() {
  stop();
  participant_.close();
}

Status TelemetryPublisher::start() {
  if (thread_.joinable()) return make_error("telemetry: already started");
  mono_to_real_ns_ = now_ns(CLOCK_REALTIME) - now_ns(CLOCK_MONOTONIC);
  running_.store(true, std::memory_order_release);
  rt::ThreadConfig tc{"adit-telemetry", config_.cpu_core, rt::SchedPolicy::kOther, 0};
  Status started = thread_.start(tc, [this] { run(); });
  if (!started) running_.store(false, std::memory_order_release);
  return started;
}

void TelemetryPublisher::stop() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

TelemetryStatus TelemetryPublisher::status() const noexcept {
  TelemetryStatus s;
  s.shm = shm_;
  s.roudi_lost = roudi_lost_.load(std::memory_order_relaxed);
  s.source = participant_.source();
  s.domain_id = participant_.domain_id();
  s.events = events_.load(std::memory_order_relaxed);
  s.plans = plans_.load(std::memory_order_relaxed);
  s.stats_written = stats_written_.load(std::memory_order_relaxed);
  s.misses_written = misses_written_.load(std::memory_order_relaxed);
  s.plans_written = plans_written_.load(std::memory_order_relaxed);
  s.stage_stats_written = stage_stats_written_.load(std::memory_order_relaxed);
  s.write_failures = write_failures_.load(std::memory_order_relaxed);
  s.events_lost = (counters_ ? PipelineCounters::get(counters_->events_lost) : 0) +
                  sink_lost_.load(std::memory_order_relaxed);
  s.window_truncated = window_truncated_.load(std::memory_order_relaxed);
  return s;
}

int32_t TelemetryPublisher::matched_readers(Topic topic) const noexcept {
  const dds_entity_t w = topic == Topic::kDeadlineStats ? stats_writer_
                         : topic == Topic::kDeadlineMiss ? miss_writer_
                         : topic == Topic::kStageStats   ? stage_stats_writer_
                                                         : plan_writer_;
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(w, &st) != DDS_RETCODE_OK) return -1;
  return static_cast<int32_t>(st.current_count);
}

void TelemetryPublisher::run() noexcept {
  const auto window_ns = static_cast<int64_t>(static_cast<double>(config_.window_s) * 1e9);
  const auto check_ns = static_cast<int64_t>(static_cast<double>(config_.roudi_check_s) * 1e9);
  const auto poll_ns = static_cast<long>(static_cast<double>(config_.poll_ms) * 1e6);
  int64_t window_start = now_ns(CLOCK_MONOTONIC);
  int64_t next_check = window_start + check_ns;
  while (running_.load(std::memory_order_acquire)) {
    const bool busy = drain();
    const int64_t now = now_ns(CLOCK_MONOTONIC);
    if (now - window_start >= window_ns) {
      publish_stats(now - window_start);
      window_start = now;
    }
    if (shm_ && now >= next_check) {
      next_check = now + check_ns;
      if (!roudi_lost_.load(std::memory_order_relaxed) && !roudi_alive()) {
        roudi_lost_.store(true, std::memory_order_relaxed);
        std::fprintf(stderr, "adit-telemetry: RouDi is gone: keeping the existing shared-memory "
                             "endpoints; new DDS processes will wait for a RouDi\n");
      }
    }
    if (!busy) {
      const timespec ts{0, poll_ns};
      nanosleep(&ts, nullptr);
    }
  }
  while (drain()) {
  }
  publish_stats(now_ns(CLOCK_MONOTONIC) - window_start);
}

bool TelemetryPublisher::drain() noexcept {
  bool any = false;
  TelemetryEvent event;
  for (SpscQueue<TelemetryEvent>* q : event_queues_) {
    // Bounded per pass, so that one busy queue cannot starve the stats window.
    for (int i = 0; i < 1024 && q->try_pop(event); ++i) {
      handle(event);
      any = true;
    }
  }
  for (int i = 0; i < 1024 && sink_events_.try_pop(event); ++i) {
    handle(event);
    any = true;
  }
  PlanEvent plan;
  for (SpscQueue<PlanEvent>* q : {plan_queue_, &sink_plans_}) {
    for (int i = 0; q != nullptr && i < 64 && q->try_pop(plan); ++i) {
      publish_plan(plan);
      any = true;
    }
  }
  return any;
}

void TelemetryPublisher::handle(const TelemetryEvent& e) noexcept {
  events_.fetch_add(1, std::memory_order_relaxed);
  window_.add(e);
  const float deadline_ms = config_.deadline_ms > 0.0f ? config_.deadline_ms : config_.period_ms;
  const auto deadline_ns = static_cast<int64_t>(static_cast<double>(deadline_ms) * 1e6);
  switch (e.kind) {
    case TelemetryKind::kFrameDone:
      ++own_frames_;
      if (e.latency_ns <= deadline_ns) ++own_completed_;
      return;
    case TelemetryKind::kFrameBad:
      ++own_frames_;
      return;
    case TelemetryKind::kStageOverrun:
    case TelemetryKind::kExploreStep:
      return;
    case TelemetryKind::kDeadlineMiss:
      ++own_misses_;
      break;
    case TelemetryKind::kFrameDropped:
      ++own_frames_;
      ++own_drops_;
      break;
  }
  adit_msg_dds__DeadlineMiss_ m{};
  // Time of detection: release + latency, on the wall clock like the stats' stamps.
  m.stamp_ns = as_stamp(e.release_ns + e.latency_ns + mono_to_real_ns_);
  m.frame = e.frame;
  m.stage = static_cast<uint8_t>(e.stage);
  m.latency_ms = ns_to_ms(e.latency_ns < 0 ? 0 : e.latency_ns);
  m.budget_ms = ns_to_ms(e.budget_ns < 0 ? 0 : e.budget_ns);
  write(miss_writer_, &m, misses_written_);
}

void TelemetryPublisher::publish_plan(const PlanEvent& plan) noexcept {
  plans_.fetch_add(1, std::memory_order_relaxed);
  adit_msg_dds__Plan_ s{};
  s.stamp_ns = as_stamp(plan.release_ns + mono_to_real_ns_);
  s.frame = plan.frame;
  s.plan_status = plan.plan_status;
  s.endpoint_status = plan.endpoint_status;
  std::memcpy(s.vehicle_m, plan.vehicle_m, sizeof s.vehicle_m);
  std::memcpy(s.end_point_m, plan.end_point_m, sizeof s.end_point_m);
  s.count = plan.count > kPlanEventPoints ? kPlanEventPoints : plan.count;
  static_assert(sizeof s.points_m == sizeof plan.points_m, "Plan_ matches PlanEvent");
  std::memcpy(s.points_m, plan.points_m, sizeof s.points_m);
  write(plan_writer_, &s, plans_written_);
}

void TelemetryPublisher::publish_stats(int64_t window_ns) noexcept {
  const WindowSummary w = window_.summarize();
  window_truncated_.store(window_.truncated(), std::memory_order_relaxed);
  window_.reset();
  adit_msg_dds__DeadlineStats_ s{};
  s.stamp_ns = as_stamp(now_ns(CLOCK_REALTIME));
  if (counters_ != nullptr) {
    s.frames = PipelineCounters::get(counters_->frames);
    s.completed = PipelineCounters::get(counters_->completed);
    s.misses = PipelineCounters::get(counters_->misses);
    s.drops = PipelineCounters::get(counters_->drops);
  } else {
    s.frames = own_frames_;
    s.completed = own_completed_;
    s.misses = own_misses_;
    s.drops = own_drops_;
  }
  s.period_ms = config_.period_ms;
  s.window_s = static_cast<float>(static_cast<double>(window_ns) * 1e-9);
  s.latency_p50_ms = w.latency_p50_ms;
  s.latency_p99_ms = w.latency_p99_ms;
  s.latency_max_ms = w.latency_max_ms;
  s.jitter_p99_us = w.jitter_p99_us;
  s.jitter_max_us = w.jitter_max_us;
  // The wire keeps the first version's four stages by their StageId (0 threshold .. 3 A*).
  for (uint32_t wire = 0; wire < 4; ++wire) {
    const std::size_t at = stage_position_of_wire(wire);
    s.stage_max_ms[wire] = at < kFrameStageCount ? w.stage_max_ms[at] : 0.0F;
  }
  write(stats_writer_, &s, stats_written_);
  publish_stage_stats(window_ns, w);
}

void TelemetryPublisher::publish_stage_stats(int64_t window_ns, const WindowSummary& w) noexcept {
  static_assert(kFrameStageCount + 1 <= kStageStatsEntries, "StageStats_ holds every stage");
  adit_msg_dds__StageStats_ s{};
  s.stamp_ns = as_stamp(now_ns(CLOCK_REALTIME));
  s.window_s = static_cast<float>(static_cast<double>(window_ns) * 1e-9);
  s.count = static_cast<uint32_t>(kFrameStageCount + 1);
  for (std::size_t i = 0; i <= kFrameStageCount; ++i) {
    const StageInfo& info = i < kFrameStageCount ? kFrameStages[i] : kExploreStage;
    adit_msg_dds__StageFigure_& f = s.stages[i];
    std::snprintf(f.name, sizeof f.name, "%s", info.name);
    f.stage = static_cast<uint8_t>(info.id);
    f.runs = w.stages[i].runs;
    f.p50_ms = w.stages[i].p50_ms;
    f.p99_ms = w.stages[i].p99_ms;
    f.max_ms = w.stages[i].max_ms;
    f.overruns = w.stages[i].overruns;
    f.budget_ms = config_.stage_budget_ms[i];
  }
  write(stage_stats_writer_, &s, stage_stats_written_);
}

void TelemetryPublisher::write(dds_entity_t writer, const void* sample,
                               std::atomic<uint64_t>& written) noexcept {
  if (dds_write(writer, sample) == DDS_RETCODE_OK) {
    written.fetch_add(1, std::memory_order_relaxed);
  } else {
    write_failures_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace adit::dds
