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

// Whether the slot's scan looked along world direction `dir` (a vector in the plane): its
// body angle from the pose's yaw lies within the scan's beams [angle_min, angle_min +
// (count - 1) increment]. False for a zero vector, a scan with no beams or a non-finite
// pose or scan.
bool scan_looked_along(const FrameSlot& slot, const Eigen::Vector2d& dir) noexcept;

// The free distance in each of sim::kStopDirections directions from the slot's pose before
// clearance_bound drops below radius_m + kStopStepM (or below the vehicle's own bound less
// 2 cm, if it is already nearer a wall, so that it may fly out; then 0 in the directions
// towards the nearest occupied voxel of its layer, if that is nearer than radius_m +
// kStopStepM + 5 cm): sphere tracing in the vehicle's layer. It also ends where the disc
// would first reach a voxel the ESDF calls free but that may be rock:
//  - one never observed (occupancy 255) in a bearing the scan did not look towards (the
//    scanner's blind sector, judged per point of the disc, so that the outer side of a disc
//    flown along the sector's edge counts too): a wall there is one no scan has shown yet,
//    so the vehicle must turn to look before it flies that way (an unseen wall behind it
//    was the baseline's contact on office seed 3, t 1.47 s, 25 Dec). Within the beams,
//    unknown space is the edge of what the scanner sees every frame and stays free: the
//    end-points lie there;
//  - one hit more often than missed (occupancy > 50) but not yet over the planner's
//    threshold (> 70, about five scans of hits): a wall just seen.
// Invalid when the pose is not finite or outside the frame.
sim::StopEnvelope stop_envelope(const FrameSlot& slot, double radius_m) noexcept;

}  // namespace adit::cli
