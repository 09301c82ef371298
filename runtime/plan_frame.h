#pragma once
// plan_frame: the A* step of one frame, shared by the executor's adit-astar thread and the
// serial fast mode, so both plan alike. The goal is slot.goal_override_m when set, else the
// end-point stage's filtered point (none: a dead end, kGoalBlocked), projected onto the
// frame along the ray from the vehicle (stages/goal_projection.h). A vehicle that drifted
// within the planning margin (robot_radius_m) of a wall starts from the clearest voxel
// within 2 voxels, so that it can plan its way out; its path then begins at its own voxel
// (flown out to that voxel first, not cut across the margin).
// Writes slot.start, slot.goal and slot.path. noexcept, allocation-free.
#include "runtime/frame_slot.h"
#include "stages/astar.h"

namespace adit {

AstarResult plan_frame(AstarStage& astar, FrameSlot& slot, const AstarBudget& budget) noexcept;

}  // namespace adit
