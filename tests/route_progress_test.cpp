// Route progress (stages/route_progress.h) against a brute-force walk of the route: the
// point flown towards, arrival, the distance to go and the point ahead, on random routes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "stages/route_progress.h"

namespace adit {
namespace {

double to_go_oracle(const std::vector<Eigen::Vector2d>& route, uint32_t next, const Eigen::Vector2d& p) {
  double d = (route[next] - p).norm();
  for (std::size_t i = next; i + 1 < route.size(); ++i) d += (route[i + 1] - route[i]).norm();
  return d;
}

// Where `a` lies along "p, then route[next..]": the arc length to the first leg that holds
// it (within 1e-9 m), -1 when none does.
double arc_length_to(const std::vector<Eigen::Vector2d>& route, uint32_t next, const Eigen::Vector2d& p,
                     const Eigen::Vector2d& a) {
  std::vector<Eigen::Vector2d> legs{p};
  for (std::size_t i = next; i < route.size(); ++i) legs.push_back(route[i]);
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < legs.size(); ++i) {
    const Eigen::Vector2d d = legs[i + 1] - legs[i];
    const double len = d.norm();
    const double t = len > 0.0 ? std::clamp((a - legs[i]).dot(d) / (len * len), 0.0, 1.0) : 0.0;
    if ((legs[i] + t * d - a).norm() < 1e-9) return s + t * len;
    s += len;
  }
  return -1.0;
}

TEST(RouteProgress, MatchesABruteForceWalkOnRandomRoutes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::uniform_int_distribution<int> n_points(1, 12);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Eigen::Vector2d> route(static_cast<std::size_t>(n_points(rng)));
    for (Eigen::Vector2d& q : route) q = {u(rng), u(rng)};
    const auto count = static_cast<uint32_t>(route.size());
    const Eigen::Vector2d p(u(rng), u(rng));
    const uint32_t next = static_cast<uint32_t>(trial) % count;
    const double arrive = 0.7;
    const RouteProgress r = advance_route(route.data(), count, next, p, arrive);
    // The point flown towards: never behind `next`, at most 8 on (the window) plus the
    // points passed within arrive_m; every point skipped after the window's nearest is
    // within arrive_m of p.
    ASSERT_GE(r.next, next);
    ASSERT_LT(r.next, count);
    EXPECT_NEAR(r.remaining_m, to_go_oracle(route, r.next, p), 1e-9);
    const bool at_end = r.next + 1 == count && (route.back() - p).norm() < arrive;
    EXPECT_EQ(r.arrived, at_end);
    // The point ahead: on the route, 3 m along it from p, or its end when it is shorter.
    const Eigen::Vector2d a = route_point_ahead(route.data(), count, r.next, p, 3.0);
    EXPECT_NEAR(arc_length_to(route, r.next, p, a), std::min(3.0, r.remaining_m), 1e-9);
  }
}

TEST(RouteProgress, PassesEveryPointWithinArrivalAndArrivesAtTheEnd) {
  // A straight route along x, points 0.5 m apart; the vehicle at x = 2.1: the nearest
  // point (2.0) and the next (2.5) are within 0.7 m, so it flies towards 3.0; the end is
  // reached within 0.7 m.
  std::vector<Eigen::Vector3d> route;  // 3D points: only x and y count
  for (int i = 0; i <= 8; ++i) route.emplace_back(0.5 * i, 0.0, 7.0);
  const auto count = static_cast<uint32_t>(route.size());
  RouteProgress r = advance_route(route.data(), count, 0, Eigen::Vector2d(2.1, 0.0), 0.7);
  EXPECT_FALSE(r.arrived);
  EXPECT_NEAR(route[r.next].x(), 3.0, 1e-12);
  EXPECT_NEAR(r.remaining_m, 4.0 - 2.1, 1e-9);
  r = advance_route(route.data(), count, r.next, Eigen::Vector2d(3.5, 0.1), 0.7);
  EXPECT_TRUE(r.arrived);
  EXPECT_EQ(r.next, count - 1);
  // The point ahead is on the route, 3 m on from the vehicle, and the route's end when
  // it is shorter.
  const Eigen::Vector2d a = route_point_ahead(route.data(), count, 2, Eigen::Vector2d(0.5, 0.0), 3.0);
  EXPECT_NEAR(a.x(), 3.5, 1e-9);
  const Eigen::Vector2d end = route_point_ahead(route.data(), count, 6, Eigen::Vector2d(3.0, 0.0), 3.0);
  EXPECT_NEAR(end.x(), 4.0, 1e-12);
}

TEST(RouteProgress, ARouteHomeGoesOnToHomeItselfUnlessItEndsThereOrIsFull) {
  std::vector<Eigen::Vector3d> route = {{0, 0, 1}, {3.0, 0.4, 1}, {0, 0, 0}};
  const Eigen::Vector3d home(3.5, 0.2, 1.5);
  EXPECT_EQ(route_on_to_home(route.data(), 2, 3, home), 3U);
  EXPECT_EQ(route[2], home);  // z too: the height of home
  EXPECT_EQ(route_on_to_home(route.data(), 3, 3, home), 3U);  // ends there already
  route[2] = {3.4, 0.2, 1.0};
  EXPECT_EQ(route_on_to_home(route.data(), 3, 3, home), 3U);  // full: kept as it is
  EXPECT_EQ(route[2], Eigen::Vector3d(3.4, 0.2, 1.0));
  std::vector<Eigen::Vector2d> flat = {{0, 0}, {3.5, 0.2}, {0, 0}, {0, 0}};
  EXPECT_EQ(route_on_to_home(flat.data(), 2, 4, Eigen::Vector2d(3.5, 0.2)), 2U);
  EXPECT_EQ(route_on_to_home(flat.data(), 2, 4, Eigen::Vector2d(4.0, 0.2)), 3U);
  EXPECT_EQ(flat[2], Eigen::Vector2d(4.0, 0.2));
}

}  // namespace
}  // namespace adit
