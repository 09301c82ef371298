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

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 20 x 20 x 1 frame (0.25 m voxels) around a vehicle at the origin: a wall on one side,
// a scan with no returns. Every `bad_every`-th frame the source reports failure; every
// `bad_value_every`-th frame it writes an out-of-range occupancy value.
class TestSource final : public FrameSource {
 public:
  uint32_t bad_every = 0;
  uint32_t bad_value_every = 0;
  std::atomic<uint64_t> filled{0};
  std::atomic<uint64_t> reported_bad{0};
  std::atomic<uint64_t> wrote_bad_value{0};

  bool fill(FrameSlot& slot, int64_t /*release_ns*/, uint64_t frame) noexcept override {
    filled.fetch_add(1);
    if (bad_every != 0 && (frame + 1) % bad_every == 0) {
      reported_bad.fetch_add(1);
      return false;
    }
    const GridShape shape{20, 20, 1};
    slot.frame.resolution_m = 0.25;
    slot.frame.origin_m = Eigen::Vector3d(-2.5, -2.5, 0.875);
    if (!slot.set_shape(shape)) return false;
    slot.pose.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
    slot.pose.yaw_rad = 0.0;
    for (std::size_t i = 0; i < slot.occupancy.size(); ++i) {
      const Index3 v = shape.unindex(i);
      slot.occupancy[i] = v.x == 15 && v.y > 4 ? 100 : 0;
    }
    if (bad_value_every != 0 && (frame + 1) % bad_value_every == 0) {
      wrote_bad_value.fetch_add(1);
      slot.occupancy[3] = 150;
    }
    slot.scan.count = 1440;
    slot.scan.angle_min_rad = -120.0 * kPi / 180.0;
    slot.scan.angle_increment_rad = 240.0 / 1440.0 * kPi / 180.0;
    for (uint32_t b = 0; b < slot.scan.count; ++b) {
      slot.scan.ranges_m[b] = std::numeric_limits<float>::infinity();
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
  for (rt::ThreadConfig* t : {&c.threads.release, &c.threads.threshold, &c.threads.esdt,
                              &c.threads.endpoint, &c.threads.astar, &c.threads.telemetry}) {
    t->cpu = -1;
    t->policy = rt::SchedPolicy::kOther;
    t->priority = 0;
  }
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
  auto ex = Executor::create(test_config(10.0, 40.0), source, &sink);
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
  EXPECT_FALSE(s.realtime);
  ASSERT_EQ(s.threads.size(), 6u);
  EXPECT_EQ(s.threads[0].name, "adit-release");
  EXPECT_EQ(s.threads[5].name, "adit-telemetry");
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
  source.bad_value_every = 7;  // frames 6, 13, ...: occupancy 150 (threshold kBadValue)
  auto ex = Executor::create(test_config(10.0, 40.0), source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(70));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  expect_counts_add_up(s);
  EXPECT_EQ(s.bad, source.reported_bad.load() + source.wrote_bad_value.load());
  EXPECT_GT(s.bad, 0u);
  EXPECT_GT(s.completed, 0u);  // the loop kept going
}

TEST(Executor, InjectedOverrunMissesExactlyThoseFramesThenRecovers) {
  TestSource source;
  RecordingSink sink;
  PipelineConfig c = test_config(20.0, 40.0);
  c.inject_overruns.push_back(*parse_fault_injection("esdt:10:60"));  // frames 9, 19, ...
  auto ex = Executor::create(c, source, &sink);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(60));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  expect_counts_add_up(s);
  const uint64_t injected = 6;
  EXPECT_GE(s.misses, injected);
  EXPECT_GE(s.misses_by_stage[static_cast<std::size_t>(StageId::kEsdt)], injected);
  EXPECT_GE(s.overruns[static_cast<std::size_t>(StageId::kEsdt)], injected);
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
  EXPECT_GE(s.misses_by_stage[static_cast<std::size_t>(StageId::kAstar)], 2u);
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
  c.threads = PipelineThreads{};  // the default FIFO table
  for (rt::ThreadConfig* t : {&c.threads.release, &c.threads.threshold, &c.threads.esdt,
                              &c.threads.endpoint, &c.threads.astar, &c.threads.telemetry}) {
    t->cpu = -1;  // the policy falls back; pinning is not what this test is about
  }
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
  c.threads = PipelineThreads{};  // FIFO 80/70 on core 1 (if it exists), telemetry on 0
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
  c.threads.esdt.name = "adit-esdt-with-a-long-name";
  auto ex3 = Executor::create(c, source);
  ASSERT_FALSE(ex3);
  EXPECT_NE(ex3.error().message.find("adit-esdt-with-a-long-name"), std::string::npos);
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
