// Explorer with synthetic scans and poses: junction bookkeeping, dead-end detection and
// the return to the junction's other branch, home and done, oscillation breaking, no
// progress, config errors, and no heap use in step().
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <vector>

#include "stages/exploration.h"

// The project's allocation hooks (every operator new and malloc call counted, per thread),
// so that a test can prove a step allocates nothing.
#include "platform/rt/alloc_hooks.inc"

namespace {
long heap_allocations_here() { return static_cast<long>(adit::rt::thread_heap_allocations()); }
}  // namespace

namespace adit {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// 1440 beams over 240 degrees; range(a) gets the body-frame angle in degrees.
LaserScan make_scan(const std::function<float(double)>& range) {
  LaserScan s;
  s.count = 1440;
  s.angle_min_rad = -120.0 * kDeg;
  s.angle_increment_rad = 240.0 / 1440.0 * kDeg;
  for (uint32_t i = 0; i < s.count; ++i) {
    s.ranges_m[i] = range(-120.0 + 240.0 / 1440.0 * i);
  }
  return s;
}

bool near_angle(double a, double b, double tol) { return std::fabs(a - b) < tol; }

// A tunnel along the heading: open within 15 degrees of straight ahead only.
LaserScan tunnel_scan() {
  return make_scan([](double a) { return std::fabs(a) < 15.0 ? INFINITY : 1.0F; });
}
// A four-way junction ahead: open to the left, ahead and right.
LaserScan junction_scan() {
  return make_scan([](double a) {
    return (std::fabs(a) < 15.0 || std::fabs(a - 90.0) < 15.0 || std::fabs(a + 90.0) < 15.0)
               ? INFINITY
               : 1.0F;
  });
}
LaserScan closed_scan() { return make_scan([](double) { return 1.0F; }); }

struct Driver {
  Explorer explorer;
  double t = 0.0;
  ExplorerDecision step(const Eigen::Vector2d& p, double yaw, const LaserScan& scan,
                        EndpointStatus ep = EndpointStatus::kOk,
                        Eigen::Vector2d ep_point = Eigen::Vector2d::Zero()) {
    ExplorerInput in;
    in.time_s = t;
    in.pose.position_m = Eigen::Vector3d(p.x(), p.y(), 0.5);
    in.pose.yaw_rad = yaw;
    in.scan = &scan;
    in.endpoint.status = ep;
    in.endpoint.filtered_m = ep_point == Eigen::Vector2d::Zero() ? p + Eigen::Vector2d(4.0 * std::cos(yaw), 4.0 * std::sin(yaw)) : ep_point;
    in.has_plan = true;
    in.plan_status = AstarStatus::kFound;
    t += 0.1;
    return explorer.step(in);
  }
  // Flies along x from x0 to x1 at 2 m/s (0.2 m per step) in a tunnel.
  void fly_x(double x0, double x1) {
    const LaserScan s = tunnel_scan();
    for (double x = x0; x <= x1 + 1e-9; x += 0.2) step({x, 0.0}, 0.0, s);
  }
};

Driver make_driver(ExplorerConfig c = {}) {
  auto e = Explorer::create(c);
  EXPECT_TRUE(e) << e.error().message;
  return Driver{std::move(*e)};
}

TEST(Explorer, ATunnelMakesNoJunctionAndLaysBreadcrumbs) {
  Driver d = make_driver();
  d.fly_x(0.0, 10.0);
  EXPECT_EQ(d.explorer.junction_count(), 0U);
  EXPECT_EQ(d.explorer.mode(), ExplorerMode::kExplore);
  EXPECT_GE(d.explorer.breadcrumb_count(), 16U);  // every 0.6 m at 0.2 m steps
  EXPECT_LE(d.explorer.breadcrumb_count(), 21U);
  EXPECT_NEAR(d.explorer.home_m().x(), 0.0, 1e-9);
}

TEST(Explorer, JunctionRemembersItsBranchesAndWhichOneWasTaken) {
  Driver d = make_driver();
  d.fly_x(0.0, 10.0);
  d.step({10.0, 0.0}, 0.0, junction_scan());
  ASSERT_EQ(d.explorer.junction_count(), 1U);
  const ExplorerJunction& j = d.explorer.junction(0);
  ASSERT_EQ(j.branch_count, 3U);
  bool left = false, ahead = false, right = false;
  for (uint32_t b = 0; b < j.branch_count; ++b) {
    const double a = std::atan2(j.branches[b].dir.y(), j.branches[b].dir.x()) / kDeg;
    left = left || near_angle(a, 90.0, 10.0);
    ahead = ahead || near_angle(a, 0.0, 10.0);
    right = right || near_angle(a, -90.0, 10.0);
    EXPECT_FALSE(j.branches[b].taken);
  }
  EXPECT_TRUE(left && ahead && right);
  // Seeing it again from close by adds nothing.
  d.step({10.5, 0.0}, 0.0, junction_scan());
  EXPECT_EQ(d.explorer.junction_count(), 1U);
  EXPECT_EQ(d.explorer.junction(0).branch_count, 3U);
  // Flying up the left arm takes that branch only.
  const LaserScan up = tunnel_scan();
  for (double y = 0.0; y <= 5.0; y += 0.2) d.step({10.0, y}, 90.0 * kDeg, up);
  int taken = 0;
  for (uint32_t b = 0; b < j.branch_count; ++b) {
    if (j.branches[b].taken) {
      ++taken;
      EXPECT_GT(j.branches[b].dir.y(), 0.9);
    }
  }
  EXPECT_EQ(taken, 1);
}

TEST(Explorer, DeadEndReturnsToTheJunctionAndTakesAnotherBranch) {
  ExplorerConfig c;
  c.dead_end_time_s = 1.0;
  Driver d = make_driver(c);
  d.fly_x(0.0, 10.0);
  d.step({10.0, 0.0}, 0.0, junction_scan());
  const LaserScan up = tunnel_scan();
  for (double y = 0.2; y <= 8.0; y += 0.2) d.step({10.0, y}, 90.0 * kDeg, up);
  // Dead end at (10, 8): no candidate for a while.
  const LaserScan closed = closed_scan();
  ExplorerDecision dec;
  int steps = 0;
  do {
    dec = d.step({10.0, 8.0}, 90.0 * kDeg, closed, EndpointStatus::kNoCandidate);
    ++steps;
  } while (!dec.dead_end && steps < 50);
  ASSERT_TRUE(dec.dead_end);
  EXPECT_GE(steps, 10);  // more than dead_end_time_s = 1 s at 10 Hz
  EXPECT_LE(steps, 13);
  EXPECT_EQ(dec.mode, ExplorerMode::kReturn);
  EXPECT_EQ(d.explorer.dead_ends(), 1U);
  ASSERT_GT(dec.path_count, 10U);
  // The direct path runs from here back down the arm to the junction.
  EXPECT_NEAR(dec.path_m[0].y(), 8.0, 1.0);  // crumbs within arrive_m are passed
  EXPECT_NEAR(dec.path_m[dec.path_count - 1].x(), 10.0, 0.6);
  EXPECT_NEAR(dec.path_m[dec.path_count - 1].y(), 0.0, 0.6);
  // Fly it back: at the junction the explorer commits to an untaken branch.
  for (double y = 8.0; y >= -0.01; y -= 0.2) {
    dec = d.step({10.0, y}, -90.0 * kDeg, closed, EndpointStatus::kNoCandidate);
    if (dec.mode == ExplorerMode::kExplore) break;
  }
  ASSERT_EQ(dec.mode, ExplorerMode::kExplore);
  ASSERT_TRUE(dec.goal_override);
  const Eigen::Vector2d to = dec.goal_m - Eigen::Vector2d(10.0, 0.0);
  EXPECT_LT(to.y(), 0.5);  // ahead (+x) or right (-y), never the dead-end arm again
  EXPECT_NEAR(to.norm(), c.branch_goal_m, 0.7);
  // The trail was cut back to the junction: home is still the start.
  EXPECT_LE(d.explorer.breadcrumb_count(), 23U);
  EXPECT_NEAR(d.explorer.home_m().x(), 0.0, 1e-9);
}

TEST(Explorer, NothingLeftGoesHomeAndThenHovers) {
  Driver d = make_driver();
  d.fly_x(0.0, 12.0);
  const LaserScan closed = closed_scan();
  ExplorerDecision dec;
  for (int i = 0; i < 30 && !dec.dead_end; ++i) {
    dec = d.step({12.0, 0.0}, 0.0, closed, EndpointStatus::kNoCandidate);
  }
  ASSERT_TRUE(dec.dead_end);
  EXPECT_EQ(dec.mode, ExplorerMode::kHome);
  ASSERT_GT(dec.path_count, 0U);
  EXPECT_NEAR(dec.path_m[dec.path_count - 1].x(), 0.0, 1e-9);
  for (double x = 12.0; x >= -0.01; x -= 0.2) {
    dec = d.step({x, 0.0}, kDeg * 180.0, closed, EndpointStatus::kNoCandidate);
  }
  dec = d.step({0.0, 0.0}, kDeg * 180.0, closed, EndpointStatus::kNoCandidate);
  EXPECT_EQ(dec.mode, ExplorerMode::kDone);
  ASSERT_EQ(dec.path_count, 1U);
  EXPECT_NEAR(dec.path_m[0].x(), 0.0, 1e-9);
}

TEST(Explorer, UnreachableEndPointCountsAsADeadEnd) {
  Driver d = make_driver();
  d.fly_x(0.0, 5.0);
  const LaserScan s = tunnel_scan();
  ExplorerDecision dec;
  int steps = 0;
  for (; steps < 40 && !dec.dead_end; ++steps) {
    ExplorerInput in;
    in.time_s = d.t;
    in.pose.position_m = Eigen::Vector3d(5.0, 0.0, 0.5);
    in.scan = &s;
    in.endpoint.status = EndpointStatus::kOk;
    in.endpoint.filtered_m = Eigen::Vector2d(9.0, 0.0);
    in.has_plan = true;
    in.plan_status = AstarStatus::kNoPath;
    d.t += 0.1;
    dec = d.explorer.step(in);
  }
  EXPECT_TRUE(dec.dead_end);
  EXPECT_LE(steps, 13);
}

TEST(Explorer, FlippingEndPointIsBrokenByCommitting) {
  Driver d = make_driver();
  d.fly_x(0.0, 3.0);
  const LaserScan s = tunnel_scan();
  ExplorerDecision dec;
  int steps = 0;
  double x = 3.0;
  for (; steps < 40 && !dec.oscillation; ++steps) {
    x += 0.1;
    const Eigen::Vector2d e = steps % 2 == 0 ? Eigen::Vector2d(x + 4.0, 3.0) : Eigen::Vector2d(x + 4.0, -3.0);
    dec = d.step({x, 0.0}, 0.0, s, EndpointStatus::kOk, e);
  }
  ASSERT_TRUE(dec.oscillation);
  EXPECT_EQ(d.explorer.oscillations_broken(), 1U);
  EXPECT_TRUE(dec.goal_override);
  const Eigen::Vector2d held = dec.goal_m;
  // The commitment holds while the end-point keeps flipping.
  for (int i = 0; i < 10; ++i) {
    x += 0.1;
    dec = d.step({x, 0.0}, 0.0, s, EndpointStatus::kOk,
                 i % 2 == 0 ? Eigen::Vector2d(x + 4.0, 3.0) : Eigen::Vector2d(x + 4.0, -3.0));
    ASSERT_TRUE(dec.goal_override);
    EXPECT_EQ(dec.goal_m, held);
  }
}

TEST(Explorer, NoProgressCountsAsADeadEnd) {
  ExplorerConfig c;
  c.no_progress_time_s = 3.0;
  Driver d = make_driver(c);
  const LaserScan s = tunnel_scan();
  ExplorerDecision dec;
  int steps = 0;
  for (; steps < 100 && !dec.dead_end; ++steps) dec = d.step({0.01 * (steps % 3), 0.0}, 0.0, s);
  EXPECT_TRUE(dec.dead_end);
  EXPECT_GE(steps, 30);
  EXPECT_LE(steps, 33);
}

TEST(Explorer, BadConfigNamesTheField) {
  ExplorerConfig c;
  c.dead_end_time_s = -1.0;
  auto e = Explorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("dead_end_time_s"), std::string::npos);
  c = ExplorerConfig{};
  c.max_breadcrumbs = 0;
  EXPECT_FALSE(Explorer::create(c));
  c = ExplorerConfig{};
  c.horizon_m = std::nan("");
  EXPECT_FALSE(Explorer::create(c));
  // The frontier in metres: not finite or not positive, or a window wider than the search
  // takes (5 m on 0.2 m cells: 25 cells each side, at most 16), named.
  c = ExplorerConfig{};
  c.frontier_window_half_m = std::nan("");
  e = Explorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("frontier_window_half_m"), std::string::npos) << e.error().message;
  c = ExplorerConfig{};
  c.frontier_min_length_m = 0.0;
  e = Explorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("frontier_min_length_m"), std::string::npos) << e.error().message;
  c = ExplorerConfig{};
  c.frontier_max_cells = 1U << 16;
  c.frontier_window_half_m = 5.0;
  e = Explorer::create(c);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("window_cells"), std::string::npos) << e.error().message;
  // The close-behind rule: 0 is off, a negative or non-finite distance is refused by name.
  for (const double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    c = ExplorerConfig{};
    c.behind_frontier_m = bad;
    e = Explorer::create(c);
    ASSERT_FALSE(e) << bad;
    EXPECT_NE(e.error().message.find("behind_frontier_m"), std::string::npos) << e.error().message;
  }
  c = ExplorerConfig{};
  c.behind_frontier_m = 0.0;
  EXPECT_TRUE(Explorer::create(c));
}

TEST(Explorer, StepDoesNotAllocateAndIgnoresBadPoses) {
  Driver d = make_driver();
  const LaserScan s = junction_scan();
  const LaserScan closed = closed_scan();
  const long before = heap_allocations_here();
  for (int i = 0; i < 200; ++i) d.step({0.2 * i, 0.0}, 0.0, i % 50 == 0 ? s : closed,
                                       i > 100 ? EndpointStatus::kNoCandidate : EndpointStatus::kOk);
  ExplorerDecision dec = d.step({std::nan(""), 0.0}, 0.0, s);
  EXPECT_EQ(dec.path_count, 0U);
  EXPECT_FALSE(dec.goal_override);
  EXPECT_EQ(heap_allocations_here(), before);
}

// --- With a map: the frontier search decides where a dead end leads ---

// A T of tunnels 2 m wide on a 0.05 m map: the stem along y = 0 from x = 0 to 20 m, the
// bar along x = 20 m from y = -10 to 10 m. Everything is known (mapped) except what the
// test leaves unknown.
struct TMap {
  static constexpr double kRes = 0.05;
  static constexpr int32_t kNx = 500;  // 25 m
  static constexpr int32_t kNy = 500;  // -12.5 .. 12.5 m
  std::vector<uint8_t> cells = std::vector<uint8_t>(static_cast<std::size_t>(kNx * kNy), 100);
  uint8_t& at(int32_t ix, int32_t iy) { return cells[static_cast<std::size_t>(iy * kNx + ix)]; }
  static int32_t cx(double x) { return static_cast<int32_t>(std::floor(x / kRes)); }
  static int32_t cy(double y) { return static_cast<int32_t>(std::floor((y + 12.5) / kRes)); }
  void set(double x0, double y0, double x1, double y1, uint8_t v) {
    for (int32_t iy = cy(y0); iy < cy(y1); ++iy)
      for (int32_t ix = cx(x0); ix < cx(x1); ++ix) at(ix, iy) = v;
  }
  TMap() {
    set(0.5, -1.0, 21.0, 1.0, 0);    // stem
    set(19.0, -10.0, 21.0, 10.0, 0); // bar
  }
};

uint8_t tmap_value(const void* context, double x_m, double y_m) noexcept {
  const auto* m = static_cast<const TMap*>(context);
  const int32_t ix = TMap::cx(x_m);
  const int32_t iy = TMap::cy(y_m);
  if (ix < 0 || iy < 0 || ix >= TMap::kNx || iy >= TMap::kNy) return 255;
  return m->cells[static_cast<std::size_t>(iy * TMap::kNx + ix)];
}

// The dead-end rule of the tests below: a frontier ahead is 6 lattice cells (the 2 m wide
// ends of the T's arms have 10) within 24 m, checked every 5th step, none for 1 s (or a
// failing end-point for 1 s) is a dead end, and a frontier close behind is not. The closed
// loop's defaults (30 cells within 6 m, every 2nd step, 0.3 s and 0.5 s) end a narrow arm's
// exploration by the end-point rule at once; these tests are about where the dead ends
// lead.
void old_dead_end_rule(ExplorerConfig& c) {
  c.behind_frontier_m = 0.0;
  c.frontier_radius_m = 24.0;
  c.dead_end_time_s = 1.0;
  c.min_frontier_cells = 6;
  c.frontier_every = 5;
  c.no_frontier_time_s = 1.0;
}

ExplorerConfig map_config() {
  ExplorerConfig c;
  old_dead_end_rule(c);
  c.frontier.map_origin_m = {0.0, -12.5};
  c.frontier.map_size_x_m = TMap::kNx * TMap::kRes;
  c.frontier.map_size_y_m = TMap::kNy * TMap::kRes;
  c.frontier.map_resolution_m = TMap::kRes;
  return c;
}

bool tmap_bounds(const void*, Eigen::Vector2d& lo_m, Eigen::Vector2d& hi_m) noexcept {
  lo_m = {0.5, -10.0};  // the stem and the bar: what TMap knows
  hi_m = {21.0, 10.0};
  return true;
}

ExplorerDecision map_step(Driver& d, const TMap& m, const Eigen::Vector2d& p, double yaw,
                          EndpointStatus ep, bool with_bounds = false) {
  const LaserScan closed = closed_scan();
  ExplorerInput in;
  in.time_s = d.t;
  in.pose.position_m = Eigen::Vector3d(p.x(), p.y(), 0.5);
  in.pose.yaw_rad = yaw;
  in.scan = &closed;
  in.endpoint.status = ep;
  in.endpoint.filtered_m = p;
  in.has_plan = true;
  in.plan_status = AstarStatus::kFound;
  in.map.context = &m;
  in.map.value_at = &tmap_value;
  if (with_bounds) in.map.known_bounds = &tmap_bounds;
  in.map.resolution_m = TMap::kRes;
  d.t += 0.1;
  return d.explorer.step(in);
}

TEST(Explorer, WithAMapADeadEndLeadsToTheNearestFrontierThenHome) {
  TMap m;
  m.set(19.0, 6.0, 21.0, 10.0, 255);  // the bar's north end is still unknown
  Driver d = make_driver(map_config());
  ASSERT_TRUE(d.explorer.uses_frontier_search());
  // Fly the stem and into the bar's south arm, then hit its (known) end.
  for (double x = 1.0; x <= 20.0; x += 0.2) map_step(d, m, {x, 0.0}, 0.0, EndpointStatus::kOk);
  // Heading south into the known arm there is no frontier ahead, and at its end no
  // candidate: either makes the dead end.
  ExplorerDecision dec;
  double y = 0.0;
  for (; y >= -9.0 && !dec.dead_end; y -= 0.2) {
    dec = map_step(d, m, {20.0, y}, -90.0 * kDeg, EndpointStatus::kOk);
  }
  int steps = 0;
  while (!dec.dead_end && ++steps < 50) {
    dec = map_step(d, m, {20.0, -9.0}, -90.0 * kDeg, EndpointStatus::kNoCandidate);
  }
  ASSERT_TRUE(dec.dead_end);
  const double dead_end_y = y;
  ASSERT_EQ(dec.mode, ExplorerMode::kReturn);
  ASSERT_GE(dec.path_count, 2U);
  EXPECT_FALSE(dec.path_is_trail);  // a map route: flown through plans only
  const Eigen::Vector3d target = dec.path_m[dec.path_count - 1];
  EXPECT_NEAR(target.x(), 20.0, 0.8);
  EXPECT_NEAR(target.y(), 5.9, 0.4);  // the edge of the unknown north end
  ASSERT_TRUE(dec.goal_override);
  EXPECT_NEAR(dec.goal_m.y() - dead_end_y, 3.0, 0.3);  // 3 m on along the route, north
  // Fly the route: at the frontier the explorer commits on into the unknown (north).
  for (y = dead_end_y; y <= target.y() + 1e-9 && dec.mode == ExplorerMode::kReturn; y += 0.2) {
    dec = map_step(d, m, {20.0, y}, 90.0 * kDeg, EndpointStatus::kOk);
  }
  ASSERT_EQ(dec.mode, ExplorerMode::kExplore);
  ASSERT_TRUE(dec.goal_override);
  EXPECT_GT(dec.goal_m.y(), target.y() + 3.0);
  EXPECT_EQ(d.explorer.frontiers_given_up(), 1U);
  // The north end turns out to be a dead end too; now nothing is left: home by the map.
  m.set(19.0, 6.0, 21.0, 10.0, 0);
  steps = 0;
  do {
    dec = map_step(d, m, {20.0, 9.0}, 90.0 * kDeg, EndpointStatus::kNoCandidate);
  } while (!dec.dead_end && ++steps < 100);
  ASSERT_TRUE(dec.dead_end);
  ASSERT_EQ(dec.mode, ExplorerMode::kHome);
  ASSERT_GE(dec.path_count, 2U);
  // The route ends at home itself, not at the search's last cell within 1 m of it.
  EXPECT_LT((dec.path_m[dec.path_count - 1].head<2>() - Eigen::Vector2d(1.0, 0.0)).norm(), 1e-9);
  // Fly home along the route's points: done there, hovering over the start.
  const std::vector<Eigen::Vector3d> route(dec.path_m, dec.path_m + dec.path_count);
  for (std::size_t i = 1; i < route.size() && dec.mode == ExplorerMode::kHome; ++i) {
    const Eigen::Vector2d a = route[i - 1].head<2>();
    const Eigen::Vector2d b = route[i].head<2>();
    const int n = static_cast<int>((b - a).norm() / 0.2) + 1;
    for (int k = 1; k <= n && dec.mode == ExplorerMode::kHome; ++k) {
      dec = map_step(d, m, a + (b - a) * (static_cast<double>(k) / n), 0.0, EndpointStatus::kOk);
    }
  }
  EXPECT_EQ(dec.mode, ExplorerMode::kDone);
  EXPECT_TRUE(dec.path_is_trail);
  ASSERT_EQ(dec.path_count, 1U);
  EXPECT_NEAR(dec.path_m[0].x(), 1.0, 1e-9);
}

// Flies the stem and down the bar to its south end, until the dead end there.
ExplorerDecision fly_to_the_bars_end(Driver& d, const TMap& m, bool with_bounds) {
  for (double x = 1.0; x <= 20.0; x += 0.2) map_step(d, m, {x, 0.0}, 0.0, EndpointStatus::kOk, with_bounds);
  ExplorerDecision dec;
  for (double y = 0.0; y >= -9.0 && !dec.dead_end; y -= 0.2) {
    dec = map_step(d, m, {20.0, y}, -90.0 * kDeg, EndpointStatus::kOk, with_bounds);
  }
  for (int steps = 0; !dec.dead_end && steps < 50; ++steps) {
    dec = map_step(d, m, {20.0, -9.0}, -90.0 * kDeg, EndpointStatus::kNoCandidate, with_bounds);
  }
  return dec;
}

// On a map with nothing unknown left, the dead end at the bar's south end sends the
// explorer home along a map route.
ExplorerDecision fly_to_home_route(Driver& d, const TMap& m) {
  ExplorerDecision dec = fly_to_the_bars_end(d, m, false);
  if (!dec.dead_end || dec.mode != ExplorerMode::kHome) return dec;
  // Home along the trail until the next map search (every route_refresh_every steps)
  // gives the route.
  for (int steps = 0; dec.path_is_trail && steps < 20; ++steps) {
    dec = map_step(d, m, {20.0, -9.0}, 90.0 * kDeg, EndpointStatus::kOk);
  }
  return dec;
}

TEST(Explorer, AFrontierCloseBehindEndsTheWayAheadAtOnce) {
  // Flying east along the stem from x = 4 m with the bar's north end unknown ahead (a
  // frontier ahead, so the end-point rule would go on), and the stem's west end unknown
  // 1.5 m behind: taken now, not come back for after the whole T.
  for (const double behind_m : {0.0, 3.0}) {
    TMap m;
    m.set(19.0, 6.0, 21.0, 10.0, 255);
    m.set(0.5, -1.0, 2.5, 1.0, 255);
    ExplorerConfig c = map_config();
    c.behind_frontier_m = behind_m;
    Driver d = make_driver(c);
    ExplorerDecision dec;
    for (int i = 0; i < 20 && !dec.dead_end; ++i) dec = map_step(d, m, {4.0 + 0.02 * i, 0.0}, 0.0, EndpointStatus::kOk);
    if (behind_m == 0.0) {
      EXPECT_FALSE(dec.dead_end);
      EXPECT_EQ(dec.mode, ExplorerMode::kExplore);
      continue;
    }
    ASSERT_TRUE(dec.dead_end);
    ASSERT_EQ(dec.mode, ExplorerMode::kReturn);
    ASSERT_GE(dec.path_count, 1U);
    EXPECT_NEAR(dec.path_m[dec.path_count - 1].x(), 2.5, 0.3);  // the west end's edge
    ASSERT_TRUE(dec.goal_override);
    EXPECT_LT(dec.goal_m.x(), 4.0);  // planned back west
  }
}

TEST(Explorer, AtAFrontierSeenThroughOnTheWayTheNextOneIsTakenAtOnce) {
  // The dead end at the bar's south end sends the explorer north to the unknown north end;
  // a metre before it gets there the scans show the north end (rock at y = 10 m). At the
  // frontier there is nothing on to commit to: the next frontier (none: home) at once,
  // not a goal on into the rock beyond.
  TMap m;
  m.set(19.0, 6.0, 21.0, 10.0, 255);
  Driver d = make_driver(map_config());
  ExplorerDecision dec = fly_to_the_bars_end(d, m, false);
  ASSERT_TRUE(dec.dead_end);
  ASSERT_EQ(dec.mode, ExplorerMode::kReturn);
  const double target_y = dec.path_m[dec.path_count - 1].y();
  double y = -9.0;
  for (; y <= target_y - 1.0 && dec.mode == ExplorerMode::kReturn; y += 0.2) {
    dec = map_step(d, m, {20.0, y}, 90.0 * kDeg, EndpointStatus::kOk);
  }
  ASSERT_EQ(dec.mode, ExplorerMode::kReturn);
  m.set(19.0, 6.0, 21.0, 10.0, 0);
  dec = map_step(d, m, {20.0, target_y}, 90.0 * kDeg, EndpointStatus::kOk);
  EXPECT_EQ(dec.mode, ExplorerMode::kHome);
  EXPECT_EQ(d.explorer.frontiers_given_up(), 1U);
  ASSERT_GE(dec.path_count, 1U);
  EXPECT_LT(dec.path_m[dec.path_count - 1].y(), target_y);  // home lies south-west
}

TEST(Explorer, SwingingBackAndForthOnARouteIsNoProgress) {
  TMap m;
  Driver d = make_driver(map_config());
  ExplorerDecision dec = fly_to_home_route(d, m);
  ASSERT_EQ(dec.mode, ExplorerMode::kHome);
  ASSERT_FALSE(dec.path_is_trail);  // the map route home
  const uint32_t dead_ends = d.explorer.dead_ends();
  // Swing 2 m down and up the bar's end, over and over: moving (more than no_progress_m
  // from where it was), but never nearer home. After no_progress_time_s (8 s) that is a
  // dead end, and the vehicle takes its own trail home.
  bool gave_up = false;
  const double t0 = d.t;
  for (int k = 0; k < 200 && !gave_up; ++k) {
    const double y = -9.0 - 2.0 * std::abs(std::sin(0.1 * k));
    dec = map_step(d, m, {20.0, y}, 90.0 * kDeg, EndpointStatus::kOk);
    gave_up = dec.dead_end;
  }
  // Not before the no-progress time from the route's start (at most 2 s before t0), and
  // not much after it.
  EXPECT_GE(d.t - t0, 8.0 - 2.0);
  EXPECT_LE(d.t - t0, 8.0 + 0.5);
  ASSERT_TRUE(gave_up);
  EXPECT_EQ(d.explorer.dead_ends(), dead_ends + 1);
  EXPECT_EQ(dec.mode, ExplorerMode::kHome);
  EXPECT_TRUE(dec.path_is_trail);  // its own trail home now
}

TEST(Explorer, ApproachingSlowlyAlongTheRouteIsProgress) {
  TMap m;
  Driver d = make_driver(map_config());
  ExplorerDecision dec = fly_to_home_route(d, m);
  ASSERT_EQ(dec.mode, ExplorerMode::kHome);
  ASSERT_FALSE(dec.path_is_trail);  // the map route home
  const uint32_t dead_ends = d.explorer.dead_ends();
  // Along the route home at 0.2 m/s (a metre every 5 s, under the 8 s): never a dead end.
  ASSERT_GE(dec.path_count, 2U);
  const std::vector<Eigen::Vector3d> route(dec.path_m, dec.path_m + dec.path_count);
  double flown_m = 0.0;
  for (std::size_t i = 1; i < route.size() && flown_m < 12.0; ++i) {
    const Eigen::Vector2d a = route[i - 1].head<2>();
    const Eigen::Vector2d b = route[i].head<2>();
    const int n = static_cast<int>((b - a).norm() / 0.02) + 1;
    for (int k = 1; k <= n && flown_m < 12.0; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      dec = map_step(d, m, p, 90.0 * kDeg, EndpointStatus::kOk);
      flown_m += (b - a).norm() / n;
      ASSERT_FALSE(dec.dead_end) << "after " << flown_m << " m at (" << p.x() << ", " << p.y() << ")";
    }
  }
  EXPECT_GE(flown_m, 12.0);
  EXPECT_EQ(d.explorer.dead_ends(), dead_ends);
}

TEST(Explorer, WithoutAMapExtentTheSearchCoversTheKnownMap) {
  TMap m;
  m.set(19.0, 6.0, 21.0, 10.0, 255);  // the bar's north end is still unknown
  ExplorerConfig c;
  old_dead_end_rule(c);
  c.frontier.map_resolution_m = TMap::kRes;
  c.frontier.map_lattice_m = {0.0, -12.5};
  c.frontier_max_cells = 1U << 16;  // 65536 cells of 0.2 m: the 21 m x 20 m known map fits
  Driver d = make_driver(c);
  ASSERT_TRUE(d.explorer.uses_frontier_search());
  const ExplorerDecision dec = fly_to_the_bars_end(d, m, true);
  ASSERT_TRUE(dec.dead_end);
  ASSERT_EQ(dec.mode, ExplorerMode::kReturn);
  ASSERT_GE(dec.path_count, 2U);
  EXPECT_NEAR(dec.path_m[dec.path_count - 1].y(), 5.9, 0.4);  // the unknown north end
  EXPECT_EQ(d.explorer.frontier_areas_cut(), 0U);
}

}  // namespace
}  // namespace adit

namespace adit {
namespace {

TEST(Explorer, NoFrontierFromACutOffPocketIsNotTheEndTheSearchRunsAgainOnTheWay) {
  // A niche 0.3 m wide off the stem, too narrow for the search's clearance: from inside it
  // the search reaches neither the bar's unknown north end nor home. That is no proof that
  // nothing is left: HOME, but back on the stem the next search finds the frontier.
  TMap m;
  m.set(19.0, 6.0, 21.0, 10.0, 255);  // the bar's north end is still unknown
  m.set(10.0, -4.0, 10.3, -1.0, 0);   // the niche
  // The dead end at the niche's bottom: the 1.8 s down it, facing its end, see no frontier
  // ahead either, so the timer must outlast them.
  ExplorerConfig c = map_config();
  c.no_frontier_time_s = 3.0;
  Driver d = make_driver(c);
  for (double x = 1.0; x <= 10.15; x += 0.2) map_step(d, m, {x, 0.0}, 0.0, EndpointStatus::kOk);
  for (double y = 0.0; y >= -3.5; y -= 0.2) map_step(d, m, {10.15, y}, -90.0 * kDeg, EndpointStatus::kOk);
  ExplorerDecision dec;
  for (int steps = 0; !dec.dead_end && steps < 50; ++steps) {
    dec = map_step(d, m, {10.15, -3.5}, -90.0 * kDeg, EndpointStatus::kNoCandidate);
  }
  ASSERT_TRUE(dec.dead_end);
  ASSERT_EQ(dec.mode, ExplorerMode::kHome);
  EXPECT_TRUE(dec.path_is_trail);  // no map route home from the pocket: the breadcrumbs
  // Back up the niche to the stem, as the trail leads.
  for (double y = -3.5; y <= 0.0 && dec.mode == ExplorerMode::kHome; y += 0.2) {
    dec = map_step(d, m, {10.15, y}, 90.0 * kDeg, EndpointStatus::kOk);
  }
  for (int steps = 0; steps < 12 && dec.mode == ExplorerMode::kHome; ++steps) {
    dec = map_step(d, m, {10.15, 0.0}, 180.0 * kDeg, EndpointStatus::kOk);
  }
  ASSERT_EQ(dec.mode, ExplorerMode::kReturn);
  ASSERT_GE(dec.path_count, 2U);
  EXPECT_NEAR(dec.path_m[dec.path_count - 1].y(), 5.9, 0.4);  // the unknown north end
}

}  // namespace
}  // namespace adit
