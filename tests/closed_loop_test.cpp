// The closed loop in fast mode (tools/adit/closed_loop): the small mine, whose four-way
// junction has two dead-end arms, explored by going into an arm, coming back and taking
// the others, then home, without a collision; the office and the forest explored whole
// and the subt mine flown for 90 s, all without collisions.
#include "tools/adit/closed_loop.cpp"  // NOLINT(bugprone-suspicious-include)

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "tests/tests_support/test_support.h"
#include "tools/sim/world_metrics.h"

namespace adit::cli {
namespace {

// run_fast's loop, kept here so that the test can look at the driver at the end.
struct Flight {
  std::unique_ptr<ClosedLoopDriver> driver;
  ClosedLoopResult result;
};

Flight fly(const std::string& world, uint64_t seed, double max_time_s) {
  FastRunOptions o;
  o.world = world;
  o.seed = seed;
  o.max_time_s = max_time_s;
  PipelineConfig pc = o.pipeline;
  sim::ClosedLoopConfig lc;
  lc.world = sim::world_config_from_name(world, seed);
  auto created = ClosedLoopDriver::create(lc, o.explorer, pc, max_time_s);
  EXPECT_TRUE(created) << created.error().message;
  Flight f;
  f.driver = std::move(*created);
  auto stages = PipelineStages::create(pc);
  EXPECT_TRUE(stages) << stages.error().message;
  if (!stages) return f;
  FrameSlot slot(pc.max_shape(), pc.path_capacity());
  const bool debug = std::getenv("ADIT_EXPLORE_DEBUG") != nullptr;
  ExplorerMode last_mode = ExplorerMode::kExplore;
  bool last_override = false;
  uint64_t last_collisions = 0;
  for (uint64_t n = 0; !f.driver->finished(); ++n) {
    slot.flags = 0;
    slot.path.count = 0;
    if (!f.driver->fill(slot, static_cast<double>(n) * 0.1)) {
      slot.mark_bad(BadReason::kSource);
    } else {
      stages->threshold.step(slot.occupancy.view(), slot.occupied.view());
      stages->esdt.step(slot.occupied.view(), slot.frame.resolution_m, slot.esdf_m.view());
      slot.endpoint = stages->endpoint.step(slot.scan, slot.pose, 0.1);
      slot.astar = plan_frame(stages->astar, slot, AstarBudget{});
    }
    f.driver->accept_plan(slot);
    if (debug && f.driver->sim().scores().collisions != last_collisions) {
      last_collisions = f.driver->sim().scores().collisions;
      std::printf("COLLISION t %.1f at (%.2f, %.2f, %.2f) mode %s\n", f.driver->time_s(),
                  f.driver->sim().vehicle().state().position_m.x(),
                  f.driver->sim().vehicle().state().position_m.y(),
                  f.driver->sim().vehicle().state().position_m.z(), explorer_mode_name(f.driver->mode()));
    }
    static const double trace_from = std::getenv("ADIT_DEBUG_FROM") ? std::atof(std::getenv("ADIT_DEBUG_FROM")) : 1e9;
    static const double trace_to = std::getenv("ADIT_DEBUG_TO") ? std::atof(std::getenv("ADIT_DEBUG_TO")) : -1.0;
    if (f.driver->time_s() >= trace_from && f.driver->time_s() <= trace_to) {
      const auto& st = f.driver->sim().vehicle().state();
      std::printf("    t %.1f at (%.2f, %.2f) v (%.2f, %.2f) %s plan %d len %u override %d (%.1f, %.1f) clearance %.2f\n",
                  f.driver->time_s(), st.position_m.x(), st.position_m.y(), st.velocity_mps.x(),
                  st.velocity_mps.y(), explorer_mode_name(f.driver->mode()), static_cast<int>(slot.astar.status),
                  slot.path.count, slot.goal_override ? 1 : 0, slot.goal_override_m.x(), slot.goal_override_m.y(),
                  f.driver->sim().vehicle().clearance(f.driver->sim().world()));
    }
    if (debug && n % 100 == 0) {
      std::printf("  t %.0f at (%.1f, %.1f) v %.2f crumbs %u path %u\n", f.driver->time_s(),
                  slot.pose.position_m.x(), slot.pose.position_m.y(),
                  f.driver->sim().vehicle().state().velocity_mps.norm(),
                  f.driver->explorer().breadcrumb_count(), f.driver->sim().vehicle().path_size());
    }
    if (debug && (f.driver->mode() != last_mode || slot.goal_override != last_override)) {
      last_mode = f.driver->mode();
      last_override = slot.goal_override;
      std::printf("t %.1f at (%.1f, %.1f): %s%s (%.1f, %.1f)\n", f.driver->time_s(),
                  slot.pose.position_m.x(), slot.pose.position_m.y(), explorer_mode_name(last_mode),
                  last_override ? " override" : "", slot.goal_override_m.x(), slot.goal_override_m.y());
    }
  }
  f.result = f.driver->result();
  f.result.world = world;
  f.result.seed = seed;
  return f;
}

void expect_explored_without_collision(const Flight& f, double min_explored) {
  const ClosedLoopResult& r = f.result;
  std::printf("%s, frontiers given up %u\n", json_text(r.to_json()).c_str(),
              f.driver->explorer().frontiers_given_up());
  if (std::getenv("ADIT_KEEP_PICTURES") != nullptr) {
    EXPECT_TRUE(f.driver->write_picture("closed_loop_" + r.world + ".png"));
  }
  EXPECT_EQ(r.collisions, 0U);
  EXPECT_GT(r.min_clearance_m, 0.175);
  if (min_explored > 0.0) {
    EXPECT_TRUE(r.finished);
    EXPECT_TRUE(r.returned_home);
    EXPECT_GE(r.explored_fraction, min_explored);
  }
}

TEST(ClosedLoop, SmallMineIsExploredThroughItsDeadEndArmsAndTheVehicleComesHome) {
  Flight f = fly("small", 1, 400.0);  // 110 m of tunnel: ~90 s
  expect_explored_without_collision(f, 0.95);
  EXPECT_GE(f.result.dead_ends, 1U);
  EXPECT_TRUE(f.driver->explorer().uses_frontier_search());
}

TEST(ClosedLoop, OfficeIsExploredRoomByRoomWithoutCollision) {
  Flight f = fly("office", 1, 400.0);
  expect_explored_without_collision(f, 0.95);
}

TEST(ClosedLoop, ForestIsExploredWithoutCollision) {
  Flight f = fly("forest", 1, 400.0);
  expect_explored_without_collision(f, 0.95);
}

TEST(ClosedLoop, SubtFliesWithoutCollisionForNinetySeconds) {
  Flight f = fly("subt", 1, 90.0);
  expect_explored_without_collision(f, 0.0);
  EXPECT_GT(f.result.distance_m, 90.0 * 1.5);  // at speed, not hovering
}

}  // namespace
}  // namespace adit::cli

namespace adit::cli {
namespace {
// A debugging aid, not run by ctest: ADIT_DEBUG_WORLD=subt ADIT_DEBUG_SEED=2
// ADIT_EXPLORE_DEBUG=1 closed_loop_test --gtest_also_run_disabled_tests
// --gtest_filter='*DISABLED_OneWorld' prints every mode change and collision.
TEST(ClosedLoop, DISABLED_OneWorld) {
  const char* world = std::getenv("ADIT_DEBUG_WORLD");
  const char* seed = std::getenv("ADIT_DEBUG_SEED");
  Flight f = fly(world != nullptr ? world : "subt", seed != nullptr ? std::strtoull(seed, nullptr, 10) : 1,
                 900.0);
  expect_explored_without_collision(f, 0.95);
}
}  // namespace
}  // namespace adit::cli
