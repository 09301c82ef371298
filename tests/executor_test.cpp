// Executor: accounting (frames = completed + misses + drops + bad), bad frames, injected
// overruns causing misses and drops, clean stop, real-time fallback, config errors.
// Timing never decides pass/fail beyond generous margins: an injected 60 ms stall against
// a 40 ms deadline is a miss on any machine; on-time frames are only required to exist.
#include <gtest/gtest.h>

#include <csignal>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "platform/rt/rt_thread.h"
#include "runtime/executor.h"
#include "runtime/fault_injection.h"
#include "runtime/frame_source.h"
#include "runtime/pipeline_stages.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A vehicle at the origin with a wall 3.75 m ahead across part of the scan and no return
// elsewhere; the mapping stage makes the 20^3 frames (0.25 m voxels) from it. Every
// `bad_every`-th frame the source has no sample; every `bad_pose_every`-th frame it gives a
// non-finite pose (the mapping stage refuses it).
class TestSource final : public FrameSource {
 public:
  uint32_t bad_every = 0;
  uint32_t bad_pose_every = 0;
  std::atomic<uint64_t> filled{0};
  std::atomic<uint64_t> reported_bad{0};
  std::atomic<uint64_t> wrote_bad_pose{0};

  bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept override {
    const uint64_t frame = filled.fetch_add(1);
    if (bad_every != 0 && (frame + 1) % bad_every == 0) {
      reported_bad.fetch_add(1);
      return false;
    }
    stamp_ns = release_ns;
    pose.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
    pose.yaw_rad = 0.0;
    if (bad_pose_every != 0 && (frame + 1) % bad_pose_every == 0) {
      wrote_bad_pose.fetch_add(1);
      pose.position_m.x() = std::numeric_limits<double>::quiet_NaN();
    }
    scan.count = 1440;
    scan.angle_min_rad = -120.0 * kPi / 180.0;
    scan.angle_increment_rad = 240.0 / 1440.0 * kPi / 180.0;
    for (uint32_t b = 0; b < scan.count; ++b) {
      const bool wall = b >= 560 && b < 880;  // +-26 deg around ahead
      scan.ranges_m[b] = wall ? 3.75f : std::numeric_limits<float>::infinity();
    }
    return true;
  }
};

class RecordingSink final : public TelemetrySink {
 public:
  void on_event(const TelemetryEvent& e) override {
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_back(e);
  }
  void on_plan(const PlanEvent&) override { plans_.fetch_add(1); }
  std::vector<TelemetryEvent> events() {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_;
  }
  uint64_t plans() const { return plans_.load(); }

 private:
  std::mutex mutex_;
  std::vector<TelemetryEvent> events_;
  std::atomic<uint64_t> plans_{0};
};

PipelineConfig test_config(double period_ms, double deadline_ms) {
  PipelineConfig c;
  c.period_ms = period_ms;
  c.deadline_ms = deadline_ms;
  c.resolution_m = 0.25;
  c.local_map_size_m = 5.0;
  c.lock_memory = false;
  // Normal scheduling and no pinning: tests share the machine (busy-waits at FIFO
  // priority would starve everybody else on that core).
  c.threads.make_all_normal_unpinned();
  // The map at the frames' resolution and 5 m range: cheap enough for a 10 ms period under
  // ThreadSanitizer, where every atomic cell update is instrumented.
  c.map.band_floor_m = 0.0;
  c.map.band_ceiling_m = 2.0;
  c.map.resolution_m = 0.25;
  c.map.max_range_m = 5.0;
  c.map.no_return_free_m = 5.0;
  return c;
}

void expect_counts_add_up(const RunSummary& s) {
  EXPECT_EQ(s.frames, s.completed + s.misses + s.drops + s.bad)
      << "completed " << s.completed << " misses " << s.misses << " drops " << s.drops << " bad "
      << s.bad;
  uint64_t blamed = 0;
  for (uint64_t m : s.misses_by_stage) blamed += m;
  EXPECT_EQ(blamed, s.misses);
}

TEST(Executor, CountsAddUpOverAFixedNumberOfFrames) {
  TestSource source;
  RecordingSink sink;
  auto ex = Executor::create(test_config(10.0, 40.0), source, nullptr, &sink);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(60));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  EXPECT_EQ(s.frames, 60u);
  expect_counts_add_up(s);
  EXPECT_EQ(s.bad, 0u);
  EXPECT_GT(s.completed, 0u);
  EXPECT_EQ(source.filled.load(), s.frames - s.drops);
  EXPECT_EQ(s.frame_latency_ms.count, s.completed + s.misses);
  EXPECT_EQ(s.jitter_us.count, s.frames);
  for (const Percentiles& p : s.stage_latency_ms) EXPECT_EQ(p.count, s.frames - s.drops);
  // Work after the hand-off: the map's far cells, at most once a frame; no other stage has any.
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    if (kFrameStages[i].id == StageId::kMap) {
      EXPECT_LE(s.deferred_ms[i].count, s.frames - s.drops);
    } else {
      EXPECT_EQ(s.deferred_ms[i].count, 0u) << kFrameStages[i].name;
    }
  }
  EXPECT_FALSE(s.realtime);
  // release, the frame stages in pipeline order, the explorer, telemetry.
  ASSERT_EQ(s.threads.size(), kFrameStageCount + 3);
  EXPECT_EQ(s.threads[0].name, "adit-release");
  for (std::size_t i = 0; i < kFrameStageCount; ++i) EXPECT_EQ(s.threads[1 + i].name, kFrameStages[i].thread_name);
  EXPECT_EQ(s.threads[kFrameStageCount + 1].name, "adit-explore");
  EXPECT_EQ(s.threads[kFrameStageCount + 2].name, "adit-telemetry");
  EXPECT_GT(s.explore_steps, 0u);
  // Every released frame reached the sink once (done or bad), and good frames sent plans.
  uint64_t done = 0;
  for (const TelemetryEvent& e : sink.events()) done += e.kind == TelemetryKind::kFrameDone;
  EXPECT_EQ(done, s.completed + s.misses);
  EXPECT_LE(sink.plans(), s.completed + s.misses);  // fewer only if the plan queue overflowed
  EXPECT_GT(sink.plans(), 0u);
}

TEST(Executor, BadFramesAreCountedAndSkipped) {
  TestSource source;
  source.bad_every = 5;        // frames 4, 9, ...: the source says bad
  source.bad_pose_every = 7;  // frames 6, 13, ...: a NaN pose (the mapping stage refuses it)
  auto ex = Executor::create(test_config(10.0, 40.0), source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(70));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  expect_counts_add_up(s);
  EXPECT_EQ(s.bad, source.reported_bad.load() + source.wrote_bad_pose.load());
  EXPECT_GT(s.bad, 0u);
  EXPECT_GT(s.completed, 0u);  // the loop kept going
}

TEST(Executor, InjectedOverrunMissesExactlyThoseFramesThenRecovers) {
  TestSource source;
  RecordingSink sink;
  PipelineConfig c = test_config(20.0, 40.0);
  c.inject_overruns.push_back(*parse_fault_injection("esdt:10:60"));  // frames 9, 19, ...
  auto ex = Executor::create(c, source, nullptr, &sink);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(60));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  expect_counts_add_up(s);
  const uint64_t injected = 6;
  EXPECT_GE(s.misses, injected);
  EXPECT_GE(s.misses_by_stage[stage_position(StageId::kEsdt)], injected);
  EXPECT_GE(s.overruns[stage_position(StageId::kEsdt)], injected);
  // Each injected frame missed, blamed on ESDT; and some frame between two injections was
  // on time again.
  std::vector<int> outcome(60, 0);  // 1 done on time, 2 miss
  for (const TelemetryEvent& e : sink.events()) {
    if (e.frame >= outcome.size()) continue;
    if (e.kind == TelemetryKind::kDeadlineMiss) {
      outcome[e.frame] = 2;
      if ((e.frame + 1) % 10 == 0) {
        EXPECT_EQ(e.stage, StageId::kEsdt) << "frame " << e.frame;
      }
    } else if (e.kind == TelemetryKind::kFrameDone && outcome[e.frame] == 0) {
      outcome[e.frame] = 1;
    }
  }
  for (uint64_t f = 9; f < 60; f += 10) {
    EXPECT_EQ(outcome[f], 2) << "injected frame " << f << " was not a miss";
    bool recovered = false;
    for (uint64_t g = f + 1; g < f + 10 && g < 60; ++g) recovered = recovered || outcome[g] == 1;
    if (f + 1 < 60) {
      EXPECT_TRUE(recovered) << "no on-time frame after injected frame " << f;
    }
  }
}

TEST(Executor, LongOverrunWithTwoSlotsDropsAtReleaseAndNeverBlocks) {
  TestSource source;
  PipelineConfig c = test_config(20.0, 40.0);
  c.slots = 2;
  c.inject_overruns.push_back(*parse_fault_injection("astar:20:150"));  // frames 19, 39
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(50));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  EXPECT_EQ(s.frames, 50u);  // the release thread kept its schedule
  expect_counts_add_up(s);
  EXPECT_GE(s.drops, 2u);    // a 150 ms stall with 2 slots at 20 ms must drop
  EXPECT_GE(s.misses_by_stage[stage_position(StageId::kAstar)], 2u);
  EXPECT_GT(s.completed, 0u);
}

TEST(Executor, RequestStopEndsCleanly) {
  TestSource source;
  auto ex = Executor::create(test_config(10.0, 40.0), source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start());  // no frame limit
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_TRUE((*ex)->running());
  (*ex)->request_stop();
  (*ex)->join();
  EXPECT_FALSE((*ex)->running());
  const RunSummary s = (*ex)->summary();
  expect_counts_add_up(s);
  EXPECT_GT(s.frames, 0u);
}

std::atomic<Executor*> g_signalled_executor{nullptr};
extern "C" void stop_on_signal(int) {
  Executor* ex = g_signalled_executor.load();
  if (ex != nullptr) ex->request_stop();  // async-signal-safe: an atomic store
}

TEST(Executor, SigtermHandlerStopsCleanlyAndInFlightFramesFinish) {
  TestSource source;
  auto ex = Executor::create(test_config(10.0, 40.0), source);
  ASSERT_TRUE(ex) << ex.error().message;
  struct sigaction action {};
  struct sigaction previous {};
  action.sa_handler = stop_on_signal;
  sigemptyset(&action.sa_mask);
  ASSERT_EQ(sigaction(SIGTERM, &action, &previous), 0);
  g_signalled_executor.store(ex->get());
  ASSERT_TRUE((*ex)->start());
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  std::raise(SIGTERM);
  (*ex)->join();
  g_signalled_executor.store(nullptr);
  sigaction(SIGTERM, &previous, nullptr);
  const RunSummary s = (*ex)->summary();
  EXPECT_GT(s.frames, 0u);
  expect_counts_add_up(s);  // every released frame was accounted: none abandoned
}

TEST(Executor, DestructorStopsARunningPipeline) {
  TestSource source;
  auto ex = Executor::create(test_config(10.0, 40.0), source);
  ASSERT_TRUE(ex);
  ASSERT_TRUE((*ex)->start());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ex->reset();  // must not hang
  SUCCEED();
}

TEST(Executor, FallsBackToNormalSchedulingWhenRealtimeIsRefused) {
  rt::set_realtime_denied(true);
  TestSource source;
  PipelineConfig c = test_config(10.0, 40.0);
  const PipelineThreads fifo_table;  // the default FIFO table
  c.threads = fifo_table;
  // The policy falls back; pinning is not what this test is about.
  for (rt::ThreadConfig* t : {&c.threads.release, &c.threads.explore, &c.threads.telemetry}) t->cpu = -1;
  for (rt::ThreadConfig& t : c.threads.stages) t.cpu = -1;
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(20));
  (*ex)->join();
  rt::set_realtime_denied(false);
  const RunSummary s = (*ex)->summary();
  EXPECT_FALSE(s.realtime);
  for (const rt::AppliedThread& t : s.threads) EXPECT_EQ(t.policy, rt::SchedPolicy::kOther);
  EXPECT_EQ(rt::realtime_warning_count(), 1);
  EXPECT_EQ(s.frames, 20u);
  expect_counts_add_up(s);
}

TEST(Executor, RunsWithFifoWhenPermitted) {
  TestSource source;
  PipelineConfig c = test_config(10.0, 40.0);
  const PipelineThreads fifo_table;  // FIFO 80/70 on core 1 (if it exists), telemetry on 0
  c.threads = fifo_table;
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(10));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  expect_counts_add_up(s);
  // Whatever the machine allows, the summary says what was applied.
  bool all_fifo = true;
  for (std::size_t i = 0; i < 5; ++i) all_fifo = all_fifo && s.threads[i].realtime;
  EXPECT_EQ(s.realtime, all_fifo);
  if (s.realtime) {
    EXPECT_EQ(s.threads[0].priority, 80);
  }
}

TEST(Executor, RejectsBadConfigNamingFieldAndValue) {
  TestSource source;
  PipelineConfig c = test_config(10.0, 40.0);
  c.period_ms = -5.0;
  auto ex = Executor::create(c, source);
  ASSERT_FALSE(ex);
  EXPECT_NE(ex.error().message.find("period_ms = -5"), std::string::npos) << ex.error().message;
  c = test_config(10.0, 40.0);
  c.slots = 0;
  auto ex2 = Executor::create(c, source);
  ASSERT_FALSE(ex2);
  EXPECT_NE(ex2.error().message.find("slots = 0"), std::string::npos);
  c = test_config(10.0, 40.0);
  c.threads.stage(StageId::kEsdt).name = "adit-esdt-with-a-long-name";
  auto ex3 = Executor::create(c, source);
  ASSERT_FALSE(ex3);
  EXPECT_NE(ex3.error().message.find("adit-esdt-with-a-long-name"), std::string::npos);
}

// astar.max_expansions 0 derives A*'s cap from its stage budget (runtime/pipeline_config.h),
// and the stage the pipeline creates has that cap.
TEST(PipelineConfig, AstarCapComesFromTheStageBudget) {
  PipelineConfig c;
  c.budgets_ms[StageId::kAstar] = 5.0;
  c.astar_ns_per_expansion = 250.0;
  EXPECT_EQ(c.astar_expansion_cap(), 20000u);
  c.astar.max_expansions = 777;  // an explicit cap wins
  EXPECT_EQ(c.astar_expansion_cap(), 777u);
  c.astar.max_expansions = 0;
  c.budgets_ms[StageId::kAstar] = 0.0;  // no time at all: one expansion, never none
  EXPECT_EQ(c.astar_expansion_cap(), 1u);
  c.budgets_ms[StageId::kAstar] = 1e6;
  c.astar_ns_per_expansion = 1.0;
  EXPECT_EQ(c.astar_expansion_cap(), 1u << 30);  // the key's range
  c.astar_ns_per_expansion = 0.0;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("astar.ns_per_expansion"), std::string::npos);

  PipelineConfig d;
  d.budgets_ms[StageId::kAstar] = 2.0;
  auto stages = PipelineStages::create(d);
  ASSERT_TRUE(stages) << stages.error().message;
  EXPECT_EQ(stages->astar.config().max_expansions, d.astar_expansion_cap());
  EXPECT_TRUE(stages->astar.config().plane_heuristic);  // the pipeline's default
}

TEST(FaultInjection, ParsesAndRejectsWithTheBadPart) {
  auto f = parse_fault_injection("astar:5:12.5");
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->stage, StageId::kAstar);
  EXPECT_EQ(f->every, 5u);
  EXPECT_DOUBLE_EQ(f->extra_ms, 12.5);
  EXPECT_TRUE(f->hits(4));
  EXPECT_FALSE(f->hits(5));
  for (const char* bad : {"", "astar", "astar:5", "planner:5:1", "astar:0:1", "astar:-1:1",
                          "astar:5:x", "astar:5:-1", "astar:5:1:2", "astar:5:nan"}) {
    auto r = parse_fault_injection(bad);
    EXPECT_FALSE(r) << bad;
  }
  auto r = parse_fault_injection("planner:5:1");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("planner"), std::string::npos);
}

TEST(RunSummary, JsonHasTheIssueKeys) {
  RunSummary s;
  s.frames = 3;
  s.threads.push_back({"adit-release", 1, rt::SchedPolicy::kFifo, 80, true});
  const std::string j = to_json(s);
  for (const char* key : {"\"frames\"", "\"completed\"", "\"misses\"", "\"drops\"",
                          "\"heap_allocs_after_start\"", "\"realtime\"", "\"threads\"",
                          "\"latency_ms\"", "\"threshold\"", "\"esdt\"", "\"endpoint\"",
                          "\"astar\"", "\"frame\"", "\"jitter_us\"", "\"p999\"", "\"policy\": \"FIFO\""}) {
    EXPECT_NE(j.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace adit
