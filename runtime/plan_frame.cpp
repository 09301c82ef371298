#include "runtime/plan_frame.h"

#include "stages/goal_projection.h"

namespace adit {
namespace {

// The voxel of `start` or, when it is not traversable, the one with the largest ESDF value
// within 2 voxels of it.
Index3 clearest_start(const FrameSlot& slot, Index3 start, float margin_m) noexcept {
  const GridShape shape = slot.esdf_m.shape();
  if (!shape.contains(start) || slot.esdf_m.at(start) > margin_m) return start;
  Index3 best = start;
  float best_d = slot.esdf_m.at(start);
  for (int32_t dz = -2; dz <= 2; ++dz) {
    for (int32_t dy = -2; dy <= 2; ++dy) {
      for (int32_t dx = -2; dx <= 2; ++dx) {
        const Index3 q{start.x + dx, start.y + dy, start.z + dz};
        if (shape.contains(q) && slot.esdf_m.at(q) > best_d) {
          best = q;
          best_d = slot.esdf_m.at(q);
        }
      }
    }
  }
  return best;
}

}  // namespace

AstarResult plan_frame(AstarStage& astar, FrameSlot& slot, const AstarBudget& budget) noexcept {
  AstarResult r;
  slot.path.count = 0;
  Eigen::Vector2d goal_xy = slot.endpoint.filtered_m;
  if (slot.goal_override) {
    goal_xy = slot.goal_override_m.head<2>();
  } else if (slot.endpoint.status != EndpointStatus::kOk) {
    r.status = AstarStatus::kGoalBlocked;  // dead end: nothing to plan to
    return r;
  }
  const GoalProjection goal = project_goal(slot.frame, slot.pose.position_m, goal_xy);
  if (goal.status != GoalProjectionStatus::kInside && goal.status != GoalProjectionStatus::kProjected) {
    r.status = goal.status == GoalProjectionStatus::kVehicleOutside ? AstarStatus::kStartBlocked
                                                                    : AstarStatus::kBadInput;
    return r;
  }
  const Index3 own = slot.frame.voxel_of(slot.pose.position_m);
  slot.start = clearest_start(slot, own, static_cast<float>(astar.config().robot_radius_m));
  slot.goal = goal.voxel;
  r = astar.plan(slot.esdf_m.view(), slot.frame.resolution_m, slot.start, slot.goal, budget, slot.path);
  // A vehicle closer to a wall than A*'s clearance plans from the clearest voxel near it;
  // its path starts at its own voxel, so that it is flown out to that voxel first. (A path
  // starting up to 0.3 m away let the vehicle's pursuit cut straight from where it was to
  // a point further along, through the very margin it had to leave: tb3_sandbox's
  // collision with the middle pillar.)
  const bool usable = r.status == AstarStatus::kFound || r.status == AstarStatus::kGoalMoved ||
                      r.status == AstarStatus::kPartial;
  if (usable && !(own == slot.start) && slot.path.count > 0 && slot.path.count < slot.path.capacity) {
    for (uint32_t i = slot.path.count; i > 0; --i) slot.path.voxels[i] = slot.path.voxels[i - 1];
    slot.path.voxels[0] = own;
    ++slot.path.count;
  }
  return r;
}

}  // namespace adit
