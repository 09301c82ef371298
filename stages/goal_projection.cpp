#include "stages/goal_projection.h"

#include <algorithm>
#include <cmath>

namespace adit {
namespace {

int32_t clamp_axis(int32_t v, int32_t n) noexcept { return std::min(std::max(v, 0), n - 1); }

}  // namespace

GoalProjection project_goal(const VoxelFrame& frame, const Eigen::Vector3d& vehicle_m,
                            const Eigen::Vector2d& end_point_xy_m) noexcept {
  GoalProjection out;
  if (frame.shape.empty() || !std::isfinite(frame.resolution_m) || frame.resolution_m <= 0.0 ||
      !frame.origin_m.allFinite() || !vehicle_m.allFinite() || !end_point_xy_m.allFinite()) {
    return out;
  }
  const Eigen::Vector3d end(end_point_xy_m.x(), end_point_xy_m.y(), vehicle_m.z());
  const Index3 end_voxel = frame.voxel_of(end);
  if (frame.shape.contains(end_voxel)) {
    out.status = GoalProjectionStatus::kInside;
    out.voxel = end_voxel;
    return out;
  }
  if (!frame.shape.contains(frame.voxel_of(vehicle_m))) {
    out.status = GoalProjectionStatus::kVehicleOutside;
    return out;
  }
  // Slab method: the ray v + t (e - v), t in [0, 1], leaves the box [lo, hi) at the smallest
  // t at which it crosses a face it is heading towards. The vehicle is inside, so t_exit is in
  // (0, 1) (the end-point is outside).
  const Eigen::Vector3d lo = frame.origin_m;
  const Eigen::Vector3d hi =
      frame.origin_m + frame.resolution_m * Eigen::Vector3d(frame.shape.nx, frame.shape.ny,
                                                            frame.shape.nz);
  const Eigen::Vector3d d = end - vehicle_m;
  double t_exit = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) t_exit = std::min(t_exit, (hi[a] - vehicle_m[a]) / d[a]);
    if (d[a] < 0.0) t_exit = std::min(t_exit, (lo[a] - vehicle_m[a]) / d[a]);
  }
  const Eigen::Vector3d exit_point = vehicle_m + std::max(t_exit, 0.0) * d;
  // The exit point lies on the box's surface, where floor() can give -1 or n: clamp onto the
  // last voxel inside.
  const Index3 v = frame.voxel_of(exit_point);
  out.status = GoalProjectionStatus::kProjected;
  out.voxel = Index3{clamp_axis(v.x, frame.shape.nx), clamp_axis(v.y, frame.shape.ny),
                     clamp_axis(v.z, frame.shape.nz)};
  return out;
}

}  // namespace adit
