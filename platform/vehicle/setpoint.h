#pragma once
// The setpoint a vehicle flies towards, taken from the path adit flies: the path point
// lookahead_m (along the path) beyond the point nearest the vehicle, its yaw the direction
// of travel there (the last segment's at the path's end). A path of one point, or a
// vehicle at its end, gives that point with the vehicle's yaw kept (a hover).
// Thread-safety: pure function. No allocation.
#include <cstdint>

#include <Eigen/Core>

#include "memory/pose.h"

namespace adit::vehicle {

// points: count >= 1 world points (m), start first. vehicle: the vehicle's pose.
Pose setpoint_on_path(const Eigen::Vector3d* points, uint32_t count, const Pose& vehicle,
                      double lookahead_m) noexcept;

}  // namespace adit::vehicle
