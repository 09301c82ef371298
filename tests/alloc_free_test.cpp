// Zero heap allocations on the real-time threads in steady state. This program links the
// counting hooks (operator new/malloc replaced) by including them here, once.
#include "platform/rt/alloc_hooks.inc"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <thread>

#include "platform/rt/alloc_counter.h"
#include "runtime/executor.h"
#include "runtime/frame_source.h"
#include "tools/sim/scripted_source.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(AllocCounter, CountsNewAndMallocOnThisThreadAndProcessWide) {
  ASSERT_TRUE(rt::alloc_hooks_installed());
  rt::enable_alloc_counting();
  const uint64_t before = rt::thread_heap_allocations();
  auto p = std::make_unique<int>(3);
  void* m = std::malloc(16);
  std::free(m);
  EXPECT_GE(rt::thread_heap_allocations() - before, 1u);
  EXPECT_GE(rt::heap_allocations(), 1u);
  uint64_t other = 0;
  std::thread t([&] {
    const uint64_t b = rt::thread_heap_allocations();
    auto q = std::make_unique<double[]>(100);
    other = rt::thread_heap_allocations() - b;
  });
  t.join();
  EXPECT_EQ(other, 1u);
  rt::disable_alloc_counting();
}

// A 50 x 50 x 1 frame at 0.1 m with walls and a real scan geometry (no returns).
class SteadySource final : public FrameSource {
 public:
  bool fill(FrameSlot& slot, int64_t, uint64_t frame) noexcept override {
    const GridShape shape{50, 50, 1};
    if (!slot.set_shape(shape)) return false;
    slot.frame.resolution_m = 0.1;
    slot.frame.origin_m = Eigen::Vector3d(-2.5, -2.5, 0.95);
    slot.pose.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
    slot.pose.yaw_rad = 0.01 * static_cast<double>(frame % 50);
    for (std::size_t i = 0; i < slot.occupancy.size(); ++i) {
      const Index3 v = shape.unindex(i);
      slot.occupancy[i] = (v.y == 10 || v.y == 40) && v.x > 5 ? 100 : 0;
    }
    slot.scan.count = 1440;
    slot.scan.angle_min_rad = -120.0 * kPi / 180.0;
    slot.scan.angle_increment_rad = 240.0 / 1440.0 * kPi / 180.0;
    for (uint32_t b = 0; b < slot.scan.count; ++b) {
      slot.scan.ranges_m[b] = b % 7 == 0 ? 3.0f : std::numeric_limits<float>::infinity();
    }
    return true;
  }
};

TEST(AllocFree, RealTimeThreadsDoNotAllocateInSteadyState) {
  SteadySource source;
  PipelineConfig c;
  c.period_ms = 10.0;
  c.deadline_ms = 100.0;
  c.lock_memory = false;
  for (rt::ThreadConfig* t : {&c.threads.release, &c.threads.threshold, &c.threads.esdt,
                              &c.threads.endpoint, &c.threads.astar, &c.threads.telemetry}) {
    t->cpu = -1;
    t->policy = rt::SchedPolicy::kOther;
  }
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(80));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  EXPECT_TRUE(s.alloc_counting);
  EXPECT_EQ(s.frames, 80u);
  EXPECT_EQ(s.heap_allocs_after_start, 0u)
      << "the release or a stage thread allocated after start-up";
}

// The real thing: the simulator's mine world through the real stages at 0.1 m (50^3).
class SimSource final : public FrameSource {
 public:
  SimSource(sim::ScriptedSource& s, double period_s) : sim_(s), period_s_(period_s) {}
  bool fill(FrameSlot& slot, int64_t, uint64_t frame) noexcept override {
    if (!slot.set_shape(sim_.frame_shape())) return false;
    return sim_.next(static_cast<double>(frame) * period_s_, slot.occupancy.view(), slot.frame,
                     slot.scan, slot.pose);
  }

 private:
  sim::ScriptedSource& sim_;
  double period_s_;
};

TEST(AllocFree, SimulatedMineThroughRealStagesDoesNotAllocate) {
  auto sim = sim::ScriptedSource::create(sim::ScriptedSourceConfig{});
  ASSERT_TRUE(sim) << sim.error().message;
  PipelineConfig c;
  c.period_ms = 20.0;
  c.deadline_ms = 200.0;
  c.lock_memory = false;
  for (rt::ThreadConfig* t : {&c.threads.release, &c.threads.threshold, &c.threads.esdt,
                              &c.threads.endpoint, &c.threads.astar, &c.threads.telemetry}) {
    t->cpu = -1;
    t->policy = rt::SchedPolicy::kOther;
  }
  SimSource source(*sim, c.period_ms / 1000.0);
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(60));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  EXPECT_EQ(s.frames, 60u);
  EXPECT_EQ(s.bad, 0u);
  EXPECT_GT(s.completed + s.misses, 0u);
  EXPECT_EQ(s.heap_allocs_after_start, 0u) << to_json(s);
}

// The check above must be able to fail: a source that allocates on the release thread is
// caught by the same count.
class AllocatingSource final : public FrameSource {
 public:
  bool fill(FrameSlot& slot, int64_t t, uint64_t frame) noexcept override {
    volatile int* leak_free = new (std::nothrow) int(3);
    delete leak_free;
    return inner.fill(slot, t, frame);
  }
  SteadySource inner;
};

TEST(AllocFree, AnAllocationOnARealTimeThreadIsCounted) {
  AllocatingSource source;
  PipelineConfig c;
  c.period_ms = 5.0;
  c.lock_memory = false;
  for (rt::ThreadConfig* t : {&c.threads.release, &c.threads.threshold, &c.threads.esdt,
                              &c.threads.endpoint, &c.threads.astar, &c.threads.telemetry}) {
    t->cpu = -1;
    t->policy = rt::SchedPolicy::kOther;
  }
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(10));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  EXPECT_EQ(s.heap_allocs_after_start, s.frames - s.drops);
}

}  // namespace
}  // namespace adit
