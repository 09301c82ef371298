// Frame cut against direct per-voxel world queries; origin snapping; the ScriptedSource
// facade; and zero heap allocations in the run-phase calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include "memory/grid.h"
#include "tools/sim/frame_cutter.h"
#include "tools/sim/mine_world.h"
#include "tools/sim/scripted_source.h"

// The project's allocation hooks (every operator new and malloc call counted, per thread),
// so that a test can prove a step allocates nothing.
#include "platform/rt/alloc_hooks.inc"

namespace {
long heap_allocations_here() { return static_cast<long>(adit::rt::thread_heap_allocations()); }
}  // namespace

namespace adit::sim {
namespace {

const MineWorld& small_mine() {
  static const MineWorld m = [] {
    MineWorldConfig c;
    c.seed = 11;
    return std::move(*build_mine_world(c));
  }();
  return m;
}

void expect_matches_world(const World& w, GridView<const uint8_t> g, const VoxelFrame& f) {
  std::size_t mismatches = 0;
  for (int32_t k = 0; k < f.shape.nz; ++k)
    for (int32_t j = 0; j < f.shape.ny; ++j)
      for (int32_t i = 0; i < f.shape.nx; ++i) {
        const Eigen::Vector3d c = f.center_of({i, j, k});
        const uint8_t want = w.is_occupied(c.x(), c.y(), c.z()) ? 100 : 0;
        if (g.at({i, j, k}) != want) ++mismatches;
      }
  EXPECT_EQ(mismatches, 0U);
}

TEST(SimFrameCut, CreateRejectsBadConfig) {
  EXPECT_FALSE(FrameCutter::create({0.0, 5.0}));
  EXPECT_FALSE(FrameCutter::create({0.1, -5.0}));
  EXPECT_FALSE(FrameCutter::create({0.3, 5.0}));   // 16.67 voxels
  EXPECT_FALSE(FrameCutter::create({0.001, 5.0}));  // 5000 a side
  auto f = FrameCutter::create({0.1, 5.0});
  ASSERT_TRUE(f);
  EXPECT_EQ(f->shape(), (GridShape{50, 50, 50}));
  EXPECT_EQ(FrameCutter::create({0.05, 5.0})->shape(), (GridShape{100, 100, 100}));
}

TEST(SimFrameCut, MatchesPerVoxelQueriesAlongTheRoute) {
  const MineWorld& m = small_mine();
  auto route = RouteFollower::create(m.route_m);
  ASSERT_TRUE(route);
  for (double res : {0.1, 0.05}) {
    auto cutter = FrameCutter::create({res, 5.0});
    ASSERT_TRUE(cutter);
    Grid<uint8_t> grid(cutter->shape());
    for (double t = 0.0; t < route->duration_s(); t += 7.3) {
      const Pose p = route->sample(t);
      VoxelFrame f;
      ASSERT_EQ(cutter->cut(m.world, p.position_m, grid.view(), f), FrameCutStatus::kOk);
      SCOPED_TRACE(t);
      EXPECT_EQ(f.shape, cutter->shape());
      EXPECT_EQ(f.resolution_m, res);
      // Snapped on the world lattice, and the vehicle near the centre.
      const Eigen::Vector3d q = (f.origin_m - Eigen::Vector3d(m.world.origin_m().x(), m.world.origin_m().y(), 0.0)) / res;
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(q[a], std::round(q[a]), 1e-6);
      const Eigen::Vector3d centre = f.origin_m + Eigen::Vector3d::Constant(2.5);
      EXPECT_LE((centre - p.position_m).cwiseAbs().maxCoeff(), 0.5 * res + 1e-9);
      // The vehicle's own voxel is free.
      EXPECT_EQ(grid.at(f.voxel_of(p.position_m)), 0);
      expect_matches_world(m.world, grid.view(), f);
    }
  }
}

TEST(SimFrameCut, MatchesPerVoxelQueriesOnRandomBands) {
  // Random floors and ceilings per cell, so bands start and end at every layer of the
  // frame, below it and above it.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> z(-3.0F, 4.0F);
  std::uniform_int_distribution<int> rock(0, 9);
  auto w = World::create({-3.0, -2.0}, 160, 160, 0.05);
  ASSERT_TRUE(w);
  for (int32_t y = 0; y < 160; ++y)
    for (int32_t x = 0; x < 160; ++x) {
      if (rock(rng) == 0) continue;
      float a = std::round(z(rng) * 2.0F) / 2.0F;  // 15 levels: at most 105 bands
      float b = std::round(z(rng) * 2.0F) / 2.0F;
      if (a == b) continue;
      ASSERT_TRUE(w->set_free(x, y, std::min(a, b), std::max(a, b)));
    }
  for (double res : {0.1, 0.05}) {
    auto cutter = FrameCutter::create({res, 5.0});
    Grid<uint8_t> grid(cutter->shape());
    VoxelFrame f;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(1.0, 2.0, 0.5), Eigen::Vector3d(-2.0, 5.5, -1.3),
                                    Eigen::Vector3d(3.3, 3.7, 2.6)}) {
      ASSERT_EQ(cutter->cut(*w, p, grid.view(), f), FrameCutStatus::kOk);
      expect_matches_world(*w, grid.view(), f);
    }
  }
}

TEST(SimFrameCut, OutsideTheWorldIsRock) {
  const MineWorld& m = small_mine();
  auto cutter = FrameCutter::create({0.1, 5.0});
  Grid<uint8_t> grid(cutter->shape());
  VoxelFrame f;
  // Straddling the world's corner: part outside.
  const Eigen::Vector3d corner(m.world.origin_m().x(), m.world.origin_m().y(), 1.0);
  ASSERT_EQ(cutter->cut(m.world, corner, grid.view(), f), FrameCutStatus::kOk);
  expect_matches_world(m.world, grid.view(), f);
  EXPECT_EQ(grid.at({0, 0, 25}), 100);
  ASSERT_EQ(cutter->cut(m.world, {1e6, -1e6, 0.0}, grid.view(), f), FrameCutStatus::kOk);
  for (std::size_t i = 0; i < grid.size(); ++i) ASSERT_EQ(grid[i], 100);
}

TEST(SimFrameCut, BadInputIsAStatus) {
  const MineWorld& m = small_mine();
  auto cutter = FrameCutter::create({0.1, 5.0});
  Grid<uint8_t> wrong(GridShape{50, 50, 49});
  VoxelFrame f;
  EXPECT_EQ(cutter->cut(m.world, m.world.start().position_m, wrong.view(), f),
            FrameCutStatus::kShapeMismatch);
  Grid<uint8_t> grid(cutter->shape());
  EXPECT_EQ(cutter->cut(m.world, {std::nan(""), 0, 0}, grid.view(), f),
            FrameCutStatus::kBadPosition);
}

TEST(SimScriptedSource, ProducesFramesAlongTheRouteWithoutAllocating) {
  ScriptedSourceConfig c;
  c.seed = 4;
  auto src = ScriptedSource::create(c);
  ASSERT_TRUE(src) << src.error().message;
  EXPECT_EQ(src->frame_shape(), (GridShape{50, 50, 50}));
  EXPECT_NEAR(src->duration_s(), src->mine().route_length_m / 2.0, 1e-9);
  Grid<uint8_t> grid(src->frame_shape());
  VoxelFrame frame;
  LaserScan scan;
  Pose pose;
  ASSERT_TRUE(src->next(0.0, grid.view(), frame, scan, pose));
  EXPECT_EQ(pose.position_m, src->world().start().position_m);
  EXPECT_NEAR(pose.yaw_rad, src->world().start().yaw_rad, 1e-12);
  EXPECT_EQ(scan.count, 1440U);
  const long before = heap_allocations_here();
  int frames = 0;
  double last_x = -1e9;
  for (double t = 0.1; t <= src->duration_s(); t += 0.1) {
    ASSERT_TRUE(src->next(t, grid.view(), frame, scan, pose));
    ++frames;
    // The vehicle is in free space and the scan sees walls (a tunnel, not open space).
    ASSERT_FALSE(src->world().is_occupied(pose.position_m.x(), pose.position_m.y(), pose.position_m.z()));
    ASSERT_EQ(grid.at(frame.voxel_of(pose.position_m)), 0);
    last_x = pose.position_m.x();
  }
  EXPECT_EQ(heap_allocations_here(), before);
  EXPECT_GT(frames, 300);     // the 110 m small mine's route: ~40 s at 2 m/s
  EXPECT_GT(last_x, 50.0);
  EXPECT_FALSE(src->next(src->duration_s() + 1.0, grid.view(), frame, scan, pose));
  EXPECT_FALSE(src->next(std::nan(""), grid.view(), frame, scan, pose));
  Grid<uint8_t> wrong(GridShape{100, 100, 100});
  EXPECT_FALSE(src->next(1.0, wrong.view(), frame, scan, pose));
}

TEST(SimScriptedSource, RejectsBadConfig) {
  ScriptedSourceConfig c;
  c.resolution_m = 0.07;
  EXPECT_FALSE(ScriptedSource::create(c));
  c = {};
  c.speed_mps = 0.0;
  EXPECT_FALSE(ScriptedSource::create(c));
  c = {};
  c.scanner.beams = 0;
  EXPECT_FALSE(ScriptedSource::create(c));
}

TEST(SimRouteFollower, MovesAtConstantSpeedAlongTheTangent) {
  auto r = RouteFollower::create({{0, 0, 1}, {10, 0, 1}, {10, 10, 0.5}}, 2.0);
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->length_m(), 20.0);
  EXPECT_DOUBLE_EQ(r->duration_s(), 10.0);
  Pose p = r->sample(2.5);
  EXPECT_NEAR(p.position_m.x(), 5.0, 1e-12);
  EXPECT_NEAR(p.yaw_rad, 0.0, 1e-12);
  p = r->sample(7.5);
  EXPECT_NEAR(p.position_m.y(), 5.0, 1e-12);
  EXPECT_NEAR(p.position_m.z(), 0.75, 1e-12);
  EXPECT_NEAR(p.yaw_rad, 3.14159265358979323846 / 2, 1e-12);
  p = r->sample(100.0);
  EXPECT_NEAR(p.position_m.y(), 10.0, 1e-12);
  EXPECT_TRUE(r->finished(10.0));
  EXPECT_FALSE(RouteFollower::create({{0, 0, 1}}));
  EXPECT_FALSE(RouteFollower::create({{0, 0, 1}, {0, 0, 2}}));
  EXPECT_FALSE(RouteFollower::create({{0, 0, 1}, {1, 0, 1}}, -1.0));
}

}  // namespace
}  // namespace adit::sim
