// The Explorer flying a map route that doubles back round a wall (issue 16): the goal it
// hands A* stays on the vehicle's side of the wall, and a vehicle that flies the route
// off its points (corners cut, a corridor flown 0.9 m beside the route's line) still
// makes progress along it and gets home.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "stages/exploration.h"

namespace adit {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A room below a corridor on a 0.05 m map, everything known: the room x 1..15 m,
// y -3..-0.5 m; a wall 0.2 m thick between them (y -0.5..-0.3 m) from x = 1 to 13 m,
// so that the only way between them is the 2 m door at its east end; the corridor x 1..15
// m, y -0.3..1.7 m. Rock elsewhere.
struct RoomMap {
  static constexpr double kRes = 0.05;
  static constexpr int32_t kNx = 340;  // 0 .. 17 m
  static constexpr int32_t kNy = 160;  // -4 .. 4 m
  std::vector<uint8_t> cells = std::vector<uint8_t>(static_cast<std::size_t>(kNx * kNy), 100);
  static int32_t cx(double x) { return static_cast<int32_t>(std::floor(x / kRes + 1e-9)); }
  static int32_t cy(double y) { return static_cast<int32_t>(std::floor((y + 4.0) / kRes + 1e-9)); }
  void set(double x0, double y0, double x1, double y1, uint8_t v) {
    for (int32_t iy = cy(y0); iy < cy(y1); ++iy)
      for (int32_t ix = cx(x0); ix < cx(x1); ++ix) cells[static_cast<std::size_t>(iy * kNx + ix)] = v;
  }
  RoomMap() {
    set(1.0, -3.0, 15.0, 1.7, 0);
    set(1.0, -0.5, 13.0, -0.3, 100);  // the wall, open from x = 13 m
  }
};

uint8_t room_value(const void* context, double x_m, double y_m) noexcept {
  const auto* m = static_cast<const RoomMap*>(context);
  const int32_t ix = RoomMap::cx(x_m);
  const int32_t iy = RoomMap::cy(y_m);
  if (ix < 0 || iy < 0 || ix >= RoomMap::kNx || iy >= RoomMap::kNy) return 255;
  return m->cells[static_cast<std::size_t>(iy * RoomMap::kNx + ix)];
}

struct Flight {
  Explorer explorer;
  RoomMap map;
  double t = 0.0;
  ExplorerDecision step(const Eigen::Vector2d& p, EndpointStatus ep = EndpointStatus::kOk) {
    LaserScan closed;
    closed.count = 48;
    closed.angle_min_rad = -120.0 * kDeg;
    closed.angle_increment_rad = 5.0 * kDeg;
    for (uint32_t i = 0; i < closed.count; ++i) closed.ranges_m[i] = 1.0F;
    ExplorerInput in;
    in.time_s = t;
    in.pose.position_m = Eigen::Vector3d(p.x(), p.y(), 0.5);
    in.scan = &closed;
    in.endpoint.status = ep;
    in.endpoint.filtered_m = p;
    in.has_plan = true;
    in.plan_status = AstarStatus::kFound;
    in.map.context = &map;
    in.map.value_at = &room_value;
    in.map.resolution_m = RoomMap::kRes;
    t += 0.1;
    return explorer.step(in);
  }
};

Flight make_flight() {
  ExplorerConfig c;
  // Nothing is unknown, so no frontier is ever ahead: that dead end is left out here, the
  // one at (5, -1.2) is the end-point rule's (no candidate).
  c.no_frontier_time_s = 100.0;
  c.frontier.map_origin_m = {0.0, -4.0};
  c.frontier.map_size_x_m = RoomMap::kNx * RoomMap::kRes;
  c.frontier.map_size_y_m = RoomMap::kNy * RoomMap::kRes;
  c.frontier.map_resolution_m = RoomMap::kRes;
  auto e = Explorer::create(c);
  EXPECT_TRUE(e) << e.error().message;
  return Flight{std::move(*e), RoomMap{}, 0.0};
}

// Home at the corridor's west end; flown from there east, through the door and west along
// the room to (5, -1.2), 0.7 m below the wall, where the end-point rule finds nothing: the
// map holds nothing unknown, so the dead end is HOME, on a map route round the wall.
ExplorerDecision fly_into_the_room(Flight& f) {
  const Eigen::Vector2d legs[] = {{2.0, 0.8}, {14.0, 0.8}, {14.0, -1.2}, {5.0, -1.2}};
  for (std::size_t i = 1; i < 4; ++i) {
    const Eigen::Vector2d a = legs[i - 1];
    const Eigen::Vector2d b = legs[i];
    const int n = static_cast<int>((b - a).norm() / 0.2);
    for (int k = 0; k < n; ++k) f.step(a + (b - a) * (static_cast<double>(k) / n));
  }
  ExplorerDecision d;
  for (int k = 0; k < 40 && !d.dead_end; ++k) d = f.step(legs[3], EndpointStatus::kNoCandidate);
  return d;
}

TEST(ExplorerRoute, TheGoalStaysOnTheVehiclesSideOfTheWallItsRouteGoesRound) {
  Flight f = make_flight();
  ExplorerDecision d = fly_into_the_room(f);
  ASSERT_TRUE(d.dead_end);
  ASSERT_EQ(d.mode, ExplorerMode::kHome);
  ASSERT_FALSE(d.path_is_trail);  // the map route, east to the door and back west
  ASSERT_GE(d.path_count, 3U);
  ASSERT_GT(d.path_m[1].x(), 10.0);
  // Its corridor leg passes within 2 m of the vehicle, across the wall: still the goal is
  // the route 3 m on from here in the room, east towards the door, whatever the vehicle
  // does meanwhile (here: hovers while A* plans).
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(d.goal_override);
    EXPECT_LT(d.goal_m.y(), -0.5) << "step " << k << ": goal (" << d.goal_m.x() << ", " << d.goal_m.y() << ")";
    EXPECT_GT(d.goal_m.x(), 7.0) << "step " << k;
    d = f.step({5.0, -1.2});
    ASSERT_EQ(d.mode, ExplorerMode::kHome);
  }
}

TEST(ExplorerRoute, FlyingBesideTheRouteIsProgressAlongItAllTheWayHome) {
  Flight f = make_flight();
  ExplorerDecision d = fly_into_the_room(f);
  ASSERT_TRUE(d.dead_end);
  ASSERT_EQ(d.mode, ExplorerMode::kHome);
  ASSERT_FALSE(d.path_is_trail);
  const std::vector<Eigen::Vector3d> route(d.path_m, d.path_m + d.path_count);
  // Where the route runs west along the corridor (its lowest y north of the wall).
  double corridor_y = 1e9;
  for (const Eigen::Vector3d& q : route) {
    if (q.y() > -0.3) corridor_y = std::min(corridor_y, q.y());
  }
  ASSERT_LT(corridor_y, 0.8);
  // East along the room, the door's corner cut, then west 0.9 m beside the route's line
  // (farther than arrive_m from each of its points), and at last to its end.
  const double y = corridor_y + 0.9;
  const Eigen::Vector2d legs[] = {{5.0, -1.2}, {12.6, -1.2}, {14.0, 0.0}, {13.5, y},
                                  {route.back().x(), y}, route.back().head<2>()};
  const uint32_t dead_ends = f.explorer.dead_ends();
  for (std::size_t i = 1; i < 6 && d.mode == ExplorerMode::kHome; ++i) {
    const Eigen::Vector2d a = legs[i - 1];
    const Eigen::Vector2d b = legs[i];
    const int n = static_cast<int>((b - a).norm() / 0.1) + 1;  // 1 m/s
    for (int k = 1; k <= n && d.mode == ExplorerMode::kHome; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      d = f.step(p);
      ASSERT_FALSE(d.dead_end) << "at (" << p.x() << ", " << p.y() << ")";
      if (d.mode == ExplorerMode::kHome && i == 4 && (p - route.back().head<2>()).norm() > 4.0) {
        // In the corridor the goal leads on west, ahead of the vehicle.
        EXPECT_LT(d.goal_m.x(), p.x() - 1.0) << "at (" << p.x() << ", " << p.y() << ")";
      }
    }
  }
  EXPECT_EQ(d.mode, ExplorerMode::kDone);
  EXPECT_EQ(f.explorer.dead_ends(), dead_ends);
}

}  // namespace
}  // namespace adit
