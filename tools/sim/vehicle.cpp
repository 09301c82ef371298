#include "tools/sim/vehicle.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tools/sim/world_metrics.h"

namespace adit::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
double wrap(double a) noexcept {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}
}  // namespace

Expected<Vehicle> Vehicle::create(const VehicleConfig& c, const Pose& start) {
  auto bad = [](const char* field, double v) {
    return make_error(std::string("vehicle: ") + field + " = " + std::to_string(v) +
                      " must be finite and > 0");
  };
  auto ok = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!ok(c.radius_m)) return bad("radius_m", c.radius_m);
  if (!ok(c.max_speed_mps)) return bad("max_speed_mps", c.max_speed_mps);
  if (!ok(c.max_accel_mps2)) return bad("max_accel_mps2", c.max_accel_mps2);
  if (!ok(c.max_yaw_rate_radps)) return bad("max_yaw_rate_radps", c.max_yaw_rate_radps);
  if (!ok(c.lookahead_m)) return bad("lookahead_m", c.lookahead_m);
  if (!ok(c.corner_deviation_m)) return bad("corner_deviation_m", c.corner_deviation_m);
  if (!ok(c.corner_preview_m) || c.corner_preview_m > 50.0)
    return bad("corner_preview_m (<= 50)", c.corner_preview_m);
  if (c.max_path_points == 0) return make_error("vehicle: max_path_points must be > 0");
  if (!start.position_m.allFinite() || !std::isfinite(start.yaw_rad))
    return make_error("vehicle: start pose is not finite");
  Vehicle v(c);
  v.state_.position_m = start.position_m;
  v.state_.yaw_rad = start.yaw_rad;
  v.path_.assign(c.max_path_points, Eigen::Vector3d::Zero());
  return v;
}

bool Vehicle::set_path(const Eigen::Vector3d* points_m, uint32_t count) noexcept {
  const uint32_t n = std::min(count, config_.max_path_points);
  uint32_t kept = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (points_m[i].allFinite()) path_[kept++] = points_m[i];
  }
  path_count_ = kept;
  return count <= config_.max_path_points && kept == n;
}

bool Vehicle::set_path(const PathView& path, const VoxelFrame& frame) noexcept {
  const uint32_t n = std::min({path.count, path.capacity, config_.max_path_points});
  for (uint32_t i = 0; i < n; ++i) path_[i] = frame.center_of(path.voxels[i]);
  path_count_ = n;
  return n == path.count;
}

Eigen::Vector3d Vehicle::pursuit_target(double* remaining_m,
                                        double* corner_speed_mps) const noexcept {
  const Eigen::Vector3d& p = state_.position_m;
  *corner_speed_mps = config_.max_speed_mps;
  if (path_count_ == 1) {
    *remaining_m = (path_[0] - p).norm();
    return path_[0];
  }
  // Nearest point on the polyline.
  std::size_t seg = 0;
  double seg_u = 0.0;
  double best = 1e300;
  for (uint32_t i = 0; i + 1 < path_count_; ++i) {
    const Eigen::Vector3d ab = path_[i + 1] - path_[i];
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - path_[i]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (path_[i] + u * ab - p).squaredNorm();
    if (d < best) {
      best = d;
      seg = i;
      seg_u = u;
    }
  }
  // Walk lookahead_m further along the path, and measure what remains to its end.
  double ahead = config_.lookahead_m;
  Eigen::Vector3d q = path_[seg] + seg_u * (path_[seg + 1] - path_[seg]);
  Eigen::Vector3d target = path_[path_count_ - 1];
  bool placed = false;
  double remaining = 0.0;
  for (std::size_t i = seg; i + 1 < path_count_; ++i) {
    const Eigen::Vector3d from = (i == seg) ? q : path_[i];
    const double len = (path_[i + 1] - from).norm();
    remaining += len;
    if (!placed && len >= ahead && len > 0.0) {
      target = from + (ahead / len) * (path_[i + 1] - from);
      placed = true;
    } else if (!placed) {
      ahead -= len;
    }
  }
  *remaining_m = remaining + std::sqrt(best);

  // Bends ahead: the path sampled every kSample metres from q, its direction at each
  // sample (over +-kSample) against the direction the vehicle flies now.
  constexpr double kSample = 0.25;
  constexpr int kMaxSamples = 201;  // corner_preview_m <= 50 m
  Eigen::Vector3d pts[kMaxSamples];
  int n = 0;
  pts[n++] = q;
  {
    double to_next = kSample;
    Eigen::Vector3d from = q;
    const int want = std::min(kMaxSamples, static_cast<int>(config_.corner_preview_m / kSample) + 2);
    for (std::size_t i = seg; i + 1 < path_count_ && n < want;) {
      const double len = (path_[i + 1] - from).norm();
      if (len >= to_next && len > 0.0) {
        from = from + (to_next / len) * (path_[i + 1] - from);
        pts[n++] = from;
        to_next = kSample;
      } else {
        to_next -= len;
        from = path_[++i];
      }
    }
  }
  Eigen::Vector3d heading = state_.velocity_mps;
  if (heading.norm() < 0.3 && n >= 3) heading = pts[2] - pts[0];
  if (heading.norm() > 1e-6 && n >= 3) {
    heading.normalize();
    const double a = config_.max_accel_mps2;
    double limit2 = config_.max_speed_mps * config_.max_speed_mps;
    for (int k = 1; k + 1 < n; ++k) {
      const Eigen::Vector3d h = pts[k + 1] - pts[k - 1];
      const double hn = h.norm();
      if (hn < 1e-6) continue;
      const double bend = 1.0 - std::clamp(h.dot(heading) / hn, -1.0, 1.0);  // 1 - cos
      if (bend < 1e-6) continue;
      const double corner2 = a * config_.corner_deviation_m / bend;
      limit2 = std::min(limit2, corner2 + 2.0 * a * kSample * (k - 1));
    }
    *corner_speed_mps = std::sqrt(limit2);
  }
  return target;
}

void Vehicle::step(double dt) noexcept {
  if (!(std::isfinite(dt) && dt > 0.0)) return;
  Eigen::Vector3d desired = Eigen::Vector3d::Zero();
  Eigen::Vector2d wanted_heading = Eigen::Vector2d::Zero();  // towards the pursuit target
  if (path_count_ > 0) {
    double remaining = 0.0;
    double corner_speed = config_.max_speed_mps;
    const Eigen::Vector3d target = pursuit_target(&remaining, &corner_speed);
    const Eigen::Vector3d to = target - state_.position_m;
    const double dist = to.norm();
    if (dist > 1e-6) {
      const Eigen::Vector2d dir2 = to.head<2>();
      wanted_heading = dir2;
      const double path_cap = std::min({config_.max_speed_mps, corner_speed,
                                        std::sqrt(2.0 * config_.max_accel_mps2 * remaining)});
      const double stop_cap = dir2.norm() > 1e-6 ? stop_speed_cap(dir2.normalized()) : config_.max_speed_mps;
      desired = (std::min(path_cap, stop_cap) / dist) * to;
      // No room at all that way: along the open direction that keeps the most of it.
      if (stop_cap <= 0.0 && dir2.norm() > 1e-6) desired = slide_velocity(dir2.normalized(), path_cap);
    }
  }
  // Whatever the path wants: no faster along the current motion than the vehicle can stop
  // within the envelope that way (a turn sweeps the velocity through directions nearer
  // the walls than the path's own).
  const Eigen::Vector2d v2 = state_.velocity_mps.head<2>();
  Eigen::Vector2d brake_dir = Eigen::Vector2d::Zero();  // non-zero: braking for the envelope
  if (envelope_.valid && v2.norm() > 0.05) {
    const Eigen::Vector2d u = v2.normalized();
    const double cap_u = stop_speed_cap(u);
    const double along = desired.head<2>().dot(u);
    if (along > cap_u) desired.head<2>() -= (along - cap_u) * u;
    if (v2.norm() > cap_u) brake_dir = u;  // too fast this way: slowing it goes first
  }
  // Acceleration-limited velocity change, then integrate. Braking for the envelope comes
  // first: its cap assumes the whole max_accel_mps2 stops the vehicle, so a turn flown at
  // the same time gets only what braking leaves. (Shared pro rata, a vehicle at 2 m/s
  // whose plan turned off 63 degrees ran 1.23 m towards a wall 1.0 m ahead.)
  Eigen::Vector3d dv = desired - state_.velocity_mps;
  const double max_dv = config_.max_accel_mps2 * dt;
  const double dv_brake = brake_dir.dot(dv.head<2>());  // < 0: slowing along brake_dir
  if (dv.norm() > max_dv && dv_brake < 0.0) {
    const double brake = std::max(dv_brake, -max_dv);
    Eigen::Vector3d rest = dv;
    rest.head<2>() -= dv_brake * brake_dir;
    const double left = std::sqrt(std::max(0.0, max_dv * max_dv - brake * brake));
    if (rest.norm() > left) rest *= left / rest.norm();
    dv = rest;
    dv.head<2>() += brake * brake_dir;
  } else if (dv.norm() > max_dv) {
    dv *= max_dv / dv.norm();
  }
  const Eigen::Vector3d v0 = state_.velocity_mps;
  state_.velocity_mps += dv;
  const double speed = state_.velocity_mps.norm();
  if (speed > config_.max_speed_mps) state_.velocity_mps *= config_.max_speed_mps / speed;
  state_.position_m += 0.5 * (v0 + state_.velocity_mps) * dt;
  // Yaw towards the horizontal direction of motion, rate limited; when (nearly) still,
  // towards where the path leads, so that a vehicle held by its envelope in the scanner's
  // blind sector turns to look that way instead of waiting.
  Eigen::Vector2d h = state_.velocity_mps.head<2>();
  if (h.norm() <= 0.05) h = wanted_heading;
  if (h.norm() > 0.05) {
    const double err = wrap(std::atan2(h.y(), h.x()) - state_.yaw_rad);
    const double max_turn = config_.max_yaw_rate_radps * dt;
    state_.yaw_rad = wrap(state_.yaw_rad + std::clamp(err, -max_turn, max_turn));
  }
}

Eigen::Vector3d Vehicle::slide_velocity(const Eigen::Vector2d& wanted, double speed_mps) const noexcept {
  // A direction between two of the envelope's samples is capped by both (stop_speed_cap),
  // so the candidates are the midpoints between samples. Judged by the speed they make
  // good along `wanted`: a direction barely open (a few mm flown away from a wall since the
  // envelope was taken) is no better than none.
  const double step = 2.0 * kPi / kStopDirections;
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  double best_good = 0.0;  // m/s along wanted
  for (uint32_t k = 0; k < kStopDirections; ++k) {
    const double a = (k + 0.5) * step;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const double c = d.dot(wanted);
    if (c <= 0.0) continue;
    const double speed = std::min(speed_mps, stop_speed_cap(d));
    if (speed * c > best_good) {
      best = d;
      best_good = speed * c;
    }
  }
  const Eigen::Vector2d v = best_good * best;
  return Eigen::Vector3d(v.x(), v.y(), 0.0);
}

double Vehicle::stop_speed_cap(const Eigen::Vector2d& dir) const noexcept {
  if (!envelope_.valid || !dir.allFinite()) return config_.max_speed_mps;
  // The two sampled directions either side of dir, the smaller free distance (the
  // envelope is a polygon; its walls may lie between the samples).
  const double step = 2.0 * kPi / kStopDirections;
  double a = std::atan2(dir.y(), dir.x());
  if (a < 0.0) a += 2.0 * kPi;
  const auto lo = static_cast<uint32_t>(std::floor(a / step)) % kStopDirections;
  const uint32_t hi = (lo + 1) % kStopDirections;
  double free = std::min(envelope_.free_m[lo], envelope_.free_m[hi]);
  // Less what has been flown that way since the envelope was measured.
  free -= (state_.position_m.head<2>() - envelope_.origin_m).dot(dir);
  if (!(free > 0.0)) return 0.0;
  return std::sqrt(2.0 * config_.max_accel_mps2 * free);
}

Pose Vehicle::pose() const noexcept {
  Pose p;
  p.position_m = state_.position_m;
  p.yaw_rad = state_.yaw_rad;
  return p;
}

bool Vehicle::collides(const World& world) const noexcept {
  return clearance_m(world, state_.position_m, config_.radius_m + 1e-9) < config_.radius_m;
}

double Vehicle::clearance(const World& world, double cap_m) const noexcept {
  return clearance_m(world, state_.position_m, cap_m);
}

}  // namespace adit::sim
