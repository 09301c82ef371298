// The closed loop in fast mode (tools/adit/closed_loop): the small mine, whose four-way
// junction has two dead-end arms, explored by going into an arm, coming back and taking
// the others, then home, without a collision; the office and the forest explored whole
// and the subt mine flown for 90 s, all without collisions.
#include "tools/adit/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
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
// Starts facing a wall behind the scanner's 240 degrees: before 25 Dec both explorers flew
// backwards into it (the baseline on office seed 3 at t 1.47 s; on tb3_sandbox seed 5,
// turned 190 degrees, adit 3 contacts and the baseline 1). The blind-sector rule of the
// stopping envelope makes the vehicle turn and look first.
TEST(ClosedLoop, AWallInTheScannersBlindSectorAtTheStartIsNotFlownInto) {
  FastRunOptions o;
  o.world = "office";
  o.seed = 3;
  o.max_time_s = 20.0;
  o.pipeline.explorer_kind = ExplorerKind::kNearestFrontier;
  auto r = run_fast(o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->collisions, 0U);
  EXPECT_TRUE(r->contacts.empty());
  EXPECT_GT(r->distance_m, 5.0);  // it turned and flew, not hovered
  const std::string dir = adit::test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR not set: shared maps not available";
  for (ExplorerKind kind : {ExplorerKind::kAdit, ExplorerKind::kNearestFrontier}) {
    FastRunOptions m;
    m.world = dir + "/occmaps/tb3_sandbox.yaml";
    m.seed = 5;
    m.max_time_s = 60.0;
    m.pipeline.explorer_kind = kind;
    auto t = run_fast(m);
    ASSERT_TRUE(t) << t.error().message;
    EXPECT_EQ(t->collisions, 0U) << explorer_kind_name(kind);
    EXPECT_EQ(t->contacts.size(), t->collisions);
    EXPECT_TRUE(t->finished) << explorer_kind_name(kind);
    // Every result names its count's reach, and the airframe's count is beside it.
    EXPECT_NEAR(t->reach_radius_m, 0.4 - 0.1 * std::sqrt(0.5), 1e-9);
    EXPECT_GT(t->explored_fraction_vehicle_disc, 0.9);
    const Json j = t->to_json();
    EXPECT_TRUE(j.contains("collisions_at"));
    EXPECT_TRUE(j.contains("explored_fraction_vehicle_disc"));
  }
}

TEST(ClosedLoop, DISABLED_OneWorld) {
  const char* world = std::getenv("ADIT_DEBUG_WORLD");
  const char* seed = std::getenv("ADIT_DEBUG_SEED");
  expect_explored_without_collision(
      fly(world != nullptr ? world : "subt", seed != nullptr ? std::strtoull(seed, nullptr, 10) : 1, 900.0),
      0.95);
}
}  // namespace
}  // namespace adit::cli
