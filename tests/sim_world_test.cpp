// World queries and the procedural mine generator: determinism, required features,
// widths and heights in range, a flyable route.
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "tests/tests_support/test_support.h"
#include "tools/sim/forest_world.h"
#include "tools/sim/loaded_world.h"
#include "tools/sim/mine_world.h"
#include "tools/sim/office_world.h"
#include "tools/sim/sim_world.h"
#include "tools/sim/world_metrics.h"
#include "tools/sim/world.h"

namespace adit::sim {
namespace {

TEST(SimWorld, CreateRejectsBadInput) {
  EXPECT_FALSE(World::create({0, 0}, 0, 10, 0.05));
  EXPECT_FALSE(World::create({0, 0}, 10, 10, 0.0));
  EXPECT_FALSE(World::create({0, 0}, 10, 10, std::nan("")));
  EXPECT_FALSE(World::create({std::nan(""), 0}, 10, 10, 0.05));
  EXPECT_TRUE(World::create({0, 0}, 10, 10, 0.05));
}

TEST(SimWorld, QueriesFollowCellAndBand) {
  auto w = World::create({-1.0, 2.0}, 20, 10, 0.1);
  ASSERT_TRUE(w);
  EXPECT_TRUE(w->is_occupied(-0.95, 2.05, 0.5));  // all rock at first
  ASSERT_TRUE(w->set_free(3, 4, 0.5F, 2.0F));
  // Cell (3, 4) covers x in [-0.7, -0.6), y in [2.4, 2.5).
  EXPECT_FALSE(w->is_occupied(-0.65, 2.45, 0.5));
  EXPECT_FALSE(w->is_occupied(-0.65, 2.45, 1.99));
  EXPECT_TRUE(w->is_occupied(-0.65, 2.45, 0.49));  // below the floor
  EXPECT_TRUE(w->is_occupied(-0.65, 2.45, 2.0));   // at the ceiling
  EXPECT_TRUE(w->is_occupied(-0.55, 2.45, 1.0));   // neighbour cell
  EXPECT_TRUE(w->is_occupied(-5.0, 2.45, 1.0));    // outside
  EXPECT_TRUE(w->is_occupied(std::nan(""), 2.45, 1.0));
  EXPECT_EQ(w->grid().shape, (GridShape{20, 10, 1}));
  EXPECT_EQ(w->grid().at({3, 4, 0}), kCellFree);
  EXPECT_EQ(w->grid().at({4, 4, 0}), kCellRock);
  EXPECT_FALSE(w->set_free(3, 4, 1.0F, 1.0F));  // empty band
  EXPECT_FALSE(w->set_free(30, 4, 0.0F, 1.0F)); // outside
  EXPECT_TRUE(w->set_rock(3, 4));
  EXPECT_TRUE(w->is_occupied(-0.65, 2.45, 1.0));
  EXPECT_EQ(w->free_cells(), 0U);
}

TEST(SimWorld, PaletteFullIsAnErrorNotAWrap) {
  auto w = World::create({0, 0}, 300, 1, 0.1);
  ASSERT_TRUE(w);
  for (int32_t i = 0; i < 255; ++i) ASSERT_TRUE(w->set_free(i, 0, 0.0F, 1.0F + 0.01F * static_cast<float>(i)));
  EXPECT_FALSE(w->set_free(255, 0, 0.0F, 9.0F));
  EXPECT_TRUE(w->set_free(256, 0, 0.0F, 1.0F));  // an existing band is fine
}

bool same_world(const World& a, const World& b) {
  if (a.nx() != b.nx() || a.ny() != b.ny() || a.origin_m() != b.origin_m()) return false;
  const std::size_t n = a.grid().size();
  for (std::size_t i = 0; i < n; ++i) {
    if (a.grid()[i] != b.grid()[i]) return false;
    if (a.grid()[i] == kCellFree) {
      const Band& x = a.palette()[a.band_indices()[i]];
      const Band& y = b.palette()[b.band_indices()[i]];
      if (x.floor_m != y.floor_m || x.ceiling_m != y.ceiling_m) return false;
    }
  }
  return true;
}

TEST(SimMineWorld, DeterministicForASeed) {
  MineWorldConfig c;
  c.seed = 7;
  auto a = build_mine_world(c);
  auto b = build_mine_world(c);
  ASSERT_TRUE(a && b);
  EXPECT_TRUE(same_world(a->world, b->world));
  c.seed = 8;
  auto d = build_mine_world(c);
  ASSERT_TRUE(d);
  EXPECT_FALSE(same_world(a->world, d->world));
}

TEST(SimMineWorld, RejectsBadConfig) {
  MineWorldConfig c;
  c.min_width_m = 5.0;  // > max_width_m
  auto r = build_mine_world(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("max_width_m"), std::string::npos);
  c = {};
  c.total_length_m = 10.0;
  EXPECT_FALSE(build_mine_world(c));
  c = {};
  c.resolution_m = -1.0;
  EXPECT_FALSE(build_mine_world(c));
}

bool walk_free(const World& w, Eigen::Vector2d from, Eigen::Vector2d dir, double length, double z) {
  for (double s = 0.0; s <= length; s += 0.02) {
    const Eigen::Vector2d p = from + s * dir;
    if (w.is_occupied(p.x(), p.y(), z)) return false;
  }
  return true;
}

// Directions of every tunnel segment leaving point p.
std::vector<Eigen::Vector2d> branches_at(const MineWorld& m, Eigen::Vector2d p) {
  std::vector<Eigen::Vector2d> dirs;
  for (const Tunnel& t : m.tunnels) {
    const auto& c = t.centreline_m;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if ((c[i] - p).norm() > 1e-6) continue;
      if (i > 0) dirs.push_back((c[i - 1] - p).normalized());
      if (i + 1 < c.size()) dirs.push_back((c[i + 1] - p).normalized());
    }
  }
  return dirs;
}

void check_mine(const MineWorld& m, const MineWorldConfig& c, std::size_t min_junctions) {
  const World& w = m.world;
  // Widths and heights, per segment and in the ground truth's bands.
  for (const Tunnel& t : m.tunnels) {
    ASSERT_EQ(t.width_m.size() + 1, t.centreline_m.size());
    for (double x : t.width_m) {
      EXPECT_GE(x, c.min_width_m);
      EXPECT_LE(x, c.max_width_m);
    }
    for (double h : t.height_m) {
      EXPECT_GE(h, c.min_height_m);
      EXPECT_LE(h, c.max_height_m);
    }
  }
  for (std::size_t b = 1; b < w.palette().size(); ++b) {
    EXPECT_EQ(w.palette()[b].floor_m, 0.0F);
    EXPECT_GE(w.palette()[b].ceiling_m, static_cast<float>(c.min_height_m));
    EXPECT_LE(w.palette()[b].ceiling_m, static_cast<float>(c.max_height_m) + 1e-6F);
  }
  // Four-way junctions: four branches, pairwise apart, each free for 4 m at 0.5 m height.
  ASSERT_GE(m.features.four_way_junctions_m.size(), min_junctions);
  for (const Eigen::Vector2d& j : m.features.four_way_junctions_m) {
    const auto dirs = branches_at(m, j);
    ASSERT_EQ(dirs.size(), 4U);
    for (std::size_t a = 0; a < 4; ++a) {
      EXPECT_TRUE(walk_free(w, j, dirs[a], 4.0, 0.5)) << "junction " << j.transpose();
      for (std::size_t b = a + 1; b < 4; ++b) EXPECT_LT(dirs[a].dot(dirs[b]), std::cos(0.8));
    }
  }
  // Dead ends: free at the end, rock within half the widest tunnel ahead, free behind.
  ASSERT_GE(m.features.dead_ends_m.size(), 2U);
  for (std::size_t i = 0; i < m.features.dead_ends_m.size(); ++i) {
    const Eigen::Vector2d p = m.features.dead_ends_m[i];
    const Eigen::Vector2d d = m.features.dead_end_dirs[i];
    EXPECT_FALSE(w.is_occupied(p.x(), p.y(), 0.5));
    EXPECT_FALSE(walk_free(w, p, d, 0.5 * c.max_width_m + 0.1, 0.5)) << "dead end " << p.transpose();
    EXPECT_TRUE(walk_free(w, p, -d, 3.0, 0.5));
  }
  EXPECT_GE(m.features.bends_m.size(), 1U);
  // The route flies inside the tunnel band all the way, starting at the world's start.
  ASSERT_GE(m.route_m.size(), 2U);
  EXPECT_EQ(m.route_m.front(), w.start().position_m);
  for (std::size_t i = 1; i < m.route_m.size(); ++i) {
    const Eigen::Vector3d a = m.route_m[i - 1];
    const Eigen::Vector3d b = m.route_m[i];
    for (double u = 0.0; u <= 1.0; u += 0.001) {
      const Eigen::Vector3d p = a + u * (b - a);
      ASSERT_FALSE(w.is_occupied(p.x(), p.y(), p.z())) << p.transpose();
      ASSERT_GE(p.z(), 0.4);
    }
  }
}

TEST(SimMineWorld, SmallWorldHasJunctionDeadEndBendAndRoute) {
  for (uint64_t seed : {1ULL, 2ULL, 3ULL, 42ULL}) {
    MineWorldConfig c;
    c.seed = seed;
    auto m = build_mine_world(c);
    ASSERT_TRUE(m) << m.error().message;
    SCOPED_TRACE(seed);
    check_mine(*m, c, 1);
    EXPECT_NEAR(m->total_length_m, 110.0, 1e-6);
    EXPECT_GE(m->route_length_m, 60.0);
    EXPECT_LE(m->route_length_m, 100.0);
  }
}

TEST(SimMineWorld, TotalLengthScalesTheLayout) {
  MineWorldConfig c;
  c.total_length_m = 300.0;
  auto m = build_mine_world(c);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->total_length_m, 300.0, 1e-6);
}

TEST(SimMineWorld, SubtWorldHasEveryFeature) {
  MineWorldConfig c;
  c.kind = MineKind::kSubt;
  c.seed = 3;
  auto m = build_mine_world(c);
  ASSERT_TRUE(m) << m.error().message;
  const World& w = m->world;
  check_mine(*m, c, 3);
  EXPECT_NEAR(m->total_length_m, 800.0, 1e-6);
  EXPECT_GE(m->features.dead_ends_m.size(), 5U);
  EXPECT_GE(m->features.bends_m.size(), 3U);
  ASSERT_EQ(m->features.pillars_m.size(), 4U);
  for (const auto& p : m->features.pillars_m) EXPECT_TRUE(w.is_occupied(p.x(), p.y(), 0.5));
  ASSERT_EQ(m->features.blocked_plugs_m.size(), 1U);
  // The plug is rock, and the pocket behind it is not reachable from the start.
  const Eigen::Vector2d plug = m->features.blocked_plugs_m[0];
  EXPECT_TRUE(w.is_occupied(plug.x(), plug.y(), 0.5));
  const Tunnel& pocket = m->tunnels.back();
  const Eigen::Vector2d in_pocket = pocket.centreline_m[1];
  ASSERT_FALSE(w.is_occupied(in_pocket.x(), in_pocket.y(), 0.5));
  std::vector<uint8_t> seen(w.grid().size(), 0);
  std::queue<std::pair<int32_t, int32_t>> q;
  const auto sx = w.cell_x(w.start().position_m.x());
  const auto sy = w.cell_y(w.start().position_m.y());
  q.emplace(sx, sy);
  seen[static_cast<std::size_t>(sy * w.nx() + sx)] = 1;
  while (!q.empty()) {
    auto [x, y] = q.front();
    q.pop();
    const int32_t nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& d : nb) {
      const int32_t ax = x + d[0];
      const int32_t ay = y + d[1];
      if (!w.cell_free(ax, ay)) continue;
      auto& s = seen[static_cast<std::size_t>(ay * w.nx() + ax)];
      if (s) continue;
      s = 1;
      q.emplace(ax, ay);
    }
  }
  EXPECT_EQ(seen[static_cast<std::size_t>(w.cell_y(in_pocket.y()) * w.nx() + w.cell_x(in_pocket.x()))], 0);
  const Eigen::Vector2d end = m->route_m.back().head<2>();
  EXPECT_EQ(seen[static_cast<std::size_t>(w.cell_y(end.y()) * w.nx() + w.cell_x(end.x()))], 1);
}

std::size_t count_reachable(const World& w) {
  const auto r = reachable_cells(w, w.start().position_m.head<2>());
  return static_cast<std::size_t>(std::count(r.begin(), r.end(), uint8_t{1}));
}

TEST(SimOfficeWorld, RoomsOpenOnTheCorridorAndAllIsReachable) {
  for (uint64_t seed : {1ULL, 5ULL}) {
    OfficeWorldConfig c;
    c.seed = seed;
    auto w = build_office_world(c);
    ASSERT_TRUE(w) << w.error().message;
    const Pose& s = w->start();
    EXPECT_FALSE(w->is_occupied(s.position_m.x(), s.position_m.y(), s.position_m.z()));
    // Every free cell (corridor and every room) is reachable through the doors.
    EXPECT_EQ(count_reachable(*w), w->free_cells());
    // Rooms: free space well beyond the corridor on both sides.
    EXPECT_FALSE(w->is_occupied(10.0, 1.0 + 0.2 + 2.5, 1.0));
    EXPECT_FALSE(w->is_occupied(10.0, -(1.0 + 0.2 + 2.5), 1.0));
    EXPECT_TRUE(w->is_occupied(10.0, 0.0, 2.6));  // above the ceiling
    auto again = build_office_world(c);
    EXPECT_TRUE(same_world(*w, *again));
  }
  OfficeWorldConfig bad;
  bad.door_width_m = 10.0;
  auto r = build_office_world(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("door_width_m"), std::string::npos);
}

TEST(SimForestWorld, TrunksKeepTheirGapAndTheStartIsClear) {
  ForestWorldConfig c;
  c.seed = 2;
  auto f = build_forest_world(c);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_GT(f->trunks_m.size(), 30U);
  double dmin = 1e9, dmax = 0;
  for (std::size_t i = 0; i < f->trunks_m.size(); ++i) {
    const auto& a = f->trunks_m[i];
    dmin = std::min(dmin, a.z());
    dmax = std::max(dmax, a.z());
    EXPECT_TRUE(f->world.is_occupied(a.x(), a.y(), 1.0));
    for (std::size_t j = i + 1; j < f->trunks_m.size(); ++j) {
      const auto& b = f->trunks_m[j];
      EXPECT_GE((a.head<2>() - b.head<2>()).norm() - 0.5 * (a.z() + b.z()), c.min_gap_m);
    }
  }
  EXPECT_LT(dmin, dmax);  // varied diameters
  const Pose& s = f->world.start();
  EXPECT_GE(clearance_m(f->world, s.position_m, 5.0), 1.0);
  EXPECT_EQ(count_reachable(f->world), f->world.free_cells());
  auto again = build_forest_world(c);
  EXPECT_TRUE(same_world(f->world, again->world));
  c.max_trunk_diameter_m = 5.0;
  EXPECT_FALSE(build_forest_world(c));
}

TEST(SimWorldMetrics, ClearanceMatchesDenseSampling) {
  // Random rock on a 3 m x 3 m world; low ceilings in part of it.
  auto w = World::create({0.0, 0.0}, 60, 60, 0.05);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> r(0, 24);
  for (int32_t y = 1; y < 59; ++y)
    for (int32_t x = 1; x < 59; ++x)
      if (r(rng) != 0) w->set_free(x, y, 0.0F, x > 40 ? 0.9F : 2.0F);
  std::uniform_real_distribution<double> u(0.2, 2.8);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.5 + 0.3 * u(rng));
    const double fast = clearance_m(*w, p, 0.6);
    if (w->is_occupied(p.x(), p.y(), p.z())) {
      EXPECT_EQ(fast, 0.0);
      continue;
    }
    // Oracle: nearest of dense samples in rock at p's height, and floor/ceiling.
    const Band& b = w->band_of(w->cell_x(p.x()), w->cell_y(p.y()));
    double slow = std::min({0.6, p.z() - static_cast<double>(b.floor_m),
                            static_cast<double>(b.ceiling_m) - p.z()});
    for (double y = p.y() - 0.7; y <= p.y() + 0.7; y += 0.0025)
      for (double x = p.x() - 0.7; x <= p.x() + 0.7; x += 0.0025)
        if (w->is_occupied(x, y, p.z())) slow = std::min(slow, std::hypot(x - p.x(), y - p.y()));
    EXPECT_LE(fast, slow + 1e-9) << i;
    EXPECT_GE(fast, slow - 0.004) << i;
  }
  EXPECT_EQ(clearance_m(*w, {-1.0, 1.0, 1.0}, 1.0), 0.0);
}

TEST(SimWorldMetrics, SeeableCellsAreInSightOfWhereTheDiscCanGo) {
  // 0.1 m cells. A 4 m x 4 m hall (x 0..4), then along x = 4..4.2 a wall with a 0.3 m gap
  // (y 1.9..2.2), and behind it a second hall (x 4.2..8). A disc of radius 0.175 m cannot
  // pass the gap; the second hall is seen through it, in a fan, but not behind the wall.
  auto w = World::create({0.0, 0.0}, 82, 42, 0.1);
  ASSERT_TRUE(w);
  auto free_box = [&](double x0, double y0, double x1, double y1) {
    for (int32_t y = w->cell_y(y0 + 0.05); y < w->cell_y(y1 + 0.05); ++y)
      for (int32_t x = w->cell_x(x0 + 0.05); x < w->cell_x(x1 + 0.05); ++x) w->set_free(x, y, 0.0F, 2.0F);
  };
  free_box(0.1, 0.1, 4.0, 4.1);
  free_box(4.0, 1.9, 4.2, 2.2);
  free_box(4.2, 0.1, 8.1, 4.1);
  const std::vector<uint8_t> seen = seeable_cells(*w, {2.0, 2.0}, 0.175, 20.0);
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(82 * 42));
  auto at = [&](double x, double y) { return seen[static_cast<std::size_t>(w->cell_y(y) * 82 + w->cell_x(x))]; };
  EXPECT_EQ(at(2.0, 2.0), 1);
  EXPECT_EQ(at(0.15, 0.15), 1);  // a corner of the hall: in sight of the disc's reach
  EXPECT_EQ(at(4.1, 2.05), 1);   // in the gap
  EXPECT_EQ(at(6.0, 2.05), 1);   // through the gap, straight on
  EXPECT_EQ(at(4.35, 0.25), 0);  // behind the wall, out of sight from the first hall
  EXPECT_EQ(at(4.35, 3.95), 0);
  EXPECT_EQ(at(4.1, 1.0), 0);    // rock
  // Everything reachable by the disc is seeable; the flood alone (reachable_cells) also
  // takes the hidden corners of the second hall.
  const std::vector<uint8_t> flood = reachable_cells(*w, {2.0, 2.0});
  EXPECT_EQ(flood[static_cast<std::size_t>(w->cell_y(0.25) * 82 + w->cell_x(4.35))], 1);
  EXPECT_TRUE(seeable_cells(*w, {4.1, 1.0}, 0.175, 20.0).empty());  // from rock
}

TEST(SimLoadedWorld, FromOccupancyThresholdsAndFindsAStart) {
  // 10 x 6 cells: border rock, an unknown cell and one occupied at 60.
  std::vector<uint8_t> occ(60, 0);
  for (int32_t x = 0; x < 10; ++x) occ[static_cast<std::size_t>(x)] = occ[static_cast<std::size_t>(50 + x)] = 100;
  occ[22] = 255;
  occ[23] = 60;
  occ[24] = 40;
  LoadedWorldConfig c;
  auto w = world_from_occupancy(occ.data(), 10, 6, 0.1, {1.0, 2.0}, c);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_TRUE(w->is_occupied(1.25, 2.05, 1.0));   // cell (2, 0): border
  EXPECT_TRUE(w->is_occupied(1.25, 2.25, 1.0));   // cell (2, 2): unknown is rock
  EXPECT_TRUE(w->is_occupied(1.35, 2.25, 1.0));   // cell (3, 2): 60 > 50
  EXPECT_FALSE(w->is_occupied(1.45, 2.25, 1.0));  // cell (4, 2): 40
  EXPECT_TRUE(w->is_occupied(1.45, 2.25, 2.6));   // above the band
  const Pose& s = w->start();
  EXPECT_FALSE(w->is_occupied(s.position_m.x(), s.position_m.y(), s.position_m.z()));
  c.unknown_is_rock = false;
  auto w2 = world_from_occupancy(occ.data(), 10, 6, 0.1, {1.0, 2.0}, c);
  EXPECT_FALSE(w2->is_occupied(1.25, 2.25, 1.0));
  occ[30] = 150;
  auto bad = world_from_occupancy(occ.data(), 10, 6, 0.1, {1.0, 2.0}, c);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("(0, 3)"), std::string::npos);
  c.use_start = true;
  c.start.position_m = {1.05, 2.05, 1.0};
  occ[30] = 0;
  EXPECT_FALSE(world_from_occupancy(occ.data(), 10, 6, 0.1, {1.0, 2.0}, c));
  EXPECT_FALSE(load_world("nowhere.txt", {}));
  EXPECT_FALSE(load_world("/nonexistent/x.yaml", {}));
}

TEST(SimLoadedWorld, LoadsSharedMaps) {
  const std::string dir = adit::test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR not set: shared maps not available";
  auto cave = load_world(dir + "/occmaps/stage_cave.yaml", {});
  ASSERT_TRUE(cave) << cave.error().message;
  EXPECT_NEAR(cave->resolution_m(), 0.032, 1e-12);
  EXPECT_GT(count_reachable(*cave), 1000U);
  const Pose& s = cave->start();
  EXPECT_GT(clearance_m(*cave, s.position_m, 5.0), 0.5);
  auto room = load_world(dir + "/movingai2d/maps/8room_000.map", {});
  ASSERT_TRUE(room) << room.error().message;
  EXPECT_GT(room->free_cells(), 1000U);
}

// A map has no seed of its own: the seed turns the start heading (golden angle steps), so
// seeds of a map differ in what the scanner first sees and what lies in its blind sector.
TEST(SimLoadedWorld, TheSeedTurnsAMapsStartHeadingOnly) {
  const std::string dir = adit::test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR not set: shared maps not available";
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  EXPECT_EQ(map_start_turn_rad(0), 0.0);
  EXPECT_EQ(map_start_turn_rad(1), 0.0);
  EXPECT_NEAR(map_start_turn_rad(2), 137.5 * kDeg, 1e-12);
  EXPECT_NEAR(map_start_turn_rad(3), 275.0 * kDeg, 1e-12);
  EXPECT_NEAR(map_start_turn_rad(4), 52.5 * kDeg, 1e-12);
  for (uint64_t a = 1; a <= 100; ++a) {
    EXPECT_GE(map_start_turn_rad(a), 0.0);
    EXPECT_LT(map_start_turn_rad(a), 360.0 * kDeg);
    for (uint64_t b = a + 1; b <= 100; ++b)
      EXPECT_GT(std::abs(map_start_turn_rad(a) - map_start_turn_rad(b)), 0.1 * kDeg) << a << " " << b;
  }
  const std::string map = dir + "/occmaps/stage_cave.yaml";
  auto one = build_world(world_config_from_name(map, 1));
  auto four = build_world(world_config_from_name(map, 4));
  ASSERT_TRUE(one) << one.error().message;
  ASSERT_TRUE(four) << four.error().message;
  EXPECT_EQ(one->start().position_m, four->start().position_m);
  EXPECT_NEAR(std::remainder(four->start().yaw_rad - one->start().yaw_rad - 52.5 * kDeg, 360.0 * kDeg), 0.0, 1e-9);
  EXPECT_EQ(one->free_cells(), four->free_cells());
  // Built-in worlds keep their own seeds: the turn is for map files only.
  auto small = build_world(world_config_from_name("small", 4));
  ASSERT_TRUE(small) << small.error().message;
  MineWorldConfig mc;
  mc.seed = 4;
  auto mine = build_mine_world(mc);
  ASSERT_TRUE(mine) << mine.error().message;
  EXPECT_EQ(small->start().yaw_rad, mine->world.start().yaw_rad);
}

}  // namespace
}  // namespace adit::sim
