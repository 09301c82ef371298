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

// From `next` (the point flown towards so far): the nearest of the next 8 points, then on
// past every one within arrive_m. The distance to go is to that point and then along the
// route, not straight to a later point (that line may cross rock). count >= 1.
template <typename Point>
RouteProgress advance_route(const Point* route, uint32_t count, uint32_t next, const Eigen::Vector2d& p,
                            double arrive_m) noexcept {
  RouteProgress r;
  uint32_t best = next;
  double best_d2 = 1e300;
  for (uint32_t i = next; i < std::min(count, next + 8); ++i) {
    const double d2 = (route[i].template head<2>() - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  r.next = best;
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

}  // namespace adit
