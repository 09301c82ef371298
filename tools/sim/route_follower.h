#pragma once
// RouteFollower: the scripted vehicle of `adit run` (issue 2). It moves along a route
// polyline at constant speed; its position at time t is the point at arc length
// speed * t (clamped to the route's end), its yaw the current segment's direction
// (radians, CCW from +x), z interpolated linearly between the vertices' heights.
// Thread-safety: sample() is const and reentrant; no allocation after create().
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/pose.h"

namespace adit::sim {

class RouteFollower {
 public:
  // Errors: fewer than 2 points, a non-finite point, a zero-length segment, speed <= 0.
  static Expected<RouteFollower> create(std::vector<Eigen::Vector3d> route_m,
                                        double speed_mps = 2.0) {
    if (!(std::isfinite(speed_mps) && speed_mps > 0.0)) {
      return make_error("route: speed_mps must be > 0, got " + std::to_string(speed_mps));
    }
    if (route_m.size() < 2) return make_error("route: needs at least 2 points");
    RouteFollower r;
    r.points_ = std::move(route_m);
    r.speed_mps_ = speed_mps;
    r.cumulative_m_.assign(r.points_.size(), 0.0);
    for (std::size_t i = 0; i < r.points_.size(); ++i) {
      if (!r.points_[i].allFinite()) {
        return make_error("route: point " + std::to_string(i) + " is not finite");
      }
      if (i == 0) continue;
      const double d = (r.points_[i] - r.points_[i - 1]).head<2>().norm();
      if (!(d > 1e-9)) {
        return make_error("route: segment " + std::to_string(i - 1) + " has zero length");
      }
      r.cumulative_m_[i] = r.cumulative_m_[i - 1] + d;
    }
    return r;
  }

  // Pose at time t_s (seconds since start; negative = start). Horizontal arc length only.
  Pose sample(double t_s) const noexcept {
    const double s = std::clamp(speed_mps_ * (std::isfinite(t_s) ? t_s : 0.0), 0.0, length_m());
    // Segment i spans [cumulative_m_[i], cumulative_m_[i + 1]].
    auto it = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), s);
    std::size_t i = static_cast<std::size_t>(it - cumulative_m_.begin());
    i = std::clamp<std::size_t>(i, 1, points_.size() - 1) - 1;
    const double seg = cumulative_m_[i + 1] - cumulative_m_[i];
    const double u = std::clamp((s - cumulative_m_[i]) / seg, 0.0, 1.0);
    const Eigen::Vector3d d = points_[i + 1] - points_[i];
    Pose p;
    p.position_m = points_[i] + u * d;
    p.yaw_rad = std::atan2(d.y(), d.x());
    return p;
  }

  double length_m() const noexcept { return cumulative_m_.back(); }
  double duration_s() const noexcept { return length_m() / speed_mps_; }
  bool finished(double t_s) const noexcept { return speed_mps_ * t_s >= length_m(); }
  double speed_mps() const noexcept { return speed_mps_; }
  const std::vector<Eigen::Vector3d>& points() const noexcept { return points_; }

 private:
  RouteFollower() = default;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> cumulative_m_;
  double speed_mps_ = 2.0;
};

}  // namespace adit::sim
