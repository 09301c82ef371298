#pragma once
// Where a vehicle hovers when its frame's plan failed: not where it happens to be, which may
// be within a wall's margin after a turn, but the clearest point next to it. Used by every
// consumer of plans (the simulator's closed loop, the DDS vehicle link), so they hold alike.
// noexcept, no allocation (the A* thread, per frame).
#include <Eigen/Core>

#include "runtime/frame_slot.h"

namespace adit {

// The clearest voxel centre (largest ESDF) of the vehicle's layer within 3 voxels of it, at
// the vehicle's height, or false when the vehicle's own voxel is already the clearest (or
// outside the frame).
bool clearest_hold(const FrameSlot& slot, Eigen::Vector3d& hold_m) noexcept;

}  // namespace adit
