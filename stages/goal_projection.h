#pragma once
// Goal projection: the A* goal voxel for a world end-point that may lie outside the local
// frame (the end-point is up to l = 5 m from the vehicle, the frame is a 5 m cube around it).
// The end-point is taken at the vehicle's height (z = vehicle z). Inside the frame, the goal
// is the end-point's own voxel; outside, it is the last in-frame voxel along the straight ray
// vehicle -> end-point, i.e. the voxel where that ray leaves the frame.
#include <cstdint>

#include <Eigen/Core>

#include "memory/grid_shape.h"
#include "memory/voxel_frame.h"

namespace adit {

enum class GoalProjectionStatus : uint8_t {
  kInside,          // the end-point's voxel is in the frame
  kProjected,       // the end-point is outside; voxel = where the ray leaves the frame
  kVehicleOutside,  // the vehicle is not inside the frame: no ray from inside (voxel = {})
  kBadInput,        // non-finite coordinates, empty shape or resolution <= 0 (voxel = {})
};

struct GoalProjection {
  GoalProjectionStatus status = GoalProjectionStatus::kBadInput;
  Index3 voxel{};
};

// vehicle_m: world position (metres); end_point_xy_m: world (x, y) in metres.
// Thread-safety: pure function. No allocation.
GoalProjection project_goal(const VoxelFrame& frame, const Eigen::Vector3d& vehicle_m,
                            const Eigen::Vector2d& end_point_xy_m) noexcept;

}  // namespace adit
