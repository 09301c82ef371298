// The closed loop in fast mode (tools/adit/closed_loop): the small mine, whose four-way
// junction has two dead-end arms, explored by going into an arm, coming back and taking
// the others, then home, without a collision; the office and the forest explored whole
// and the subt mine flown for 90 s, all without collisions.
#include "tools/adit/closed_loop.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "tests/tests_support/test_support.h"
#include "tools/sim/world_metrics.h"

namespace adit::cli {
namespace {

// The closed loop exactly as `adit run --fast` flies it (run_fast: the pipeline's one frame
// step and explorer step, in simulated time).
ClosedLoopResult fly(const std::string& world, uint64_t seed, double max_time_s) {
  FastRunOptions o;
  o.world = world;
  o.seed = seed;
  o.max_time_s = max_time_s;
  o.quiet = std::getenv("ADIT_EXPLORE_DEBUG") == nullptr;
  if (std::getenv("ADIT_KEEP_PICTURES") != nullptr) o.picture = "closed_loop_" + world + ".png";
  auto r = run_fast(o);
  EXPECT_TRUE(r) << r.error().message;
  return r ? *r : ClosedLoopResult{};
}

void expect_explored_without_collision(const ClosedLoopResult& r, double min_explored) {
  std::printf("%s\n", json_text(r.to_json()).c_str());
  EXPECT_EQ(r.collisions, 0U);
  EXPECT_GT(r.min_clearance_m, 0.175);
  if (min_explored > 0.0) {
    EXPECT_TRUE(r.finished);
    EXPECT_TRUE(r.returned_home);
    EXPECT_GE(r.explored_fraction, min_explored);
  }
}

TEST(ClosedLoop, SmallMineIsExploredThroughItsDeadEndArmsAndTheVehicleComesHome) {
  const ClosedLoopResult r = fly("small", 1, 400.0);  // 110 m of tunnel: ~90 s
  expect_explored_without_collision(r, 0.95);
  EXPECT_GE(r.dead_ends, 1U);
}

TEST(ClosedLoop, OfficeIsExploredRoomByRoomWithoutCollision) {
  expect_explored_without_collision(fly("office", 1, 400.0), 0.95);
}

TEST(ClosedLoop, ForestIsExploredWithoutCollision) {
  expect_explored_without_collision(fly("forest", 1, 400.0), 0.95);
}

TEST(ClosedLoop, SubtFliesWithoutCollisionForNinetySeconds) {
  const ClosedLoopResult r = fly("subt", 1, 90.0);
  expect_explored_without_collision(r, 0.0);
  EXPECT_GT(r.distance_m, 90.0 * 1.5);  // at speed, not hovering
}

}  // namespace
}  // namespace adit::cli

namespace adit::cli {
namespace {
// A debugging aid, not run by ctest: ADIT_DEBUG_WORLD=subt ADIT_DEBUG_SEED=2
// ADIT_EXPLORE_DEBUG=1 closed_loop_test --gtest_also_run_disabled_tests
// --gtest_filter='*DISABLED_OneWorld' prints the progress lines (ADIT_KEEP_PICTURES=1: and
// the picture).
TEST(ClosedLoop, DISABLED_OneWorld) {
  const char* world = std::getenv("ADIT_DEBUG_WORLD");
  const char* seed = std::getenv("ADIT_DEBUG_SEED");
  expect_explored_without_collision(
      fly(world != nullptr ? world : "subt", seed != nullptr ? std::strtoull(seed, nullptr, 10) : 1, 900.0),
      0.95);
}
}  // namespace
}  // namespace adit::cli
