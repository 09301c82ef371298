#include "platform/vehicle/setpoint.h"

#include <cmath>
#include <limits>

namespace adit::vehicle {

Pose setpoint_on_path(const Eigen::Vector3d* points, uint32_t count, const Pose& vehicle,
                      double lookahead_m) noexcept {
  Pose out = vehicle;
  if (count == 0) return out;
  if (count == 1) {
    out.position_m = points[0];
    return out;
  }
  // The nearest point of the polyline (segment index and fraction).
  uint32_t best_seg = 0;
  double best_u = 0.0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (uint32_t i = 0; i + 1 < count; ++i) {
    const Eigen::Vector3d d = points[i + 1] - points[i];
    const double len2 = d.squaredNorm();
    double u = len2 > 0.0 ? (vehicle.position_m - points[i]).dot(d) / len2 : 0.0;
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    const double d2 = (points[i] + u * d - vehicle.position_m).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_seg = i;
      best_u = u;
    }
  }
  // Walk lookahead_m along the path from there.
  double left = lookahead_m;
  uint32_t seg = best_seg;
  Eigen::Vector3d at = points[seg] + best_u * (points[seg + 1] - points[seg]);
  while (true) {
    const Eigen::Vector3d to_end = points[seg + 1] - at;
    const double len = to_end.norm();
    if (len >= left && len > 0.0) {
      at += to_end * (left / len);
      break;
    }
    left -= len;
    at = points[seg + 1];
    if (seg + 2 >= count) break;
    ++seg;
  }
  out.position_m = at;
  const Eigen::Vector3d dir = points[seg + 1] - points[seg];
  if (dir.head<2>().norm() > 1e-9) out.yaw_rad = std::atan2(dir.y(), dir.x());
  return out;
}

}  // namespace adit::vehicle
