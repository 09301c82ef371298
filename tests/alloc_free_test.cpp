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

// A vehicle turning slowly on the spot with a real scan geometry: a return at 3 m on
// every 7th beam, none on the others; the mapping stage builds the map from it.
class SteadySource final : public FrameSource {
 public:
  bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept override {
    stamp_ns = release_ns;
    pose.position_m = Eigen::Vector3d(0.0, 0.0, 0.5);
    pose.yaw_rad = 0.01 * static_cast<double>(frame_++ % 50);
    scan.count = 1440;
    scan.angle_min_rad = -120.0 * kPi / 180.0;
    scan.angle_increment_rad = 240.0 / 1440.0 * kPi / 180.0;
    for (uint32_t b = 0; b < scan.count; ++b) {
      scan.ranges_m[b] = b % 7 == 0 ? 3.0f : std::numeric_limits<float>::infinity();
    }
    return true;
  }

 private:
  uint64_t frame_ = 0;
};

TEST(AllocFree, RealTimeThreadsDoNotAllocateInSteadyState) {
  SteadySource source;
  PipelineConfig c;
  c.period_ms = 10.0;
  c.deadline_ms = 100.0;
  c.lock_memory = false;
  c.threads.make_all_normal_unpinned();
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(80));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  EXPECT_TRUE(s.alloc_counting);
  EXPECT_EQ(s.frames, 80u);
  EXPECT_EQ(s.heap_allocs_after_start, 0u)
      << "the release, a stage or the explorer thread allocated after start-up";
  EXPECT_GT(s.explore_steps, 0u);
}

// The real thing: the simulator's mine world through the real stages at 0.1 m (50^3),
// its scans mapped by the mapping stage, the explorer on its own thread.
class SimSource final : public FrameSource {
 public:
  SimSource(sim::ScriptedSource& s, double period_s) : sim_(s), period_s_(period_s) {}
  bool take_latest(int64_t, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept override {
    const double t = static_cast<double>(frame_++) * period_s_;
    stamp_ns = static_cast<int64_t>(t * 1e9);
    return sim_.sample(t, scan, pose);
  }

 private:
  sim::ScriptedSource& sim_;
  double period_s_;
  uint64_t frame_ = 0;
};

TEST(AllocFree, SimulatedMineThroughRealStagesDoesNotAllocate) {
  auto sim = sim::ScriptedSource::create(sim::ScriptedSourceConfig{});
  ASSERT_TRUE(sim) << sim.error().message;
  PipelineConfig c;
  c.period_ms = 20.0;
  c.deadline_ms = 200.0;
  c.lock_memory = false;
  c.threads.make_all_normal_unpinned();
  c.map.band_floor_m = 0.0;
  c.map.band_ceiling_m = 1.0;
  c.map.origin_m = sim->world().origin_m();
  c.explorer.frontier_max_cells = 1U << 18;  // the explorer's frontier search runs too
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
  bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept override {
    volatile int* leak_free = new (std::nothrow) int(3);
    delete leak_free;
    return inner.take_latest(release_ns, stamp_ns, pose, scan);
  }
  SteadySource inner;
};

TEST(AllocFree, AnAllocationOnARealTimeThreadIsCounted) {
  AllocatingSource source;
  PipelineConfig c;
  c.period_ms = 5.0;
  c.lock_memory = false;
  c.threads.make_all_normal_unpinned();
  auto ex = Executor::create(c, source);
  ASSERT_TRUE(ex) << ex.error().message;
  ASSERT_TRUE((*ex)->start(10));
  (*ex)->join();
  const RunSummary s = (*ex)->summary();
  EXPECT_EQ(s.heap_allocs_after_start, s.frames - s.drops);
}

}  // namespace
}  // namespace adit
