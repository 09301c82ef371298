// The vehicle's sparse occupancy map (stages/occupancy_map.h) and the mapping stage,
// against an independent ray march on small worlds: cells seen free become < 50, walls hit
// become > 50, unseen stay 255; Cartographer's update and clamp values; the local frame cut
// from the map; blocks taken on demand on any side of the origin; an exhausted pool counted
// and the frame refused, never a silent loss; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "memory/grid.h"
#include "stages/mapping.h"
#include "stages/occupancy_map.h"
#include "tools/sim/scanner.h"
#include "tools/sim/world.h"

namespace adit {
namespace {

using sim::Scanner;
using sim::ScannerConfig;
using sim::World;

World room_world(uint32_t seed) {
  // 6 m x 6 m room (0.05 m cells) with random pillars; the map covers the same area.
  auto w = World::create({0.0, 0.0}, 120, 120, 0.05);
  for (int32_t y = 2; y < 118; ++y)
    for (int32_t x = 2; x < 118; ++x) w->set_free(x, y, 0.0F, 2.0F);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int32_t> pos(10, 110);
  for (int p = 0; p < 12; ++p) {
    const int32_t cx = pos(rng), cy = pos(rng);
    for (int32_t y = cy - 2; y <= cy + 2; ++y)
      for (int32_t x = cx - 2; x <= cx + 2; ++x) w->set_rock(x, y);
  }
  return std::move(*w);
}

OccupancyMapConfig map_config() {
  OccupancyMapConfig c;
  c.origin_m = {0.0, 0.0};
  c.resolution_m = 0.05;
  c.pool_blocks = 64;
  return c;
}

using Cell = std::pair<int32_t, int32_t>;

TEST(SimMapper, MatchesRayMarchOnRandomWorlds) {
  for (uint32_t seed = 0; seed < 6; ++seed) {
    const World w = room_world(seed);
    OccupancyMapConfig mc = map_config();
    mc.max_range_m = 4.0;  // the scanner's range: a no-return clears that far
    mc.no_return_free_m = 4.0;
    auto mapper = OccupancyMap::create(mc);
    ASSERT_TRUE(mapper);
    ScannerConfig sc;
    sc.beams = 360;
    sc.fov_deg = 240.0;
    sc.max_range_m = 4.0;
    auto scanner = Scanner::create(sc);
    std::set<Cell> seen_free, hit;
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<double> u(0.5, 5.5);
    int scans = 0;
    while (scans < 4) {
      Pose p;
      p.position_m = {u(rng), u(rng), 1.0};
      p.yaw_rad = u(rng);
      if (w.is_occupied(p.position_m.x(), p.position_m.y(), 1.0)) continue;
      LaserScan scan;
      scanner->scan(w, p, scan);
      ASSERT_EQ(mapper->integrate(scan, p).beams_used, 360U);
      ++scans;
      // Independent oracle: march each beam in small steps.
      for (uint32_t i = 0; i < scan.count; ++i) {
        const double a = p.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
        const double r = static_cast<double>(scan.ranges_m[i]);
        const double len = std::isfinite(r) ? r : 4.0;
        for (double t = 0.0; t < len - 2e-3; t += 1e-3) {
          seen_free.insert({w.cell_x(p.position_m.x() + t * std::cos(a)),
                            w.cell_y(p.position_m.y() + t * std::sin(a))});
        }
        if (std::isfinite(r)) {
          hit.insert({w.cell_x(p.position_m.x() + (r + 1e-3) * std::cos(a)),
                      w.cell_y(p.position_m.y() + (r + 1e-3) * std::sin(a))});
        }
      }
    }
    std::size_t checked_free = 0, checked_hit = 0;
    for (int32_t y = 0; y < 120; ++y) {
      for (int32_t x = 0; x < 120; ++x) {
        const uint8_t v = mapper->value(x, y);
        const bool rock = !w.cell_free(x, y);
        const bool f = seen_free.count({x, y}) > 0;
        const bool h = hit.count({x, y}) > 0;
        if (rock && h) {
          EXPECT_GT(v, 50) << x << "," << y;
          ++checked_hit;
        } else if (!rock && f) {
          EXPECT_LT(v, 50) << x << "," << y;
          ++checked_free;
        } else if (!f && !h) {
          // Unseen, unless a neighbour was seen (corner clips the march can step over).
          bool near = false;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              near = near || seen_free.count({x + dx, y + dy}) || hit.count({x + dx, y + dy});
          if (!near) {
            EXPECT_EQ(v, kMapUnknown) << x << "," << y;
          }
        }
        // Ground truth never contradicted: a free cell is never more likely occupied.
        if (!rock && v != kMapUnknown) {
          EXPECT_LT(v, 50);
        }
      }
    }
    EXPECT_GT(checked_free, 1000U);
    EXPECT_GT(checked_hit, 100U);
  }
}

TEST(SimMapper, UsesCartographerProbabilitiesAndClamps) {
  // A 3 m corridor along x, closed at x = 2.5 m.
  auto w = World::create({0.0, 0.0}, 60, 60, 0.05);
  for (int32_t y = 20; y < 40; ++y)
    for (int32_t x = 2; x < 50; ++x) w->set_free(x, y, 0.0F, 2.0F);
  auto mapper = OccupancyMap::create(map_config());
  ScannerConfig sc;
  sc.beams = 1;
  sc.fov_deg = 1.0;
  auto scanner = Scanner::create(sc);  // one beam, at -0.5 deg
  Pose p;
  p.position_m = {0.5, 1.5, 1.0};
  LaserScan scan;
  scanner->scan(*w, p, scan);
  scan.angle_min_rad = 0.0;
  scan.ranges_m[0] = 2.0F;  // wall at x = 2.5
  mapper->integrate(scan, p);
  const int32_t wall = mapper->cell_x(2.5 + 1e-3), mid = mapper->cell_x(1.5), row = mapper->cell_y(1.5);
  EXPECT_NEAR(mapper->probability(wall, row), 0.55, 1e-6);
  EXPECT_NEAR(mapper->probability(mid, row), 0.49, 1e-6);
  EXPECT_EQ(mapper->value(wall, row), 55);
  EXPECT_EQ(mapper->value(mid, row), 49);
  EXPECT_EQ(mapper->value(wall, row + 5), kMapUnknown);
  for (int i = 0; i < 200; ++i) mapper->integrate(scan, p);
  EXPECT_NEAR(mapper->probability(wall, row), 0.9, 1e-6);
  EXPECT_NEAR(mapper->probability(mid, row), 0.1, 1e-6);
  // A no-return beam clears no_return_free_m; an invalid one changes nothing.
  scan.ranges_m[0] = std::numeric_limits<float>::infinity();
  Pose q = p;
  q.position_m.y() = 1.0;
  EXPECT_EQ(mapper->integrate(scan, q).beams_used, 1U);
  EXPECT_EQ(mapper->value(mapper->cell_x(2.9), mapper->cell_y(1.0)), 49);
  scan.ranges_m[0] = std::nanf("");
  q.position_m.y() = 0.5;
  EXPECT_EQ(mapper->integrate(scan, q).beams_invalid, 1U);
  EXPECT_EQ(mapper->value(mapper->cell_x(1.0), mapper->cell_y(0.5)), kMapUnknown);
  q.position_m.x() = std::nan("");
  EXPECT_TRUE(mapper->integrate(scan, q).bad_pose);
}

TEST(SimMapper, OneUpdatePerCellPerScanHitsFirst) {
  // Two beams: one hits the cell at (1.0, 0.5); the other passes through it further on.
  // The hit wins for this scan.
  auto mapper = OccupancyMap::create(map_config());
  LaserScan scan;
  scan.count = 2;
  scan.angle_min_rad = 0.0;
  scan.angle_increment_rad = 0.0;  // both beams along +x
  scan.ranges_m[0] = 1.0F;
  scan.ranges_m[1] = 2.0F;
  Pose p;
  p.position_m = {0.0125, 0.5125, 1.0};
  mapper->integrate(scan, p);
  EXPECT_EQ(mapper->value(mapper->cell_x(1.0125), mapper->cell_y(0.5125)), 55);
  EXPECT_EQ(mapper->value(mapper->cell_x(0.5), mapper->cell_y(0.5125)), 49);
}

TEST(SimMapper, ExportAndFrameCutExtrudeTheMap) {
  const World w = room_world(3);
  OccupancyMapConfig c = map_config();
  c.band_floor_m = 0.3;
  c.band_ceiling_m = 1.5;
  auto mapper = OccupancyMap::create(c);
  ASSERT_TRUE(mapper);
  auto scanner = Scanner::create({});
  Pose p;
  p.position_m = {3.0, 3.0, 1.0};
  while (w.is_occupied(p.position_m.x(), p.position_m.y(), 1.0)) p.position_m.x() += 0.1;
  LaserScan scan;
  scanner->scan(w, p, scan);
  mapper->integrate(scan, p);
  Grid<uint8_t> map(GridShape{120, 120, 1});
  ASSERT_TRUE(mapper->export_grid(-10, -10, map.view()));
  for (int32_t y = 0; y < 120; ++y)
    for (int32_t x = 0; x < 120; ++x) ASSERT_EQ(map.at({x, y, 0}), mapper->value(x - 10, y - 10));
  EXPECT_FALSE(mapper->export_grid(0, 0, Grid<uint8_t>(GridShape{10, 10, 2}).view()));

  Grid<uint8_t> frame_grid(mapper->frame_shape());
  ASSERT_EQ(mapper->frame_shape(), (GridShape{50, 50, 50}));
  VoxelFrame f;
  ASSERT_TRUE(mapper->cut(p.position_m, frame_grid.view(), f));
  std::size_t unknown = 0;
  for (int32_t k = 0; k < 50; ++k)
    for (int32_t j = 0; j < 50; ++j)
      for (int32_t i = 0; i < 50; ++i) {
        const Eigen::Vector3d ctr = f.center_of({i, j, k});
        // The voxel's footprint (0.1 m) covers the 2 x 2 map cells (0.05 m) centred at
        // +-0.025 m from its centre: the highest known value of them, unknown if none is.
        int best = -1;
        for (double dy : {-0.025, 0.025})
          for (double dx : {-0.025, 0.025}) {
            const uint8_t v = mapper->value(mapper->cell_x(ctr.x() + dx), mapper->cell_y(ctr.y() + dy));
            if (v != kMapUnknown) best = std::max(best, int{v});
          }
        const uint8_t in_band = best < 0 ? kMapUnknown : static_cast<uint8_t>(best);
        const uint8_t want = (ctr.z() >= 0.3 && ctr.z() < 1.5) ? in_band : 100;
        ASSERT_EQ(frame_grid.at({i, j, k}), want) << i << " " << j << " " << k;
        unknown += want == kMapUnknown;
      }
  EXPECT_GT(unknown, 0U);  // outside the room / behind the scanner
  EXPECT_EQ(frame_grid.at(f.voxel_of(p.position_m)), 49);
  EXPECT_FALSE(mapper->cut({std::nan(""), 0, 0}, frame_grid.view(), f));
}

// One beam along the pose's heading.
LaserScan one_beam_scan(float range_m) {
  LaserScan scan;
  scan.angle_min_rad = 0.0;
  scan.angle_increment_rad = 0.0;
  scan.count = 1;
  scan.ranges_m[0] = range_m;
  return scan;
}

// A wall one map cell thick on either parity of the map lattice stays a wall in a frame
// twice as coarse (sampling only the cell under each voxel centre would drop one of them).
TEST(SimMapper, FrameCutKeepsOneCellWallsOfEitherParity) {
  for (int32_t wall_x : {60, 61}) {
    OccupancyMapConfig c = map_config();
    c.band_floor_m = 0.0;
    c.band_ceiling_m = 5.0;
    auto mapper = OccupancyMap::create(c);
    ASSERT_TRUE(mapper);
    // One beam per row straight along +x from x = 1 m: free up to the wall, hit on it.
    LaserScan scan = one_beam_scan(0.0F);
    for (int32_t row = 20; row < 100; ++row) {
      Pose p;
      p.position_m = {1.0, c.origin_m.y() + (row + 0.5) * c.resolution_m, 1.0};
      const double wall_m = c.origin_m.x() + wall_x * c.resolution_m;
      scan.ranges_m[0] = static_cast<float>(wall_m + 0.5 * c.resolution_m - 1.0);
      for (int rep = 0; rep < 5; ++rep) mapper->integrate(scan, p);
    }
    Grid<uint8_t> frame_grid(mapper->frame_shape());
    VoxelFrame f;
    const Eigen::Vector3d at(c.origin_m.x() + wall_x * c.resolution_m, 3.0, 1.0);
    ASSERT_TRUE(mapper->cut(at, frame_grid.view(), f));
    const Index3 v = f.voxel_of({at.x() + 0.5 * c.resolution_m, at.y(), at.z()});
    EXPECT_GT(frame_grid.at(v), 70) << "wall at map column " << wall_x;
  }
}

TEST(SimMapper, ValueIsTheRoundedPercentOfTheProbability) {
  auto mapper = OccupancyMap::create(map_config());
  ASSERT_TRUE(mapper);
  const LaserScan scan = one_beam_scan(2.0F);
  Pose p;
  p.position_m = {1.0, 3.0, 1.0};
  // Every number of hits and misses the clamp allows, on cells along the beam.
  for (int n = 0; n < 40; ++n) {
    mapper->integrate(scan, p);
    for (int32_t x = 0; x < 120; ++x) {
      const int32_t y = mapper->cell_y(3.0);
      const double pr = mapper->probability(x, y);
      const uint8_t want = pr < 0.0 ? kMapUnknown : static_cast<uint8_t>(std::lround(100.0 * pr));
      ASSERT_EQ(mapper->value(x, y), want) << "cell " << x << " after " << n << " scans";
    }
  }
}

TEST(SimMapper, CreateRejectsBadConfig) {
  OccupancyMapConfig c = map_config();
  c.hit_probability = 0.4;
  auto r = OccupancyMap::create(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("hit_probability"), std::string::npos);
  c = map_config();
  c.pool_blocks = 0;
  EXPECT_FALSE(OccupancyMap::create(c));
  c = map_config();
  c.frame_resolution_m = 0.3;
  EXPECT_FALSE(OccupancyMap::create(c));
  c = map_config();
  c.band_ceiling_m = c.band_floor_m;
  EXPECT_FALSE(OccupancyMap::create(c));
  c = map_config();
  c.no_return_free_m = 30.0;
  EXPECT_FALSE(OccupancyMap::create(c));
}

// A scan of `beams` returns at `range_m` all round, from `at`.
LaserScan ring_scan(uint32_t beams, float range_m) {
  LaserScan scan;
  scan.count = beams;
  scan.angle_min_rad = -3.14159265358979;
  scan.angle_increment_rad = 2.0 * 3.14159265358979 / beams;
  for (uint32_t b = 0; b < beams; ++b) scan.ranges_m[b] = range_m;
  return scan;
}

TEST(OccupancyMap, TakesBlocksOnDemandOnEverySideOfTheOrigin) {
  OccupancyMapConfig c = map_config();
  c.pool_blocks = 256;
  auto map = OccupancyMap::create(c);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->blocks_used(), 0U);
  EXPECT_EQ(map->value(0, 0), kMapUnknown);
  int32_t lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
  EXPECT_FALSE(map->known_bounds(lo_x, lo_y, hi_x, hi_y));
  Pose p;
  p.position_m = {-40.0, 25.0, 1.0};  // far from the lattice origin, negative x
  const LaserScan scan = ring_scan(720, 3.0F);
  const IntegrateResult r = map->integrate(scan, p);
  EXPECT_EQ(r.cells_dropped, 0U);
  EXPECT_GT(map->blocks_used(), 0U);
  // The disc of 3 m is 120 cells across: at most 5 x 5 blocks of 32 cells.
  EXPECT_LE(map->blocks_used(), 25U);
  EXPECT_LT(map->value_at(-40.0, 25.0), 50);         // seen free
  EXPECT_GT(map->value_at(-40.0 + 3.02, 25.0), 50);  // the wall hit
  EXPECT_EQ(map->value_at(0.0, 0.0), kMapUnknown);   // never seen
  ASSERT_TRUE(map->known_bounds(lo_x, lo_y, hi_x, hi_y));
  EXPECT_LE(lo_x, map->cell_x(-43.0));
  EXPECT_GE(hi_x, map->cell_x(-37.0));
  EXPECT_EQ(map->blocks_refused(), 0U);
}

TEST(OccupancyMap, AnExhaustedPoolIsCountedAndTheFrameRefusedNeverAllocated) {
  OccupancyMapConfig c = map_config();
  c.pool_blocks = 4;  // far too few for a 10 m disc
  auto stage = MappingStage::create(c);
  ASSERT_TRUE(stage);
  Pose p;
  p.position_m = {0.0, 0.0, 0.5};
  const LaserScan scan = ring_scan(720, 10.0F);
  Grid<uint8_t> grid(stage->frame_shape());
  VoxelFrame frame;
  const MappingResult r = stage->step(scan, p, grid.view(), frame);
  EXPECT_EQ(r.status, MappingStatus::kMapFull);
  EXPECT_GT(r.integrated.cells_dropped, 0U);
  EXPECT_LE(r.integrated.nearest_dropped_m, 2.0);
  EXPECT_EQ(stage->map().blocks_used(), 4U);
  EXPECT_GT(stage->map().blocks_refused(), 0U);
  EXPECT_EQ(stage->cells_dropped(), r.integrated.cells_dropped);
  // Cells already held keep being updated: the map is not corrupted, only incomplete.
  EXPECT_NE(stage->map().value_at(0.01, 0.01), kMapUnknown);
}

// The mapping stage's split (OccupancyMap::integrate_near, then the frame cut, then
// integrate_rest after the hand-off) against integrate() of the whole scan: the cut after
// the near part is bit-identical to the cut of the whole scan, and the maps agree on every
// cell after the rest, also when the rest is left to the next scan's integration.
TEST(OccupancyMap, NearPartThenRestEqualsTheWholeScan) {
  // A 30 m square hall with random pillars, scanned with 20 m beams from random poses.
  auto world = World::create({0.0, 0.0}, 600, 600, 0.05);
  ASSERT_TRUE(world);
  for (int32_t y = 2; y < 598; ++y)
    for (int32_t x = 2; x < 598; ++x) world->set_free(x, y, 0.0F, 2.0F);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int32_t> pos(10, 590);
  for (int p = 0; p < 80; ++p) {
    const int32_t cx = pos(rng), cy = pos(rng);
    for (int32_t y = cy - 3; y <= cy + 3; ++y)
      for (int32_t x = cx - 3; x <= cx + 3; ++x) world->set_rock(x, y);
  }
  ScannerConfig sc;
  sc.beams = 1440;
  sc.fov_deg = 240.0;
  sc.max_range_m = 20.0;
  auto scanner = Scanner::create(sc);
  ASSERT_TRUE(scanner);
  for (const double frame_res : {0.1, 0.05, 0.25}) {
    OccupancyMapConfig c = map_config();
    c.pool_blocks = 512;
    c.frame_resolution_m = frame_res;
    auto whole = OccupancyMap::create(c);
    auto split = OccupancyMap::create(c);
    ASSERT_TRUE(whole && split);
    Grid<uint8_t> cut_whole(whole->frame_shape()), cut_split(split->frame_shape());
    VoxelFrame frame_whole, frame_split;
    std::uniform_real_distribution<double> u(1.0, 29.0), yaw(-3.2, 3.2), off(-0.049, 0.049);
    for (int scans = 0; scans < 12;) {
      Pose p;
      p.position_m = {u(rng), u(rng), 0.5};
      p.yaw_rad = yaw(rng);
      if (world->is_occupied(p.position_m.x(), p.position_m.y(), 0.5)) continue;
      ++scans;
      LaserScan scan;
      scanner->scan(*world, p, scan);
      const IntegrateResult a = whole->integrate(scan, p);
      const IntegrateResult b = split->integrate_near(scan, p);
      EXPECT_EQ(a.beams_used, b.beams_used);
      EXPECT_TRUE(split->has_pending_rest());  // 20 m beams leave the 5 m frame
      // The cut off the frame's centre too: any snapping of the frame origin.
      Eigen::Vector3d at = p.position_m;
      at.x() += off(rng);
      at.y() += off(rng);
      ASSERT_TRUE(whole->cut(at, cut_whole.view(), frame_whole));
      ASSERT_TRUE(split->cut(at, cut_split.view(), frame_split));
      ASSERT_EQ(frame_whole.origin_m, frame_split.origin_m);
      ASSERT_TRUE(std::equal(cut_whole.data(), cut_whole.data() + cut_whole.size(),
                             cut_split.data()))
          << "frame resolution " << frame_res << ", scan " << scans;
      // Every other scan leaves its rest to the next integration, which does it first.
      if (scans % 2 == 0) {
        EXPECT_EQ(split->integrate_rest().cells_dropped, 0U);
        EXPECT_FALSE(split->has_pending_rest());
      }
    }
    (void)split->integrate_rest();
    ASSERT_EQ(whole->blocks_used(), split->blocks_used());
    int32_t lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
    ASSERT_TRUE(whole->known_bounds(lo_x, lo_y, hi_x, hi_y));
    std::size_t differing = 0, known = 0;
    for (int32_t y = lo_y; y <= hi_y; ++y) {
      for (int32_t x = lo_x; x <= hi_x; ++x) {
        const double pw = whole->probability(x, y);
        differing += pw != split->probability(x, y);
        known += pw >= 0.0;
      }
    }
    EXPECT_EQ(differing, 0U) << "frame resolution " << frame_res;
    EXPECT_GT(known, 100000U);
  }
}

TEST(OccupancyMap, TheMappingStageRefusesBadInputAndWrongShapes) {
  auto stage = MappingStage::create(map_config());
  ASSERT_TRUE(stage);
  Grid<uint8_t> grid(stage->frame_shape());
  VoxelFrame frame;
  Pose p;
  p.position_m = {std::nan(""), 0.0, 0.5};
  EXPECT_EQ(stage->step(ring_scan(10, 1.0F), p, grid.view(), frame).status, MappingStatus::kBadInput);
  p.position_m = {1e12, 0.0, 0.5};
  EXPECT_EQ(stage->step(ring_scan(10, 1.0F), p, grid.view(), frame).status, MappingStatus::kBadInput);
  p.position_m = {0.0, 0.0, 0.5};
  Grid<uint8_t> wrong(GridShape{4, 4, 4});
  EXPECT_EQ(stage->step(ring_scan(10, 1.0F), p, wrong.view(), frame).status, MappingStatus::kShapeMismatch);
  EXPECT_EQ(stage->map().blocks_used(), 0U);
  EXPECT_EQ(stage->step(ring_scan(10, 1.0F), p, grid.view(), frame).status, MappingStatus::kOk);
  EXPECT_STREQ(mapping_status_name(MappingStatus::kMapFull), "map_full");
}

}  // namespace
}  // namespace adit
