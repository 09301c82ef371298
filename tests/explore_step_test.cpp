// ExploreStep's choice of frontier-search cells for adit's Explorer: the planner's (the
// frame's voxel edge, kept A*'s radius off the walls, as the baseline always searches) with
// explorer.frontier_as_planner (the default), else its own coarser cells.
#include <gtest/gtest.h>

#include "runtime/explore_step.h"
#include "runtime/pipeline_config.h"

namespace adit {
namespace {

PipelineConfig small_config() {
  PipelineConfig c;
  c.resolution_m = 0.1;
  c.map.resolution_m = 0.05;
  c.astar.robot_radius_m = 0.4;
  c.explorer.frontier_max_cells = 1U << 16;  // small: the area follows the known map
  return c;
}

TEST(ExploreStep, AditsExplorerSearchesOnThePlannersCellsUnlessAskedForItsOwn) {
  PipelineConfig c = small_config();
  auto planner = ExploreStep::create(c);
  ASSERT_TRUE(planner) << planner.error().message;
  ASSERT_TRUE(planner->explorer().uses_frontier_search());
  EXPECT_DOUBLE_EQ(planner->explorer().config().frontier.cell_m, 0.1);
  // A wall cell 4 cells (Chebyshev) away or more: its centre at least 0.4 m off.
  EXPECT_EQ(planner->explorer().config().frontier.clearance_cells, 3U);

  c.explorer.frontier_as_planner = false;
  auto own = ExploreStep::create(c);
  ASSERT_TRUE(own) << own.error().message;
  EXPECT_DOUBLE_EQ(own->explorer().config().frontier.cell_m, 0.2);
  EXPECT_EQ(own->explorer().config().frontier.clearance_cells, 1U);

  c.explorer.frontier_as_planner = true;
  // A coarser frame: cells of 0.2 m, one of them off the walls.
  c.resolution_m = 0.2;
  auto coarse = ExploreStep::create(c);
  ASSERT_TRUE(coarse) << coarse.error().message;
  EXPECT_DOUBLE_EQ(coarse->explorer().config().frontier.cell_m, 0.2);
  EXPECT_EQ(coarse->explorer().config().frontier.clearance_cells, 1U);
}

}  // namespace
}  // namespace adit
