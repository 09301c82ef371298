#include "tools/adit/stop_envelope.h"

#include <algorithm>
#include <cmath>

#include "stages/occupancy_map.h"

namespace adit::cli {

// Until 25 Dec a fixed 0.125 m beyond the radius stood for both terms of clearance_bound,
// less than the 0.141 m they add up to at a 0.1 m voxel's corner: the baseline touched a
// wall corner of willow-full by 3 mm (t 8.19 s, met diagonally at 1.2 m/s, braking at the
// full 2 m/s^2 to keep the ESDF at 0.3 m).
std::optional<double> clearance_bound(const FrameSlot& slot, const Eigen::Vector3d& q) noexcept {
  const VoxelFrame& f = slot.frame;
  const Index3 v = f.voxel_of(q);
  if (!slot.esdf_m.shape().contains(v)) return std::nullopt;
  const double off_centre_m = (q - f.center_of(v)).head<2>().norm();
  const double half_diagonal_m = f.resolution_m * std::sqrt(0.5);
  return static_cast<double>(slot.esdf_m.at(v)) - off_centre_m - half_diagonal_m;
}

bool scan_looked_along(const FrameSlot& slot, const Eigen::Vector2d& dir) noexcept {
  const LaserScan& scan = slot.scan;
  if (scan.count == 0 || !std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) ||
      !std::isfinite(slot.pose.yaw_rad) || !dir.allFinite() || dir.squaredNorm() == 0.0) {
    return false;
  }
  constexpr double kPi = 3.14159265358979323846;
  const double span = static_cast<double>(scan.count - 1) * scan.angle_increment_rad;
  if (std::abs(span) >= 2.0 * kPi) return true;  // all round
  const double lo = std::min(scan.angle_min_rad, scan.angle_min_rad + span);
  // The body angle, measured from lo, in [0, 2 pi).
  double a = std::atan2(dir.y(), dir.x()) - slot.pose.yaw_rad - lo;
  a -= 2.0 * kPi * std::floor(a / (2.0 * kPi));
  return a <= std::abs(span);
}

namespace {

// Above this occupancy (of 100) a voxel has been hit more often than missed: a wall seen but
// not yet confirmed. The planner's threshold (> 70) takes about five hits (Cartographer's
// 0.55 per hit, stages/occupancy_map.h), half a second of scans, and until then the ESDF
// calls it free.
constexpr uint8_t kTentativeOccupancy = 50;

// Whether the vehicle's disc (radius_m), centred s metres along dir from p0, would reach a
// voxel that may be a wall the ESDF does not know: one hit more often than missed but not
// yet over the planner's threshold, or one never observed in a bearing the scan did not look
// towards (outside the frame counts as never observed). The disc's front half-circle is
// sampled at five lateral offsets (-r, -r/2, 0, r/2, r: 0.0875 m apart at the 0.175 m
// radius, so no 0.1 m voxel in its path lies between them), in the vehicle's layer.
// (Bearings per point, not by dir alone: along a direction just inside the scan's edge, the
// disc's outer side sweeps space beyond it, never observed. And tentative walls: a vehicle
// held in its blind sector slid out along the sector's edge and met a pillar of
// tb3_sandbox first seen 0.34 m off, seed 2 at t 1.62 s, 25 Dec.)
bool disc_meets_unconfirmed(const FrameSlot& slot, const Eigen::Vector3d& p0, const Eigen::Vector3d& dir,
                            double s, double radius_m) noexcept {
  const Eigen::Vector3d side(-dir.y(), dir.x(), 0.0);
  const Eigen::Vector3d centre = p0 + s * dir;
  for (int i = -2; i <= 2; ++i) {
    const double lateral = 0.5 * i * radius_m;
    const double ahead = std::sqrt(std::max(0.0, radius_m * radius_m - lateral * lateral));
    const Eigen::Vector3d q = centre + ahead * dir + lateral * side;
    const Index3 v = slot.frame.voxel_of(q);
    const uint8_t value = slot.occupancy.shape().contains(v) ? slot.occupancy.at(v) : kMapUnknown;
    if (value == kMapUnknown ? !scan_looked_along(slot, (q - p0).head<2>()) : value > kTentativeOccupancy) return true;
  }
  return false;
}

// How much farther (metres) than radius + kStopStepM a wall voxel still counts as near
// enough to forbid flying towards it: more than the envelope's 2 cm a frame, so that the
// vehicle never creeps in from outside it.
constexpr double kWallKeepM = 0.05;

// The point of the nearest occupied voxel's square to p in p's layer, when one is nearer
// than reach_m; nullopt otherwise.
std::optional<Eigen::Vector2d> nearest_wall_point(const FrameSlot& slot, const Eigen::Vector3d& p,
                                                  double reach_m) noexcept {
  const VoxelFrame& f = slot.frame;
  const auto n = static_cast<int32_t>(std::ceil(reach_m / f.resolution_m));
  const Index3 v = f.voxel_of(p);
  const double half = 0.5 * f.resolution_m;
  std::optional<Eigen::Vector2d> best;
  double best_d2 = reach_m * reach_m;
  for (int32_t dy = -n; dy <= n; ++dy) {
    for (int32_t dx = -n; dx <= n; ++dx) {
      const Index3 q{v.x + dx, v.y + dy, v.z};
      if (!slot.occupied.shape().contains(q) || slot.occupied.at(q) == 0) continue;
      const Eigen::Vector2d c = f.center_of(q).head<2>();
      const Eigen::Vector2d w(std::clamp(p.x(), c.x() - half, c.x() + half),
                              std::clamp(p.y(), c.y() - half, c.y() + half));
      const double d2 = (w - p.head<2>()).squaredNorm();
      if (d2 < best_d2) {
        best = w;
        best_d2 = d2;
      }
    }
  }
  return best;
}

}  // namespace

sim::StopEnvelope stop_envelope(const FrameSlot& slot, double radius_m) noexcept {
  sim::StopEnvelope e;
  const Eigen::Vector3d p0 = slot.pose.position_m;
  if (!p0.allFinite()) return e;
  const std::optional<double> own = clearance_bound(slot, p0);
  if (!own) return e;
  const double limit = std::min(radius_m + kStopStepM, *own - 0.02);
  // Already nearer a wall than radius + step by the bound: it may fly along or away from
  // the nearest wall voxel of its layer, not towards it. (The 2 cm below its own bound are
  // for the bound's steps at voxel edges; granted towards the wall too, they were granted
  // again every frame, and the vehicle crept a frame at a time into willow-full's wall,
  // seed 1 at t 37.5 s, 25 Dec.)
  const bool near_wall = *own < radius_m + kStopStepM;
  const double keep_m = radius_m + kStopStepM + kWallKeepM;
  const std::optional<Eigen::Vector2d> wall = near_wall ? nearest_wall_point(slot, p0, keep_m) : std::nullopt;
  const Eigen::Vector2d away = wall ? Eigen::Vector2d(p0.head<2>() - *wall) : Eigen::Vector2d::Zero();
  for (uint32_t k = 0; k < sim::kStopDirections; ++k) {
    const Eigen::Vector2d d2 = sim::stop_direction(k);
    const Eigen::Vector3d dir(d2.x(), d2.y(), 0.0);
    if (wall && d2.dot(away) < -1e-9 * away.norm()) {  // towards it (along it is rounding)
      e.free_m[k] = 0.0F;
      continue;
    }
    double s = 0.0;
    while (s < kStopLookM) {
      const std::optional<double> d = clearance_bound(slot, p0 + s * dir);
      if (!d || *d < limit) break;
      s += std::max(kStopStepM, *d - limit);
    }
    s = std::min(s, kStopLookM);
    // Half-voxel steps, so that no voxel the sampled points cross is skipped; the free
    // distance ends a step before the first that meets one.
    const double step = 0.5 * slot.frame.resolution_m;
    double seen = 0.0;
    while (seen < s && !disc_meets_unconfirmed(slot, p0, dir, seen, radius_m)) seen += step;
    if (seen < s) s = std::max(0.0, seen - step);
    e.free_m[k] = static_cast<float>(s);
  }
  e.origin_m = p0.head<2>();
  e.valid = true;
  return e;
}

}  // namespace adit::cli
