// ClosedLoopSim with the pipeline's mapping stage: frames come from the scan-built map
// (never the ground truth), the scores (collisions, clearance, distance, explored
// fraction), every world kind builds, and the run-phase calls do not allocate.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "memory/grid.h"
#include "stages/mapping.h"
#include "platform/image_io.h"
#include "tests/tests_support/test_support.h"
#include "tools/sim/closed_loop_sim.h"
#include "tools/sim/map_picture.h"
#include "tools/sim/mine_world.h"

// The project's allocation hooks (every operator new and malloc call counted, per thread),
// so that a test can prove a step allocates nothing.
#include "platform/rt/alloc_hooks.inc"

namespace {
long heap_allocations_here() { return static_cast<long>(adit::rt::thread_heap_allocations()); }
}  // namespace

namespace adit::sim {
namespace {

// The pipeline's mapping stage for a sim: its flight band and lattice, 0.1 m frames.
MappingStage mapping_for(const ClosedLoopSim& sim) {
  OccupancyMapConfig c;
  c.origin_m = sim.world().origin_m();
  c.band_floor_m = sim.band_floor_m();
  c.band_ceiling_m = sim.band_ceiling_m();
  c.max_range_m = sim.scanner_max_range_m();
  c.no_return_free_m = sim.scanner_max_range_m();
  auto m = MappingStage::create(c);
  EXPECT_TRUE(m) << m.error().message;
  return std::move(*m);
}

// What a frame of the pipeline does first: the sim's pose and scan, mapped, the frame cut.
bool sense_and_map(ClosedLoopSim& sim, MappingStage& map, Grid<uint8_t>& grid, VoxelFrame& frame,
                   LaserScan& scan, Pose& pose) {
  sim.sense(scan, pose);
  return map.step(scan, pose, grid.view(), frame).status == MappingStatus::kOk;
}

TEST(SimClosedLoop, FlyingTheRouteMapsTheTunnelWithoutCollisions) {
  ClosedLoopConfig c;
  c.world.kind = WorldKind::kSmallMine;
  c.world.seed = 3;
  auto sim = ClosedLoopSim::create(c);
  ASSERT_TRUE(sim) << sim.error().message;
  MineWorldConfig mc;
  mc.seed = 3;
  auto mine = build_mine_world(mc);
  ASSERT_TRUE(mine);
  std::vector<Eigen::Vector3d> path = mine->route_m;
  for (auto& p : path) p.z() = sim->flight_height_m();
  ASSERT_TRUE(sim->set_path(path.data(), static_cast<uint32_t>(path.size())));

  MappingStage map = mapping_for(*sim);
  Grid<uint8_t> grid(map.frame_shape());
  VoxelFrame frame;
  LaserScan scan;
  Pose pose;
  ASSERT_TRUE(sense_and_map(*sim, map, grid, frame, scan, pose));
  const double before = sim->explored_fraction(map.map());
  const double route_time = mine->route_length_m / 2.0 + 5.0;
  std::vector<Eigen::Vector2d> trajectory;
  trajectory.reserve(static_cast<std::size_t>(route_time * 10.0) + 10);
  const long allocations = heap_allocations_here();
  for (int tick = 0; tick * 0.1 < route_time; ++tick) {
    for (int k = 0; k < 10; ++k) sim->step(0.01);
    trajectory.push_back(sim->vehicle().state().position_m.head<2>());
    ASSERT_TRUE(sense_and_map(*sim, map, grid, frame, scan, pose));
    // The vehicle's own voxel was seen free; the frame holds map values only.
    ASSERT_LT(grid.at(frame.voxel_of(pose.position_m)), 50);
  }
  EXPECT_EQ(heap_allocations_here(), allocations);
  const ClosedLoopScores& s = sim->scores();
  EXPECT_EQ(s.collisions, 0U);
  EXPECT_GE(s.min_clearance_m, 0.175);
  EXPECT_NEAR(s.distance_m, mine->route_length_m, 2.0);
  EXPECT_LT((pose.position_m - path.back()).norm(), 0.2);
  const double after = sim->explored_fraction(map.map());
  EXPECT_LT(before, 0.3);
  EXPECT_GT(after, 0.8);  // the ends of the dead-end arms may stay out of range
  EXPECT_LE(after, 1.0);
  // A picture of it: a real PNG that reads back with the map's cropped size.
  const std::string dir = adit::test::make_temp_dir();
  PictureMarks marks;
  marks.trajectory_m = trajectory;
  marks.endpoints_m = {trajectory[trajectory.size() / 2]};
  marks.dead_ends_m = {path.back().head<2>()};
  marks.start_m = path.front().head<2>();
  ASSERT_TRUE(write_map_picture(dir + "/map.png", map.map(), marks));
  auto png = read_png(dir + "/map.png");
  ASSERT_TRUE(png) << png.error().message;
  EXPECT_GT(png->width, 1000);  // ~130 m across at 0.05 m / pixel
  EXPECT_GT(png->height, 500);
  // The legend (top left: a black frame round white) and the scale bar (bottom left, black).
  auto grey = [&](int32_t x, int32_t y) {
    return png->value[static_cast<std::size_t>(y) * static_cast<std::size_t>(png->width) + static_cast<std::size_t>(x)];
  };
  const int32_t text_scale = std::max(1, std::min(png->width, png->height) / 400);
  EXPECT_EQ(grey(4, 4), 0);
  EXPECT_EQ(grey(6, 6), 255);
  EXPECT_EQ(grey(12, png->height - 6 * text_scale), 0);
  if (std::getenv("ADIT_KEEP_PICTURES") == nullptr) std::system(("rm -rf '" + dir + "'").c_str());
  EXPECT_FALSE(write_map_picture("/nonexistent/dir/map.png", map.map(), marks));
  // The map never calls ground-truth rock free, nor free space occupied, on the route.
  for (const auto& p : path) {
    EXPECT_LT(map.map().value(map.map().cell_x(p.x()), map.map().cell_y(p.y())), 50);
  }
}

// Two rooms joined by a 0.6 m door: the 0.35 m airframe passes it, a planner that keeps
// 0.33 m off the walls does not, so what lies behind it is counted only by the airframe's
// disc (explored_fraction's reach is the planner's, closed_loop.h planner_reach_radius_m).
TEST(SimClosedLoop, TheExploredDenominatorLeavesOutWhatLiesBehindADoorThePlannerDoesNotPass) {
  // 0.1 m cells: room A x 1..40, the wall x 41, room B x 42..61, y 1..40; the door y 18..23.
  const int32_t w = 63, h = 42;
  std::string text = "type octile\nheight " + std::to_string(h) + "\nwidth " + std::to_string(w) + "\nmap\n";
  for (int32_t y = 0; y < h; ++y) {
    for (int32_t x = 0; x < w; ++x) {
      const bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      const bool wall = x == 41 && !(y >= 18 && y <= 23);
      // A screen in room B, 0.5 m behind the door, hides most of B from room A.
      const bool screen = x == 47 && y >= 8 && y <= 33;
      text += border || wall || screen ? '@' : '.';
    }
    text += '\n';
  }
  const std::string dir = adit::test::make_temp_dir();
  const std::string path = dir + "/door.map";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  ClosedLoopConfig c;
  c.world = world_config_from_name(path, 1);
  auto airframe = ClosedLoopSim::create(c);
  ASSERT_TRUE(airframe) << airframe.error().message;
  ASSERT_LT(airframe->vehicle().state().position_m.x(), 4.1);  // the start is in room A
  EXPECT_DOUBLE_EQ(airframe->reach_radius_m(), 0.175);
  EXPECT_EQ(airframe->seeable_count(), airframe->seeable_count_vehicle_disc());
  c.reach_radius_m = 0.329;
  auto planner = ClosedLoopSim::create(c);
  ASSERT_TRUE(planner) << planner.error().message;
  EXPECT_DOUBLE_EQ(planner->reach_radius_m(), 0.329);
  EXPECT_EQ(planner->seeable_count_vehicle_disc(), airframe->seeable_count());
  // Room B behind the screen, 14 x 40 cells, is out of the planner's count only.
  EXPECT_GE(airframe->seeable_count(), 40U * 40U + 20U * 40U - 26U);
  EXPECT_LT(planner->seeable_count() + 14U * 30U, airframe->seeable_count());
  EXPECT_GE(planner->seeable_count(), 40U * 40U);
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(SimClosedLoop, EveryWorldKindBuildsWithAFlyableStart) {
  for (WorldKind k : {WorldKind::kSmallMine, WorldKind::kOffice, WorldKind::kForest}) {
    ClosedLoopConfig c;
    c.world.kind = k;
    auto sim = ClosedLoopSim::create(c);
    ASSERT_TRUE(sim) << world_kind_name(k) << ": " << sim.error().message;
    const Eigen::Vector3d p = sim->vehicle().state().position_m;
    EXPECT_FALSE(sim->world().is_occupied(p.x(), p.y(), p.z())) << world_kind_name(k);
    EXPECT_GE(sim->scores().min_clearance_m, 0.175) << world_kind_name(k);
    MappingStage map = mapping_for(*sim);
    Grid<uint8_t> grid(map.frame_shape());
    VoxelFrame frame;
    LaserScan scan;
    Pose pose;
    EXPECT_TRUE(sense_and_map(*sim, map, grid, frame, scan, pose));
    Grid<uint8_t> wrong(GridShape{10, 10, 10});
    EXPECT_EQ(map.step(scan, pose, wrong.view(), frame).status, MappingStatus::kShapeMismatch);
  }
  EXPECT_EQ(world_config_from_name("subt", 4).kind, WorldKind::kSubt);
  EXPECT_EQ(world_config_from_name("maps/x.yaml", 4).path, "maps/x.yaml");
  ClosedLoopConfig bad;
  bad.world = world_config_from_name("/nonexistent/map.yaml", 1);
  EXPECT_FALSE(ClosedLoopSim::create(bad));
}

}  // namespace
}  // namespace adit::sim
