// FrontierSearch on hand-drawn maps: the nearest frontier through known free space, the
// holes of a wall seen at grazing angle are no frontier, given-up frontiers are skipped,
// the path to a goal keeps off walls and never crosses one, bad config, no heap use.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "stages/frontier_search.h"

#include "platform/rt/alloc_hooks.inc"

namespace adit {
namespace {

// A 0.05 m map drawn with characters, one per map cell, row 0 at the bottom (y up):
// '.' free (value 0), '#' wall (100), ' ' unknown (255).
struct CharMap {
  std::vector<std::string> rows;  // rows[0] is the top of the drawing
  double resolution_m = 0.05;
  int32_t nx() const { return static_cast<int32_t>(rows[0].size()); }
  int32_t ny() const { return static_cast<int32_t>(rows.size()); }
  uint8_t at(int32_t ix, int32_t iy) const {
    if (ix < 0 || iy < 0 || ix >= nx() || iy >= ny()) return 255;
    const char c = rows[static_cast<std::size_t>(ny() - 1 - iy)][static_cast<std::size_t>(ix)];
    return c == '.' ? 0 : c == '#' ? 100 : 255;
  }
};

uint8_t char_value(const void* context, double x_m, double y_m) noexcept {
  const auto* m = static_cast<const CharMap*>(context);
  return m->at(static_cast<int32_t>(std::floor(x_m / m->resolution_m)),
               static_cast<int32_t>(std::floor(y_m / m->resolution_m)));
}

// A map of w x h cells: walls round the border, free inside, then `paint` changes it.
CharMap box_map(int32_t w, int32_t h) {
  CharMap m;
  for (int32_t y = 0; y < h; ++y) {
    std::string row(static_cast<std::size_t>(w), '.');
    if (y == 0 || y == h - 1) row.assign(static_cast<std::size_t>(w), '#');
    row.front() = '#';
    row.back() = '#';
    m.rows.push_back(row);
  }
  return m;
}

void paint(CharMap& m, int32_t x0, int32_t y0, int32_t x1, int32_t y1, char c) {
  for (int32_t y = y0; y < y1; ++y)
    for (int32_t x = x0; x < x1; ++x)
      m.rows[static_cast<std::size_t>(m.ny() - 1 - y)][static_cast<std::size_t>(x)] = c;
}

FrontierSearchConfig config_for(const CharMap& m) {
  FrontierSearchConfig c;
  c.map_size_x_m = m.nx() * m.resolution_m;
  c.map_size_y_m = m.ny() * m.resolution_m;
  c.map_resolution_m = m.resolution_m;
  return c;
}

// Every straight piece of the path stays on map cells that are not walls.
void expect_path_clear(const CharMap& m, const FrontierSearch& f, const FrontierResult& r) {
  for (uint32_t i = 1; i < r.path_count; ++i) {
    const Eigen::Vector2d a = f.path()[i - 1];
    const Eigen::Vector2d b = f.path()[i];
    const int steps = static_cast<int>((b - a).norm() / 0.01) + 1;
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(s) / steps);
      ASSERT_NE(char_value(&m, q.x(), q.y()), 100) << "segment " << i << " hits a wall at " << q.transpose();
    }
  }
}

// A corridor 1.2 m wide, 10 m long, known for its first 6 m, unknown beyond.
CharMap corridor_map() {
  CharMap m = box_map(200, 24);
  paint(m, 120, 1, 199, 23, ' ');
  return m;
}

TEST(FrontierSearch, FindsTheEdgeOfTheKnownCorridorAndPointsIntoTheUnknown) {
  const CharMap m = corridor_map();
  auto f = FrontierSearch::create(config_for(m));
  ASSERT_TRUE(f) << f.error().message;
  const FrontierResult r = f->search_frontier(&m, &char_value, {1.0, 0.6});
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_NEAR(r.target_m.x(), 6.0, 0.3);   // the known part ends at x = 6 m
  EXPECT_GT(r.unknown_dir.x(), 0.9);       // the unknown lies along +x
  ASSERT_GE(r.path_count, 2U);
  EXPECT_EQ(f->path()[0], Eigen::Vector2d(1.0, 0.6));
  EXPECT_NEAR(r.length_m, 5.0, 0.4);       // straight down the corridor
  expect_path_clear(m, *f, r);
}

TEST(FrontierSearch, HolesInAWallAreNoFrontierAndAFullyKnownMapHasNone) {
  // A wall at y = 2 m (map row 40) with unknown rock above it, and a hole in it three
  // coarse cells (0.6 m) wide: the one traversable cell in front of the hole sees only
  // three edge cells, fewer than the four of a stretch of frontier.
  CharMap m = box_map(120, 60);
  paint(m, 1, 41, 119, 59, ' ');
  paint(m, 1, 40, 119, 44, '#');
  paint(m, 32, 40, 44, 44, ' ');
  auto f = FrontierSearch::create(config_for(m));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->search_frontier(&m, &char_value, {1.0, 1.0}).status, FrontierStatus::kNone);
  // A real opening (1.2 m, six coarse cells) into the unknown is one.
  paint(m, 88, 40, 112, 44, ' ');
  const FrontierResult r = f->search_frontier(&m, &char_value, {1.0, 1.0});
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_GT(r.target_m.x(), 4.4);
  EXPECT_LT(r.target_m.x(), 5.8);
  EXPECT_GT(r.unknown_dir.y(), 0.5);
}

TEST(FrontierSearch, TheNearestFrontierWinsAndAGivenUpOneIsSkipped) {
  // Known corridor from x = 3 m to 7 m, unknown at both ends; start at x = 4 m.
  CharMap m = box_map(200, 24);
  paint(m, 1, 1, 60, 23, ' ');
  paint(m, 140, 1, 199, 23, ' ');
  auto f = FrontierSearch::create(config_for(m));
  ASSERT_TRUE(f);
  FrontierResult r = f->search_frontier(&m, &char_value, {4.0, 0.6});
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_LT(r.target_m.x(), 3.3);  // the west end, 1 m away, not the east one, 3 m away
  EXPECT_LT(r.unknown_dir.x(), -0.9);
  ASSERT_TRUE(f->give_up(r.target_m));
  r = f->search_frontier(&m, &char_value, {4.0, 0.6});
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_GT(r.target_m.x(), 6.7);
  ASSERT_TRUE(f->give_up(r.target_m));
  EXPECT_EQ(f->search_frontier(&m, &char_value, {4.0, 0.6}).status, FrontierStatus::kNone);
  EXPECT_EQ(f->given_up_count(), 2U);
}

TEST(FrontierSearch, GoalPathGoesRoundAWallAndKeepsOffIt) {
  // A 6 m x 4 m room cut by a wall from the bottom to 3 m up; start left, goal right.
  CharMap m = box_map(120, 80);
  paint(m, 58, 1, 62, 60, '#');
  auto f = FrontierSearch::create(config_for(m));
  ASSERT_TRUE(f);
  const FrontierResult r = f->search_goal(&m, &char_value, {1.0, 1.0}, {5.0, 1.0});
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_LT((r.target_m - Eigen::Vector2d(5.0, 1.0)).norm(), 1.0);
  expect_path_clear(m, *f, r);
  // It must climb over the wall's top (y > 3 m).
  double top = 0.0;
  for (uint32_t i = 0; i < r.path_count; ++i) top = std::max(top, f->path()[i].y());
  EXPECT_GT(top, 3.0);
  EXPECT_GT(r.length_m, 2.0 * std::hypot(2.0, 2.0) - 0.5);
  // Walled off completely: unreachable.
  paint(m, 58, 60, 62, 79, '#');
  EXPECT_EQ(f->search_goal(&m, &char_value, {1.0, 1.0}, {5.0, 1.0}).status, FrontierStatus::kNone);
  // Outside the searched area.
  EXPECT_EQ(f->search_goal(&m, &char_value, {-1.0, 1.0}, {5.0, 1.0}).status,
            FrontierStatus::kStartOutside);
  EXPECT_EQ(f->search_frontier(&m, &char_value, {std::nan(""), 1.0}).status, FrontierStatus::kNone);
}

TEST(FrontierSearch, TheWindowBoundsTheStretchOfEdgeThatCounts) {
  // The corridor's known end on 0.1 m cells: ten edge cells, 1 m. A 7 x 7 window holds
  // seven of them, fewer than eight; a 13 x 13 window holds all ten.
  const CharMap m = corridor_map();
  FrontierSearchConfig c = config_for(m);
  c.cell_m = 0.1;
  c.min_frontier_cells = 8;
  auto f = FrontierSearch::create(c);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->search_frontier(&m, &char_value, {1.0, 0.6}).status, FrontierStatus::kNone);
  c.window_cells = 6;
  f = FrontierSearch::create(c);
  ASSERT_TRUE(f);
  const FrontierResult r = f->search_frontier(&m, &char_value, {1.0, 0.6});
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_NEAR(r.target_m.x(), 6.0, 0.2);
}

TEST(FrontierSearch, TheBorderOfAnAreaCutToAWindowIsNoFrontier) {
  // A 10 m corridor known end to end, unknown only beyond its east end (x > 9 m). The
  // searched area is cut to a window round the vehicle at x = 2 m, 4 m long: the corridor
  // goes on, known and free, beyond the window's east edge, so that edge is no frontier and
  // no frontier lies in the window.
  CharMap m = box_map(200, 24);
  paint(m, 180, 1, 199, 23, ' ');
  FrontierSearchConfig c = config_for(m);
  c.map_size_x_m = c.cell_m;  // the area comes from set_area, in at most max_cells
  c.map_size_y_m = c.cell_m;
  c.max_cells = 17 * 7;       // 0.2 m cells: the corridor's 1.2 m (7 cells) by 3.4 m
  auto f = FrontierSearch::create(c);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_FALSE(f->set_area({0.0, 0.0}, {10.0, 1.2}, {2.0, 0.6}));  // cut
  ASSERT_LT(f->config().map_origin_m.x() + f->config().map_size_x_m, 8.0);
  EXPECT_EQ(f->search_frontier(&m, &char_value, {2.0, 0.6}).status, FrontierStatus::kNone);
  EXPECT_FALSE(f->is_frontier_near(&m, &char_value,
                                   {f->config().map_origin_m.x() + f->config().map_size_x_m - 0.1, 0.6}));
  // The window moved on to the vehicle at x = 8 m holds the real frontier at 9 m.
  ASSERT_FALSE(f->set_area({0.0, 0.0}, {10.0, 1.2}, {8.0, 0.6}));
  const FrontierResult r = f->search_frontier(&m, &char_value, {8.0, 0.6});
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_NEAR(r.target_m.x(), 9.0, 0.3);
}

// A room 6 m x 4 m split by a wall 0.2 m thick at x = 3 m with one door in it, from
// y = 1.6 m, door_cells map cells (0.05 m) wide; beyond the wall 0.5 m known, then unknown.
CharMap door_map(int32_t door_cells) {
  CharMap m = box_map(120, 80);
  paint(m, 60, 1, 64, 79, '#');
  paint(m, 60, 32, 64, 32 + door_cells, '.');
  paint(m, 74, 1, 119, 79, ' ');
  return m;
}

// Issue 16: the search on the Explorer's old default cells (0.2 m, one cell off the walls)
// went through doors that A* (0.4 m off the walls) cannot pass; on the planner's cells
// (0.1 m, 3 cells: a wall cell's centre at least 0.4 m off) it does not, and still passes
// a door A* does.
TEST(FrontierSearch, OnThePlannersCellsADoorTooNarrowForAStarLeadsToNoFrontier) {
  const Eigen::Vector2d start(1.0, 2.0);
  const CharMap narrow = door_map(12);  // 0.6 m
  FrontierSearchConfig planner = config_for(narrow);
  planner.cell_m = 0.1;
  planner.clearance_cells = 3;
  auto on_planner = FrontierSearch::create(planner);
  ASSERT_TRUE(on_planner) << on_planner.error().message;
  EXPECT_EQ(on_planner->search_frontier(&narrow, &char_value, start).status, FrontierStatus::kNone);

  auto on_coarse = FrontierSearch::create(config_for(narrow));  // 0.2 m, 1 cell
  ASSERT_TRUE(on_coarse) << on_coarse.error().message;
  const FrontierResult through = on_coarse->search_frontier(&narrow, &char_value, start);
  ASSERT_EQ(through.status, FrontierStatus::kFound);
  EXPECT_GT(through.target_m.x(), 3.2);  // behind the door

  const CharMap wide = door_map(18);  // 0.9 m
  const FrontierResult r = on_planner->search_frontier(&wide, &char_value, start);
  ASSERT_EQ(r.status, FrontierStatus::kFound);
  EXPECT_GT(r.target_m.x(), 3.2);
  expect_path_clear(wide, *on_planner, r);
}

TEST(FrontierSearch, BadConfigNamesTheField) {
  FrontierSearchConfig c = config_for(corridor_map());
  c.cell_m = 0.07;  // not a whole number of 0.05 m cells
  auto f = FrontierSearch::create(c);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("cell_m"), std::string::npos) << f.error().message;
  c = config_for(corridor_map());
  c.map_size_y_m = -1.0;
  f = FrontierSearch::create(c);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("map_size_y_m"), std::string::npos);
  c = config_for(corridor_map());
  c.min_frontier_cells = 0;
  EXPECT_FALSE(FrontierSearch::create(c));
  c = config_for(corridor_map());
  c.min_frontier_cells = 50;  // more than the 7 x 7 window holds
  f = FrontierSearch::create(c);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("min_frontier_cells"), std::string::npos) << f.error().message;
  c = config_for(corridor_map());
  c.window_cells = 0;
  f = FrontierSearch::create(c);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("window_cells"), std::string::npos) << f.error().message;
}

TEST(FrontierSearch, SearchesDoNotAllocate) {
  const CharMap m = corridor_map();
  auto f = FrontierSearch::create(config_for(m));
  ASSERT_TRUE(f);
  const auto before = rt::thread_heap_allocations();
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(f->search_frontier(&m, &char_value, {1.0 + 0.1 * i, 0.6}).status, FrontierStatus::kFound);
    EXPECT_EQ(f->search_goal(&m, &char_value, {1.0 + 0.1 * i, 0.6}, {5.0, 0.6}).status,
              FrontierStatus::kFound);
  }
  EXPECT_EQ(rt::thread_heap_allocations(), before);
}

}  // namespace
}  // namespace adit
