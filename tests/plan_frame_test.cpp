// plan_frame: a vehicle that drifted within A*'s clearance of a wall plans from the clearest
// voxel near it, and its path begins at its own voxel (so it is flown out to that voxel,
// not cut across the margin); a vehicle clear of walls plans from its own voxel.
#include <gtest/gtest.h>

#include "runtime/frame_slot.h"
#include "runtime/plan_frame.h"
#include "stages/astar.h"

namespace adit {
namespace {

// A 5 m x 5 m one-layer frame at 0.1 m whose row y = 0 is a wall: the ESDF of voxel
// (x, y) is 0.1 y metres (0 on the wall).
FrameSlot wall_frame() {
  FrameSlot slot(GridShape{50, 50, 1}, 4096);
  EXPECT_TRUE(slot.set_shape(GridShape{50, 50, 1}));
  slot.frame.resolution_m = 0.1;
  for (int32_t y = 0; y < 50; ++y)
    for (int32_t x = 0; x < 50; ++x) slot.esdf_m.at(Index3{x, y, 0}) = 0.1F * static_cast<float>(y);
  slot.goal_override = true;
  slot.goal_override_m = Eigen::Vector3d(4.05, 2.05, 0.05);
  return slot;
}

AstarStage make_astar() {
  AstarConfig c;
  c.max_shape = GridShape{50, 50, 1};
  c.robot_radius_m = 0.25;
  auto a = AstarStage::create(c);
  EXPECT_TRUE(a) << a.error().message;
  return std::move(*a);
}

TEST(PlanFrame, WithinTheMarginThePathBeginsAtTheVehicleThenTheClearestVoxel) {
  FrameSlot slot = wall_frame();
  AstarStage astar = make_astar();
  slot.pose.position_m = Eigen::Vector3d(2.55, 0.25, 0.05);  // voxel (25, 2): 0.2 m from the wall
  const AstarResult r = plan_frame(astar, slot, AstarBudget{});
  ASSERT_EQ(r.status, AstarStatus::kFound);
  const Index3 own{25, 2, 0};
  EXPECT_FALSE(slot.start == own);
  EXPECT_GT(slot.esdf_m.at(slot.start), 0.25F);  // the clearest voxel within 2, traversable
  ASSERT_GE(slot.path.count, 3U);
  EXPECT_EQ(slot.path.voxels[0], own);
  EXPECT_EQ(slot.path.voxels[1], slot.start);
  EXPECT_EQ(slot.path.voxels[slot.path.count - 1], (Index3{40, 20, 0}));
}

TEST(PlanFrame, ClearOfWallsThePathBeginsAtTheVehicleOnce) {
  FrameSlot slot = wall_frame();
  AstarStage astar = make_astar();
  slot.pose.position_m = Eigen::Vector3d(2.55, 1.05, 0.05);  // voxel (25, 10): 1 m off the wall
  const AstarResult r = plan_frame(astar, slot, AstarBudget{});
  ASSERT_EQ(r.status, AstarStatus::kFound);
  EXPECT_EQ(slot.start, (Index3{25, 10, 0}));
  ASSERT_GE(slot.path.count, 2U);
  EXPECT_EQ(slot.path.voxels[0], slot.start);
  EXPECT_FALSE(slot.path.voxels[1] == slot.start);
}

}  // namespace
}  // namespace adit
