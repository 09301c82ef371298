#pragma once
// Progress along a route of world points (the frontier search's path, flown by the
// Explorer in RETURN/HOME and by the nearest-frontier baseline): one rule for both, so
// that the two explorers judge "arrived" and "getting there" alike.
//
// Points are Eigen 2D or 3D vectors; only x and y count. Thread-safety: pure functions,
// noexcept, no allocation.
#include <algorithm>
#include <cstdint>

#include <Eigen/Core>

namespace adit {

struct RouteProgress {
  uint32_t next = 0;         // the route point flown towards
  bool arrived = false;      // within arrive_m of the last point, every other one passed
  double remaining_m = 0.0;  // to `next`, then along the route to its end
};

// How far from the vehicle a leg of the route may lie and still be taken as the one flown
// along (metres): within half of A*'s 5 m frame, so that the goal A* gets is one it can
// plan to.
inline constexpr double kRouteReachM = 2.0;

// Distance (metres, in the plane) from p to the segment a-b.
template <typename Point>
double distance_to_leg(const Eigen::Vector2d& p, const Point& a, const Point& b) noexcept {
  const Eigen::Vector2d a2 = a.template head<2>();
  const Eigen::Vector2d ab = b.template head<2>() - a2;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a2).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a2 + s * ab - p).norm();
}

// From `next` (the point flown towards so far): the end of the leg nearest p among the leg
// into `next` and the legs up to 8 points on, up to the first leg farther than reach_m
// from p; then on past every point within arrive_m. The distance to go is to that point
// and then along the route, not straight to a later point (that line may cross rock).
// count >= 1.
// Until 25 Dec it took the nearest of the next 8 points, unbounded, and that jumped across
// walls: on willow-full a route east out of a room through its door and back west along
// the corridor behind the room's wall had its corridor points nearest; the goal 3 m on from
// them lay across the wall, A* found no path in its 5 m frame, the vehicle hovered, and
// every frontier routed through that door was given up (40 of them in 320 s). And a point
// passed farther than arrive_m away stayed the nearest (the distance to go grew) until the
// vehicle was halfway along the next leg: a vehicle flying a corridor's middle beside a
// route that hugs one wall made no progress by that measure.
template <typename Point>
RouteProgress advance_route(const Point* route, uint32_t count, uint32_t next, const Eigen::Vector2d& p,
                            double arrive_m, double reach_m = kRouteReachM) noexcept {
  RouteProgress r;
  r.next = next;
  double best = next > 0 ? distance_to_leg(p, route[next - 1], route[next])
                         : (route[next].template head<2>() - p).norm();
  for (uint32_t i = next + 1; i < count && i < next + 8; ++i) {
    const double d = distance_to_leg(p, route[i - 1], route[i]);
    if (d > reach_m) break;
    if (d < best) {
      best = d;
      r.next = i;
    }
  }
  const double arrive2 = arrive_m * arrive_m;
  while (r.next + 1 < count && (route[r.next].template head<2>() - p).squaredNorm() < arrive2) ++r.next;
  r.arrived = r.next + 1 == count && (route[count - 1].template head<2>() - p).squaredNorm() < arrive2;
  r.remaining_m = (route[r.next].template head<2>() - p).norm();
  for (uint32_t i = r.next; i + 1 < count; ++i) {
    r.remaining_m += (route[i + 1].template head<2>() - route[i].template head<2>()).norm();
  }
  return r;
}

// The point ahead_m along the route from `p` (straight to route[next], then along it); the
// route's end when it is shorter. The goal handed to A*, so that it plans the metres ahead
// with its own clearance. count >= 1.
template <typename Point>
Eigen::Vector2d route_point_ahead(const Point* route, uint32_t count, uint32_t next, const Eigen::Vector2d& p,
                                  double ahead_m) noexcept {
  Eigen::Vector2d from = p;
  double left = ahead_m;
  for (uint32_t i = next; i < count; ++i) {
    const Eigen::Vector2d to = route[i].template head<2>();
    const double len = (to - from).norm();
    if (len >= left) return from + (left / len) * (to - from);
    left -= len;
    from = to;
  }
  return route[count - 1].template head<2>();
}

// A search route home (FrontierSearch::search_goal) ends at the first traversable cell
// within 1 m of home; the route goes on to home itself, flown before and so flyable, where
// DONE is judged. Appends `home` unless the route already ends there or is full
// (capacity points); returns the new count. count >= 1.
template <typename Point>
uint32_t route_on_to_home(Point* route, uint32_t count, uint32_t capacity, const Point& home) noexcept {
  if (count < capacity && (route[count - 1].template head<2>() - home.template head<2>()).norm() > 1e-6) {
    route[count++] = home;
  }
  return count;
}

}  // namespace adit
