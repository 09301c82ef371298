// NearestFrontierExplorer (the nearest-frontier baseline, Yamauchi 1997) on a synthetic
// corridor map: the nearest frontier first, the next one when it is reached, choosing again
// when the scans have seen the target or it cannot be reached, home and done when nothing is
// left, config errors, and no heap use in step().
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stages/nearest_frontier.h"

// The project's allocation hooks (every operator new and malloc call counted, per thread).
#include "platform/rt/alloc_hooks.inc"

namespace {
long heap_allocations_here() { return static_cast<long>(adit::rt::thread_heap_allocations()); }
}  // namespace

namespace adit {
namespace {

// A corridor 2 m wide along x (y in [-1, 1]) on a 0.05 m map of 20 m x 4 m: rock around
// it, and inside it known free space from x = 2 to 14 m; the rest of the corridor is unknown.
struct Corridor {
  static constexpr double kRes = 0.05;
  static constexpr int32_t kNx = 400;
  static constexpr int32_t kNy = 80;  // y from -2 to 2 m
  std::vector<uint8_t> cells = std::vector<uint8_t>(static_cast<std::size_t>(kNx * kNy), 100);
  static int32_t cx(double x) { return static_cast<int32_t>(std::floor(x / kRes)); }
  static int32_t cy(double y) { return static_cast<int32_t>(std::floor((y + 2.0) / kRes)); }
  void set(double x0, double x1, uint8_t v) {
    for (int32_t iy = cy(-1.0); iy < cy(1.0); ++iy)
      for (int32_t ix = cx(x0); ix < cx(x1); ++ix) cells[static_cast<std::size_t>(iy * kNx + ix)] = v;
  }
  Corridor() {
    set(0.0, 20.0, 255);
    set(2.0, 14.0, 0);
  }
};

uint8_t corridor_value(const void* context, double x_m, double y_m) noexcept {
  const auto* m = static_cast<const Corridor*>(context);
  const int32_t ix = Corridor::cx(x_m);
  const int32_t iy = Corridor::cy(y_m);
  if (ix < 0 || iy < 0 || ix >= Corridor::kNx || iy >= Corridor::kNy) return 100;
  return m->cells[static_cast<std::size_t>(iy * Corridor::kNx + ix)];
}

ExplorerConfig corridor_config() {
  ExplorerConfig c;
  c.frontier.map_origin_m = {0.0, -2.0};
  c.frontier.map_size_x_m = Corridor::kNx * Corridor::kRes;
  c.frontier.map_size_y_m = Corridor::kNy * Corridor::kRes;
  c.frontier.map_resolution_m = Corridor::kRes;
  return c;
}

struct Flight {
  NearestFrontierExplorer explorer;
  const Corridor* map = nullptr;
  double t = 0.0;
  ExplorerDecision step(double x, double y = 0.0) {
    ExplorerInput in;
    in.time_s = t;
    in.pose.position_m = Eigen::Vector3d(x, y, 0.5);
    in.map.context = map;
    in.map.value_at = &corridor_value;
    in.map.resolution_m = Corridor::kRes;
    t += 0.1;
    return explorer.step(in);
  }
  // Flies straight towards x_to at 0.2 m a step while the decision's target stays put;
  // the decision of the last step.
  ExplorerDecision fly_x(double& x, double x_to, int max_steps = 400) {
    ExplorerDecision d;
    const Eigen::Vector2d target = explorer.target_m();
    for (int i = 0; i < max_steps; ++i) {
      x += x_to > x ? std::min(0.2, x_to - x) : -std::min(0.2, x - x_to);
      d = step(x);
      if ((explorer.target_m() - target).norm() > 1e-9 || !explorer.has_target()) break;
    }
    return d;
  }
};

Flight make_flight(const Corridor& m, ExplorerConfig c = corridor_config()) {
  auto e = NearestFrontierExplorer::create(c);
  EXPECT_TRUE(e) << e.error().message;
  return Flight{std::move(*e), &m};
}

TEST(NearestFrontier, ChoosesTheNearestFrontierByPathAndPlansAlongIt) {
  Corridor m;
  Flight f = make_flight(m);
  const ExplorerDecision d = f.step(5.0);  // 3 m from the west frontier, 9 m from the east
  EXPECT_EQ(d.mode, ExplorerMode::kExplore);
  ASSERT_TRUE(f.explorer.has_target());
  EXPECT_NEAR(f.explorer.target_m().x(), 2.1, 0.3);
  EXPECT_EQ(f.explorer.frontiers_chosen(), 1U);
  // The goal handed to A*: 3 m along the route (route_ahead_m), here the target itself.
  ASSERT_TRUE(d.goal_override);
  EXPECT_LT(d.goal_m.x(), 5.0);
  EXPECT_NEAR(d.goal_m.x(), std::max(5.0 - 3.0, f.explorer.target_m().x()), 0.3);
  EXPECT_FALSE(d.path_is_trail);  // a map route: flown through plans only
  ASSERT_GE(d.path_count, 1U);
}

TEST(NearestFrontier, AReachedFrontierIsGivenUpAndTheNextNearestChosen) {
  Corridor m;
  Flight f = make_flight(m);
  double x = 5.0;
  f.step(x);
  const double west = f.explorer.target_m().x();
  f.fly_x(x, west);
  // Arrived (the map unchanged, as if the scans showed nothing new): given up, and the
  // east frontier is next.
  EXPECT_EQ(f.explorer.frontiers_given_up(), 1U);
  ASSERT_TRUE(f.explorer.has_target());
  EXPECT_NEAR(f.explorer.target_m().x(), 13.9, 0.3);
  EXPECT_EQ(f.explorer.frontiers_chosen(), 2U);
  EXPECT_EQ(f.explorer.dead_ends(), 0U);
}

TEST(NearestFrontier, ATargetSeenOnTheWayIsDroppedAndNothingLeftMeansHomeThenDone) {
  Corridor m;
  Flight f = make_flight(m);
  double x = 5.0;
  f.step(x);
  f.fly_x(x, f.explorer.target_m().x());  // the west end, given up there
  ASSERT_NEAR(f.explorer.target_m().x(), 13.9, 0.3);
  // On the way east the scans see both ends of the corridor: walls, no frontier left.
  m.set(0.0, 2.0, 100);
  m.set(14.0, 16.0, 0);
  m.set(16.0, 20.0, 100);
  ExplorerDecision d;
  for (int i = 0; i < 20 && f.explorer.mode() == ExplorerMode::kExplore; ++i) d = f.step(x += 0.1);
  // Noticed within route_refresh_every steps, without flying on to the old target.
  EXPECT_EQ(d.mode, ExplorerMode::kHome);
  EXPECT_LT(x, 10.0);
  ASSERT_TRUE(f.explorer.has_target());
  EXPECT_NEAR(f.explorer.target_m().x(), 5.0, 1.0);  // home: the first pose
  f.fly_x(x, 5.0);
  d = f.step(x);
  EXPECT_EQ(d.mode, ExplorerMode::kDone);
  ASSERT_EQ(d.path_count, 1U);
  EXPECT_TRUE(d.path_is_trail);  // hover over home
  EXPECT_NEAR(d.path_m[0].x(), 5.0, 1e-9);
}

TEST(NearestFrontier, ATargetNotApproachedIsUnreachableAndGivenUp) {
  Corridor m;
  Flight f = make_flight(m);
  f.step(5.0);
  const double west = f.explorer.target_m().x();
  // Hovering where it is (the planner finds no way, say): after no_progress_time_s the
  // target is given up as unreachable, a dead end, and the other frontier is chosen.
  ExplorerDecision d;
  double waited_s = 0.0;
  for (int i = 0; i < 200 && !d.dead_end; ++i, waited_s += 0.1) d = f.step(5.0);
  ASSERT_TRUE(d.dead_end);
  EXPECT_GE(waited_s, 8.0);
  EXPECT_LE(waited_s, 8.5);
  EXPECT_EQ(f.explorer.dead_ends(), 1U);
  EXPECT_EQ(f.explorer.frontiers_given_up(), 1U);
  ASSERT_TRUE(f.explorer.has_target());
  EXPECT_GT(std::fabs(f.explorer.target_m().x() - west), 5.0);
}

TEST(NearestFrontier, ARouteHomeNotGotAlongIsFlownAsItIsWhenThePlannerHasNone) {
  // Nothing left but home, 8 m west, and the vehicle makes no way along the route (A*
  // finds none off a one-voxel island of its clearance, say): home is not given up, and
  // after no_progress_time_s the route is the decision's own path, flown when no plan is
  // usable (path_is_trail), until home.
  Corridor m;
  m.set(0.0, 2.0, 100);
  m.set(14.0, 20.0, 100);
  m.set(2.0, 14.0, 255);
  m.set(3.0, 14.0, 0);
  Flight f = make_flight(m);
  f.step(4.0);  // home
  m.set(2.0, 3.0, 100);  // the last frontier seen: rock
  double x = 4.0;
  ExplorerDecision d;
  for (int i = 0; i < 40; ++i) d = f.step(x = std::min(12.0, x + 0.2));
  for (int i = 0; i < 20 && d.mode != ExplorerMode::kHome; ++i) d = f.step(x);
  ASSERT_EQ(d.mode, ExplorerMode::kHome);
  EXPECT_FALSE(d.path_is_trail);  // through plans, as long as they take it along
  for (int i = 0; i < 85; ++i) d = f.step(x);
  EXPECT_EQ(d.mode, ExplorerMode::kHome);
  EXPECT_FALSE(d.dead_end);
  EXPECT_TRUE(d.path_is_trail);
  ASSERT_GE(d.path_count, 1U);
  EXPECT_NEAR(d.path_m[d.path_count - 1].x(), 4.0, 1e-9);
  f.fly_x(x, 4.0);
  EXPECT_EQ(f.step(x).mode, ExplorerMode::kDone);
}

TEST(NearestFrontier, WithoutAnyFrontierAtHomeItIsDoneAtOnce) {
  Corridor m;
  m.set(0.0, 2.0, 100);
  m.set(14.0, 20.0, 100);
  Flight f = make_flight(m);
  const ExplorerDecision d = f.step(5.0);
  EXPECT_EQ(d.mode, ExplorerMode::kDone);
  EXPECT_EQ(f.explorer.frontiers_chosen(), 0U);
}

TEST(NearestFrontier, BadConfigNamesTheField) {
  ExplorerConfig c = corridor_config();
  c.arrive_m = 0.0;
  auto e = NearestFrontierExplorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("arrive_m"), std::string::npos) << e.error().message;
  c = corridor_config();
  c.no_progress_time_s = std::nan("");
  e = NearestFrontierExplorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("no_progress_time_s"), std::string::npos) << e.error().message;
  c = corridor_config();
  c.route_refresh_every = 0;
  EXPECT_FALSE(NearestFrontierExplorer::create(c));
  c = ExplorerConfig{};  // no area and no frontier_max_cells: nothing to search
  e = NearestFrontierExplorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("frontier_max_cells"), std::string::npos) << e.error().message;
  c = corridor_config();
  c.frontier.cell_m = 0.07;  // not a whole number of map cells
  e = NearestFrontierExplorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("cell_m"), std::string::npos) << e.error().message;
}

TEST(NearestFrontier, StepDoesNotAllocateAndIgnoresBadPosesAndNoMap) {
  Corridor m;
  Flight f = make_flight(m);
  double x = 5.0;
  f.step(x);
  const long before = heap_allocations_here();
  f.fly_x(x, 2.0);
  f.fly_x(x, 14.0);
  ExplorerDecision d = f.step(std::nan(""));
  EXPECT_FALSE(d.goal_override);
  EXPECT_EQ(d.path_count, 0U);
  ExplorerInput no_map;
  no_map.pose.position_m = Eigen::Vector3d(x, 0.0, 0.5);
  d = f.explorer.step(no_map);
  EXPECT_FALSE(d.goal_override);
  EXPECT_EQ(heap_allocations_here(), before);
}

}  // namespace
}  // namespace adit
