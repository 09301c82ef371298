#pragma once
// The stopping envelope of the closed loop's simulated vehicle (tools/sim/vehicle.h): how far
// the plan's frame is free in each direction from the vehicle, so that the vehicle can always
// brake to a stop before a wall of its own map. Judged by a lower bound of the true clearance
// that the frame's ESDF gives (clearance_bound), so that stopping where the envelope ends
// keeps the vehicle's disc off the walls the frame was made of.
// Thread-safety: pure functions of the slot. noexcept, no allocation (the A* thread).
#include <optional>

#include <Eigen/Core>

#include "runtime/frame_slot.h"
#include "tools/sim/vehicle.h"

namespace adit::cli {

// March step (metres) of stop_envelope; also what it adds to the radius, since a step of at
// most this past a sample that was clear by less than a step can hide a dip of at most this
// (the clearance is 1-Lipschitz).
inline constexpr double kStopStepM = 0.02;
// How far ahead (metres) the envelope looks in each direction.
inline constexpr double kStopLookM = 2.4;

// A lower bound (metres) of the distance from q to the walls the slot's ESDF was made of: the
// nearest occupied voxel centre is at least esdf(c) - |q - c| away (c: the centre of q's own
// voxel, in the plane of the vehicle's layer), and the wall it stands for reaches at most half
// a voxel's diagonal nearer than that centre. Nullopt when q is outside the frame.
std::optional<double> clearance_bound(const FrameSlot& slot, const Eigen::Vector3d& q) noexcept;

// The free distance in each of sim::kStopDirections directions from the slot's pose before
// clearance_bound drops below radius_m + kStopStepM (or below the vehicle's own bound less
// 2 cm, if it is already nearer a wall, so that it may fly out): sphere tracing in the
// vehicle's layer. Invalid when the pose is not finite or outside the frame.
sim::StopEnvelope stop_envelope(const FrameSlot& slot, double radius_m) noexcept;

}  // namespace adit::cli
