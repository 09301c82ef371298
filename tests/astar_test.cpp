// A* stage against an independent brute-force Dijkstra (written here, sharing no code with
// stages/astar.cpp) on random 2D and 3D grids, plus statuses, budgets, the ESDF cost,
// Pohl weighting, reuse of one stage object and the no-allocation rule of plan().
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <queue>
#include <random>
#include <vector>

#include "memory/grid.h"
#include "memory/path.h"
#include "stages/astar.h"

// The project's allocation hooks (every operator new and malloc call counted, per thread),
// so that a test can prove a step allocates nothing.
#include "platform/rt/alloc_hooks.inc"

namespace {
long heap_allocations_here() { return static_cast<long>(adit::rt::thread_heap_allocations()); }
}  // namespace

namespace adit {
namespace {

constexpr double kRoot2 = 1.4142135623730951;
constexpr double kRoot3 = 1.7320508075688772;

// ---- the oracle -------------------------------------------------------------------------

struct Oracle {
  GridShape shape;
  std::vector<char> free;  // 1 = traversable

  bool is_free(int x, int y, int z) const {
    const Index3 p{x, y, z};
    return shape.contains(p) && free[shape.index(p)] != 0;
  }
  // The Moving AI rule, written out: every voxel of the box spanned by a and b is free.
  bool legal(Index3 a, Index3 b) const {
    for (int x : {a.x, b.x}) {
      for (int y : {a.y, b.y}) {
        for (int z : {a.z, b.z}) {
          if (!is_free(x, y, z)) return false;
        }
      }
    }
    return true;
  }
  // Shortest distances from `source` (voxel units), +inf where unreachable; with
  // `enter_cost`, a step into voxel q also costs enter_cost[q].
  std::vector<double> dijkstra(Index3 source, const std::vector<double>* enter_cost = nullptr) const {
    std::vector<double> dist(shape.voxels(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[shape.index(source)] = 0.0;
    open.push({0.0, shape.index(source)});
    const int zr = shape.nz == 1 ? 0 : 1;
    while (!open.empty()) {
      const auto [d, i] = open.top();
      open.pop();
      if (d > dist[i]) continue;
      const Index3 p = shape.unindex(i);
      for (int dz = -zr; dz <= zr; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int k = std::abs(dx) + std::abs(dy) + std::abs(dz);
            if (k == 0) continue;
            const Index3 q{p.x + dx, p.y + dy, p.z + dz};
            if (!shape.contains(q) || !legal(p, q)) continue;
            const double nd = d + (k == 1 ? 1.0 : k == 2 ? kRoot2 : kRoot3) +
                              (enter_cost != nullptr ? (*enter_cost)[shape.index(q)] : 0.0);
            if (nd < dist[shape.index(q)]) {
              dist[shape.index(q)] = nd;
              open.push({nd, shape.index(q)});
            }
          }
        }
      }
    }
    return dist;
  }
};

// Brute-force signed EDT in metres (voxel centres), for the f_dist tests.
std::vector<float> brute_esdf(const Oracle& o, double resolution_m) {
  std::vector<float> out(o.shape.voxels());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Index3 p = o.shape.unindex(i);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < out.size(); ++j) {
      if ((o.free[j] != 0) == (o.free[i] != 0)) continue;
      const Index3 q = o.shape.unindex(j);
      const double d2 = double(p.x - q.x) * (p.x - q.x) + double(p.y - q.y) * (p.y - q.y) +
                        double(p.z - q.z) * (p.z - q.z);
      best = std::min(best, d2);
    }
    const double d = std::sqrt(best) * resolution_m;
    out[i] = static_cast<float>(o.free[i] != 0 ? d : -d);
  }
  return out;
}

// The paper's penalty as the cost of entering each voxel: f_dist(d) = w * max(0, (ref - d) / ref)^2.
std::vector<double> enter_costs(const std::vector<float>& esdf, double weight, double ref) {
  std::vector<double> enter(esdf.size());
  for (std::size_t i = 0; i < esdf.size(); ++i) {
    const double t = std::max(0.0, (ref - static_cast<double>(esdf[i])) / ref);
    enter[i] = weight * t * t;
  }
  return enter;
}

std::vector<float> plus_minus_one(const Oracle& o) {
  std::vector<float> out(o.shape.voxels());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = o.free[i] != 0 ? 1.0f : -1.0f;
  return out;
}

Oracle random_grid(std::mt19937& rng, GridShape shape, double density) {
  Oracle o;
  o.shape = shape;
  o.free.resize(shape.voxels());
  std::bernoulli_distribution blocked(density);
  for (auto& f : o.free) f = blocked(rng) ? 0 : 1;
  return o;
}

Index3 random_free(std::mt19937& rng, const Oracle& o) {
  std::uniform_int_distribution<std::size_t> pick(0, o.shape.voxels() - 1);
  for (int tries = 0; tries < 10000; ++tries) {
    const std::size_t i = pick(rng);
    if (o.free[i] != 0) return o.shape.unindex(i);
  }
  return Index3{-1, -1, -1};
}

// Checks that `path` is a legal walk from start to end under the oracle and returns its
// geometric length.
double check_path(const Oracle& o, const PathView& path, Index3 start, Index3 end) {
  EXPECT_GE(path.count, 1u);
  if (path.count == 0) return -1.0;
  EXPECT_EQ(path.voxels[0], start);
  EXPECT_EQ(path.voxels[path.count - 1], end);
  double length = 0.0;
  for (uint32_t i = 0; i + 1 < path.count; ++i) {
    const Index3 a = path.voxels[i];
    const Index3 b = path.voxels[i + 1];
    const int k = (a.x != b.x) + (a.y != b.y) + (a.z != b.z);
    EXPECT_TRUE(std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1 && std::abs(a.z - b.z) <= 1 &&
                k >= 1)
        << "step " << i << " is not a unit move";
    EXPECT_TRUE(o.legal(a, b)) << "step " << i << " cuts a corner or enters a blocked voxel";
    length += k == 1 ? 1.0 : k == 2 ? kRoot2 : kRoot3;
  }
  return length;
}

struct PathBuffer {
  explicit PathBuffer(uint32_t capacity) : storage(capacity) {}
  PathView view() { return PathView{storage.data(), static_cast<uint32_t>(storage.size()), 0}; }
  std::vector<Index3> storage;
};

AstarStage make_stage(AstarConfig config) {
  Expected<AstarStage> stage = AstarStage::create(config);
  EXPECT_TRUE(stage.has_value()) << stage.error().message;
  return std::move(*stage);
}

AstarConfig exact_config(GridShape max_shape) {
  AstarConfig c;
  c.max_shape = max_shape;
  c.robot_radius_m = 0.0;
  c.epsilon = 0.0;
  c.obstacle_weight = 0.0;
  return c;
}

// ---- shortest paths vs the oracle --------------------------------------------------------

// Obstacle densities are drawn from [0, max_density); the default is 0.45 in 2D, 0.35 in 3D.
void compare_random(int dims, int grids, int queries_per_grid, uint32_t seed,
                    double max_density = 0.0, bool plane_heuristic = false) {
  std::mt19937 rng(seed);
  const GridShape max_shape = dims == 2 ? GridShape{40, 40, 1} : GridShape{14, 14, 14};
  AstarConfig config = exact_config(max_shape);
  config.plane_heuristic = plane_heuristic;
  AstarStage stage = make_stage(config);
  PathBuffer buffer(static_cast<uint32_t>(max_shape.voxels()));
  int found = 0;
  int no_path = 0;
  for (int g = 0; g < grids; ++g) {
    std::uniform_int_distribution<int> side(dims == 2 ? 3 : 2, dims == 2 ? 40 : 14);
    const GridShape shape{side(rng), side(rng), dims == 2 ? 1 : side(rng)};
    const double top = max_density > 0.0 ? max_density : dims == 2 ? 0.45 : 0.35;
    const double density = std::uniform_real_distribution<double>(0.0, top)(rng);
    const Oracle o = random_grid(rng, shape, density);
    const std::vector<float> esdf = plus_minus_one(o);
    for (int k = 0; k < queries_per_grid; ++k) {
      const Index3 s = random_free(rng, o);
      const Index3 t = random_free(rng, o);
      if (s.x < 0 || t.x < 0) continue;
      const double expected = o.dijkstra(s)[shape.index(t)];
      PathView path = buffer.view();
      const AstarResult r =
          stage.plan(GridView<const float>{esdf.data(), shape}, 0.1, s, t, AstarBudget{}, path);
      SCOPED_TRACE(::testing::Message() << "grid " << g << " " << shape.nx << "x" << shape.ny << "x"
                                        << shape.nz << " density " << density << " query " << k);
      if (std::isinf(expected)) {
        EXPECT_EQ(r.status, AstarStatus::kNoPath);
        EXPECT_EQ(path.count, 0u);
        ++no_path;
      } else {
        ASSERT_EQ(r.status, AstarStatus::kFound);
        EXPECT_NEAR(r.length, expected, 1e-9);
        EXPECT_NEAR(r.cost, expected, 1e-9);
        EXPECT_NEAR(check_path(o, path, s, t), expected, 1e-9);
        ++found;
      }
    }
  }
  // The generator must exercise both outcomes, or the test proves little.
  EXPECT_GT(found, grids);
  EXPECT_GT(no_path, 0);
}

TEST(AstarOracle, ShortestPathsOnRandom2dGrids) { compare_random(2, 300, 4, 12345u); }
TEST(AstarOracle, ShortestPathsOnRandom3dGrids) { compare_random(3, 200, 4, 777u); }
// With uniform costs 2D prunes the successors another shortest path also reaches (the
// canonical ordering, DirTable::canonical2): sparse grids are where such ties abound.
TEST(AstarOracle, ShortestPathsThroughTiesOnSparse2dGrids) {
  compare_random(2, 1500, 8, 4242u, 0.15);
}

TEST(AstarOracle, CornerCuttingIsForbidden) {
  // . #      a diagonal from (0,0) to (1,1) would pass between the two blocked cells'
  // # .      corners; the rule forbids it, so there is no path at all.
  Oracle o;
  o.shape = GridShape{2, 2, 1};
  o.free = {1, 0, 0, 1};
  AstarStage stage = make_stage(exact_config(o.shape));
  PathBuffer buffer(8);
  PathView path = buffer.view();
  const std::vector<float> esdf = plus_minus_one(o);
  const AstarResult r = stage.plan(GridView<const float>{esdf.data(), o.shape}, 0.1, {0, 0, 0},
                                   {1, 1, 0}, AstarBudget{}, path);
  EXPECT_EQ(r.status, AstarStatus::kNoPath);

  // One blocked side cell is enough to forbid the diagonal: the path goes around (length 2).
  o.free = {1, 0, 1, 1};
  const std::vector<float> esdf2 = plus_minus_one(o);
  path = buffer.view();
  const AstarResult r2 = stage.plan(GridView<const float>{esdf2.data(), o.shape}, 0.1, {0, 0, 0},
                                    {1, 1, 0}, AstarBudget{}, path);
  ASSERT_EQ(r2.status, AstarStatus::kFound);
  EXPECT_DOUBLE_EQ(r2.length, 2.0);

  // 3D: one blocked voxel of the 2x2x2 box forbids the sqrt(3) move.
  Oracle c;
  c.shape = GridShape{2, 2, 2};
  c.free.assign(8, 1);
  c.free[c.shape.index({1, 0, 1})] = 0;
  AstarStage stage3 = make_stage(exact_config(c.shape));
  const std::vector<float> esdf3 = plus_minus_one(c);
  path = buffer.view();
  const AstarResult r3 = stage3.plan(GridView<const float>{esdf3.data(), c.shape}, 0.1, {0, 0, 0},
                                     {1, 1, 1}, AstarBudget{}, path);
  ASSERT_EQ(r3.status, AstarStatus::kFound);
  EXPECT_NEAR(r3.length, c.dijkstra({0, 0, 0})[c.shape.index({1, 1, 1})], 1e-12);
  EXPECT_GT(r3.length, kRoot3 + 0.1);
}

// ---- statuses ----------------------------------------------------------------------------

class AstarStatusTest : public ::testing::Test {
 protected:
  // 20x20 open room with a wall at x = 10 (y 0..18), so paths from the left to the right go
  // around its end at y = 19.
  void SetUp() override {
    o.shape = GridShape{20, 20, 1};
    o.free.assign(o.shape.voxels(), 1);
    for (int y = 0; y < 19; ++y) o.free[o.shape.index({10, y, 0})] = 0;
    esdf = plus_minus_one(o);
  }
  GridView<const float> view() const { return {esdf.data(), o.shape}; }
  Oracle o;
  std::vector<float> esdf;
  PathBuffer buffer{1000};
};

TEST_F(AstarStatusTest, StartBlockedOrOutside) {
  AstarStage stage = make_stage(exact_config(o.shape));
  PathView path = buffer.view();
  EXPECT_EQ(stage.plan(view(), 0.1, {10, 5, 0}, {2, 2, 0}, {}, path).status,
            AstarStatus::kStartBlocked);
  EXPECT_EQ(path.count, 0u);
  EXPECT_EQ(stage.plan(view(), 0.1, {-1, 5, 0}, {2, 2, 0}, {}, path).status,
            AstarStatus::kStartBlocked);
  EXPECT_EQ(stage.plan(view(), 0.1, {3, 5, 1}, {2, 2, 0}, {}, path).status,
            AstarStatus::kStartBlocked);
}

TEST_F(AstarStatusTest, GoalOutsideOrBlockedWithoutTraversableVoxelInRadius) {
  AstarConfig c = exact_config(o.shape);
  c.goal_search_radius_m = 0.05;  // half a voxel at 0.1 m: nothing but the goal itself
  AstarStage stage = make_stage(c);
  PathView path = buffer.view();
  EXPECT_EQ(stage.plan(view(), 0.1, {2, 2, 0}, {20, 2, 0}, {}, path).status,
            AstarStatus::kGoalBlocked);
  EXPECT_EQ(stage.plan(view(), 0.1, {2, 2, 0}, {10, 5, 0}, {}, path).status,
            AstarStatus::kGoalBlocked);
  EXPECT_EQ(path.count, 0u);
}

TEST_F(AstarStatusTest, BlockedGoalMovesToNearestTraversableVoxel) {
  // A 5x5 block around (15, 5): the nearest free voxels of (15, 5) are 3 away on the four
  // axes; the deterministic tie-break picks the smallest index, (15, 2).
  for (int y = 3; y <= 7; ++y) {
    for (int x = 13; x <= 17; ++x) o.free[o.shape.index({x, y, 0})] = 0;
  }
  esdf = plus_minus_one(o);
  AstarConfig c = exact_config(o.shape);
  c.goal_search_radius_m = 0.35;  // 3.5 voxels
  AstarStage stage = make_stage(c);
  PathView path = buffer.view();
  const AstarResult r = stage.plan(view(), 0.1, {2, 2, 0}, {15, 5, 0}, {}, path);
  ASSERT_EQ(r.status, AstarStatus::kGoalMoved);
  EXPECT_EQ(r.goal, (Index3{15, 2, 0}));
  EXPECT_NEAR(check_path(o, path, {2, 2, 0}, r.goal), o.dijkstra({2, 2, 0})[o.shape.index(r.goal)],
              1e-9);
  // A huge radius gives the same nearest voxel (and no search over the radius' cube).
  c.goal_search_radius_m = 1.0e9;
  AstarStage huge = make_stage(c);
  path = buffer.view();
  const AstarResult rh = huge.plan(view(), 0.1, {2, 2, 0}, {15, 5, 0}, {}, path);
  EXPECT_EQ(rh.status, AstarStatus::kGoalMoved);
  EXPECT_EQ(rh.goal, (Index3{15, 2, 0}));
  // Radius 2.5 voxels: nothing traversable in reach.
  c.goal_search_radius_m = 0.25;
  AstarStage small = make_stage(c);
  path = buffer.view();
  EXPECT_EQ(small.plan(view(), 0.1, {2, 2, 0}, {15, 5, 0}, {}, path).status,
            AstarStatus::kGoalBlocked);
}

TEST_F(AstarStatusTest, NoPathWhenWalledOff) {
  o.free[o.shape.index({10, 19, 0})] = 0;  // close the gap
  esdf = plus_minus_one(o);
  AstarConfig c = exact_config(o.shape);
  c.goal_pocket_voxels = 0;  // no goal-side flood: the search itself must find out
  AstarStage stage = make_stage(c);
  PathView path = buffer.view();
  const AstarResult r = stage.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, {}, path);
  EXPECT_EQ(r.status, AstarStatus::kNoPath);
  EXPECT_FALSE(r.goal_sealed);
  EXPECT_EQ(path.count, 0u);
  EXPECT_GT(r.expansions, 100u);  // it searched the whole left half
}

// The goal-side flood (issue 15): a goal sealed off in a pocket smaller than
// goal_pocket_voxels is rejected before any expansion; a larger pocket is left to the
// search, which reaches the same verdict; reachable goals are not affected.
TEST_F(AstarStatusTest, SealedGoalRejectedBeforeTheSearch) {
  o.free[o.shape.index({10, 19, 0})] = 0;  // close the gap: the right half is a pocket
  esdf = plus_minus_one(o);
  AstarStage stage = make_stage(exact_config(o.shape));
  PathView path = buffer.view();
  const AstarResult r = stage.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, {}, path);
  EXPECT_EQ(r.status, AstarStatus::kNoPath);
  EXPECT_TRUE(r.goal_sealed);
  EXPECT_EQ(r.expansions, 0u);
  EXPECT_EQ(path.count, 0u);

  AstarConfig small = exact_config(o.shape);
  small.goal_pocket_voxels = 10;  // the pocket is larger than this: undecided, so search
  AstarStage searching = make_stage(small);
  const AstarResult s = searching.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, {}, path);
  EXPECT_EQ(s.status, AstarStatus::kNoPath);
  EXPECT_FALSE(s.goal_sealed);
  EXPECT_GT(s.expansions, 100u);

  // Repeated queries on one stage: the flood's marks never leak into the next search.
  o.free[o.shape.index({10, 19, 0})] = 1;  // reopen the gap
  esdf = plus_minus_one(o);
  for (int i = 0; i < 3; ++i) {
    const AstarResult f = stage.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, {}, path);
    EXPECT_EQ(f.status, AstarStatus::kFound);
    EXPECT_FALSE(f.goal_sealed);
    EXPECT_NEAR(check_path(o, path, {2, 2, 0}, {18, 2, 0}), f.length, 1e-12);
  }
}

TEST_F(AstarStatusTest, PartialUnderATinyExpansionBudget) {
  AstarStage stage = make_stage(exact_config(o.shape));
  PathView path = buffer.view();
  AstarBudget budget;
  budget.max_expansions = 5;
  const AstarResult r = stage.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, budget, path);
  ASSERT_EQ(r.status, AstarStatus::kPartial);
  EXPECT_LE(r.expansions, 5u);
  ASSERT_GE(path.count, 2u);  // it moved towards the goal
  const Index3 end = path.voxels[path.count - 1];
  EXPECT_NEAR(check_path(o, path, {2, 2, 0}, end), r.length, 1e-12);
  // The partial end is closer (octile) to the goal than the start.
  EXPECT_LT(std::abs(18 - end.x), 16);

  // The config's budget applies when the call gives none.
  AstarConfig c = exact_config(o.shape);
  c.max_expansions = 3;
  AstarStage limited = make_stage(c);
  path = buffer.view();
  EXPECT_EQ(limited.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, {}, path).status,
            AstarStatus::kPartial);
}

int64_t g_fake_now = 0;
int64_t fake_clock() noexcept { return g_fake_now += 1000; }

TEST_F(AstarStatusTest, PartialWhenTheDeadlinePasses) {
  AstarStage stage = make_stage(exact_config(o.shape));
  PathView path = buffer.view();
  AstarBudget budget;
  g_fake_now = 0;
  budget.now_ns = fake_clock;
  budget.deadline_ns = 2500;  // the clock passes it after a few checks
  const AstarResult r = stage.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, budget, path);
  EXPECT_EQ(r.status, AstarStatus::kPartial);
  EXPECT_GE(path.count, 1u);
  EXPECT_EQ(path.voxels[0], (Index3{2, 2, 0}));
  // A deadline without a clock is bad input, not a silent "no deadline".
  AstarBudget no_clock;
  no_clock.deadline_ns = 5;
  EXPECT_EQ(stage.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, no_clock, path).status,
            AstarStatus::kBadInput);
}

TEST_F(AstarStatusTest, PathTooLongForTheBuffer) {
  AstarStage stage = make_stage(exact_config(o.shape));
  PathBuffer tiny(3);
  PathView path = tiny.view();
  const AstarResult r = stage.plan(view(), 0.1, {2, 2, 0}, {18, 2, 0}, {}, path);
  EXPECT_EQ(r.status, AstarStatus::kPathTooLong);
  EXPECT_EQ(path.count, 0u);
  EXPECT_GT(r.length, 3.0);
}

TEST_F(AstarStatusTest, StartEqualsGoal) {
  AstarStage stage = make_stage(exact_config(o.shape));
  PathView path = buffer.view();
  const AstarResult r = stage.plan(view(), 0.1, {4, 4, 0}, {4, 4, 0}, {}, path);
  EXPECT_EQ(r.status, AstarStatus::kFound);
  EXPECT_EQ(path.count, 1u);
  EXPECT_EQ(r.length, 0.0);
}

TEST_F(AstarStatusTest, BadInput) {
  AstarStage stage = make_stage(exact_config(o.shape));
  PathView path = buffer.view();
  EXPECT_EQ(stage.plan(view(), 0.0, {2, 2, 0}, {4, 4, 0}, {}, path).status, AstarStatus::kBadInput);
  EXPECT_EQ(stage.plan(view(), std::nan(""), {2, 2, 0}, {4, 4, 0}, {}, path).status,
            AstarStatus::kBadInput);
  EXPECT_EQ(stage.plan(GridView<const float>{nullptr, o.shape}, 0.1, {2, 2, 0}, {4, 4, 0}, {}, path)
                .status,
            AstarStatus::kBadInput);
  std::vector<float> big(21 * 20, 1.0f);
  EXPECT_EQ(stage.plan(GridView<const float>{big.data(), {21, 20, 1}}, 0.1, {2, 2, 0}, {4, 4, 0}, {},
                       path)
                .status,
            AstarStatus::kBadInput);
  // A shape whose voxel count wraps around in 64 bits must not pass as "small".
  EXPECT_EQ(stage.plan(GridView<const float>{big.data(), {1 << 30, 1 << 30, 1 << 4}}, 0.1,
                       {2, 2, 0}, {4, 4, 0}, {}, path)
                .status,
            AstarStatus::kBadInput);
  PathView null_path{nullptr, 10, 0};
  EXPECT_EQ(stage.plan(view(), 0.1, {2, 2, 0}, {4, 4, 0}, {}, null_path).status,
            AstarStatus::kBadInput);
}

TEST(AstarConfigTest, CreateRejectsBadValuesNamingTheField) {
  auto error_of = [](AstarConfig c) {
    Expected<AstarStage> s = AstarStage::create(c);
    return s.has_value() ? std::string() : s.error().message;
  };
  AstarConfig c;
  c.epsilon = -1.0;
  EXPECT_NE(error_of(c).find("epsilon"), std::string::npos);
  c = AstarConfig{};
  c.obstacle_weight = std::nan("");
  EXPECT_NE(error_of(c).find("obstacle_weight"), std::string::npos);
  c = AstarConfig{};
  c.clearance_ref_m = 0.0;
  EXPECT_NE(error_of(c).find("clearance_ref_m"), std::string::npos);
  c = AstarConfig{};
  c.robot_radius_m = -0.1;
  EXPECT_NE(error_of(c).find("robot_radius_m"), std::string::npos);
  c = AstarConfig{};
  c.goal_search_radius_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(c).find("goal_search_radius_m"), std::string::npos);
  c = AstarConfig{};
  c.max_shape = GridShape{0, 5, 5};
  EXPECT_NE(error_of(c).find("max_shape"), std::string::npos);
  c.max_shape = GridShape{1 << 30, 1 << 30, 1 << 4};  // 2^64 voxels: wraps to 0 in size_t
  EXPECT_NE(error_of(c).find("uint32"), std::string::npos);
  EXPECT_EQ(error_of(AstarConfig{}), "");
}

// ---- robot radius and the ESDF cost ------------------------------------------------------

double mean_clearance(const PathView& path, const std::vector<float>& esdf, GridShape shape) {
  double sum = 0.0;
  for (uint32_t i = 0; i < path.count; ++i) sum += static_cast<double>(esdf[shape.index(path.voxels[i])]);
  return sum / path.count;
}

// With the ESDF cost the plan's cost is the least over all legal paths: Dijkstra with the
// paper's penalty as the cost of entering a voxel, f_dist(d) = w * max(0, (ref - d) / ref)^2.
TEST(AstarEsdfCost, CostIsTheWeightedDijkstraMinimum) {
  std::mt19937 rng(2718);
  const double res = 0.1, weight = 3.0, ref = 0.3;
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const bool three_d = trial % 3 == 2;
    const GridShape shape = three_d ? GridShape{10, 10, 8} : GridShape{24, 20, 1};
    const Oracle o = random_grid(rng, shape, three_d ? 0.2 : 0.3);
    const std::vector<float> esdf = brute_esdf(o, res);
    const std::vector<double> enter = enter_costs(esdf, weight, ref);
    AstarConfig c = exact_config(shape);
    c.obstacle_weight = weight;
    c.clearance_ref_m = ref;
    AstarStage stage = make_stage(c);
    PathBuffer buffer(static_cast<uint32_t>(shape.voxels()));
    for (int k = 0; k < 4; ++k) {
      const Index3 s = random_free(rng, o);
      const Index3 t = random_free(rng, o);
      if (s.x < 0 || t.x < 0) continue;
      const double expected = o.dijkstra(s, &enter)[shape.index(t)];
      if (std::isinf(expected)) continue;
      PathView path = buffer.view();
      const AstarResult r =
          stage.plan(GridView<const float>{esdf.data(), shape}, res, s, t, AstarBudget{}, path);
      SCOPED_TRACE(::testing::Message() << "trial " << trial << " query " << k);
      ASSERT_EQ(r.status, AstarStatus::kFound);
      EXPECT_NEAR(r.cost, expected, 1e-9);
      double walked = 0.0;  // the path's own cost, from the oracle's step and penalty
      for (uint32_t i = 1; i < path.count; ++i) {
        const Index3 a = path.voxels[i - 1], b = path.voxels[i];
        const int moved = (a.x != b.x) + (a.y != b.y) + (a.z != b.z);
        walked += (moved == 1 ? 1.0 : moved == 2 ? kRoot2 : kRoot3) + enter[shape.index(b)];
      }
      EXPECT_NEAR(walked, expected, 1e-9);
      check_path(o, path, s, t);
      ++compared;
    }
  }
  EXPECT_GE(compared, 100);
}

// ---- the plane heuristic (stages/astar.cpp) ----------------------------------------------

// A relaxation, so the same shortest lengths on any 3D grid, also those no 2.5D map gives.
TEST(AstarPlaneHeuristic, ShortestPathsOnRandom3dGrids) {
  compare_random(3, 200, 4, 778u, 0.0, /*plane_heuristic=*/true);
}

// A 2D map extruded over a height band, floor and ceiling occupied: what the mapping stage
// cuts. The weighted costs against the oracle, with and without the plane heuristic, and
// what it saves: the search follows the cheapest plane instead of the band's volume.
Oracle extruded_grid(std::mt19937& rng, GridShape shape, double density) {
  Oracle o;
  o.shape = shape;
  o.free.resize(shape.voxels());
  std::bernoulli_distribution blocked(density);
  const auto nx = static_cast<std::size_t>(shape.nx);
  std::vector<char> column(nx * static_cast<std::size_t>(shape.ny));
  for (auto& c : column) c = blocked(rng) ? 0 : 1;
  for (std::size_t i = 0; i < o.free.size(); ++i) {
    const Index3 p = shape.unindex(i);
    const bool band = p.z > 0 && p.z < shape.nz - 1;
    o.free[i] = band ? column[static_cast<std::size_t>(p.y) * nx + static_cast<std::size_t>(p.x)] : 0;
  }
  return o;
}

void compare_weighted(bool extruded, uint32_t seed) {
  std::mt19937 rng(seed);
  const double res = 0.1, weight = 10.0, ref = 0.4;
  const GridShape shape{18, 16, 9};
  uint64_t expansions_octile = 0, expansions_plane = 0;
  int compared = 0, unreachable = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Oracle o = extruded ? extruded_grid(rng, shape, 0.25) : random_grid(rng, shape, 0.2);
    const std::vector<float> esdf = brute_esdf(o, res);
    const std::vector<double> enter = enter_costs(esdf, weight, ref);
    AstarConfig c = exact_config(shape);
    c.obstacle_weight = weight;
    c.clearance_ref_m = ref;
    c.goal_pocket_voxels = 0;  // unreachable goals must be told by the plane, not the flood
    AstarStage octile_stage = make_stage(c);
    c.plane_heuristic = true;
    AstarStage plane_stage = make_stage(c);
    PathBuffer buffer(static_cast<uint32_t>(shape.voxels()));
    for (int k = 0; k < 6; ++k) {
      const Index3 s = random_free(rng, o);
      const Index3 t = random_free(rng, o);
      if (s.x < 0 || t.x < 0) continue;
      const double expected = o.dijkstra(s, &enter)[shape.index(t)];
      SCOPED_TRACE(::testing::Message() << "trial " << trial << " query " << k);
      PathView path = buffer.view();
      const AstarResult a = octile_stage.plan({esdf.data(), shape}, res, s, t, {}, path);
      PathView plane_path = buffer.view();
      const AstarResult b = plane_stage.plan({esdf.data(), shape}, res, s, t, {}, plane_path);
      if (std::isinf(expected)) {
        EXPECT_EQ(a.status, AstarStatus::kNoPath);
        EXPECT_EQ(b.status, AstarStatus::kNoPath);
        // On an extruded frame the plane tells every unreachable goal before the search.
        if (extruded) {
          EXPECT_TRUE(b.goal_sealed);
          EXPECT_EQ(b.expansions, 0u);
        }
        ++unreachable;
        continue;
      }
      ASSERT_EQ(b.status, AstarStatus::kFound);
      EXPECT_NEAR(a.cost, expected, 1e-9);
      EXPECT_NEAR(b.cost, expected, 1e-9);
      check_path(o, plane_path, s, t);
      EXPECT_GT(b.plane_cells, 0u);
      expansions_octile += a.expansions;
      expansions_plane += b.expansions;
      ++compared;
    }
  }
  EXPECT_GE(compared, 60);
  if (extruded) {
    EXPECT_GT(unreachable, 0);
    // Measured on these small frames: 15.7x fewer expansions (4.7x on the random 3D
    // grids, which no 2.5D map gives); the test asks for 4x.
    EXPECT_LT(4 * expansions_plane, expansions_octile);
  }
}

TEST(AstarPlaneHeuristic, WeightedCostIsTheDijkstraMinimumOnExtrudedFrames) { compare_weighted(true, 31u); }
TEST(AstarPlaneHeuristic, WeightedCostIsTheDijkstraMinimumOnAny3dGrid) { compare_weighted(false, 32u); }

// 2D grids and stages without the option keep the octile heuristic (plane_cells 0).
TEST(AstarPlaneHeuristic, OffIn2dAndByDefault) {
  const GridShape flat{20, 20, 1};
  AstarConfig c = exact_config(flat);
  c.plane_heuristic = true;
  AstarStage stage = make_stage(c);
  const std::vector<float> esdf(flat.voxels(), 1.0f);
  PathBuffer buffer(static_cast<uint32_t>(flat.voxels()));
  PathView path = buffer.view();
  const AstarResult r = stage.plan({esdf.data(), flat}, 0.1, {1, 1, 0}, {15, 9, 0}, {}, path);
  EXPECT_EQ(r.status, AstarStatus::kFound);
  EXPECT_EQ(r.plane_cells, 0u);
  EXPECT_FALSE(AstarConfig{}.plane_heuristic);
}

TEST(AstarEsdfCost, KeepsTheRadiusAndDoesNotLowerTheMeanClearance) {
  std::mt19937 rng(4242);
  const double res = 0.1;
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const bool three_d = trial % 2 == 1;
    const GridShape shape = three_d ? GridShape{16, 16, 8} : GridShape{36, 36, 1};
    // Sparse boxes of obstacles in an open room.
    Oracle o;
    o.shape = shape;
    o.free.assign(shape.voxels(), 1);
    std::uniform_int_distribution<int> px(0, shape.nx - 1), py(0, shape.ny - 1),
        pz(0, shape.nz - 1), size(1, 4);
    for (int b = 0; b < (three_d ? 10 : 14); ++b) {
      const int x0 = px(rng), y0 = py(rng), z0 = pz(rng), sx = size(rng), sy = size(rng),
                sz = three_d ? size(rng) : 1;
      for (int z = z0; z < std::min(shape.nz, z0 + sz); ++z) {
        for (int y = y0; y < std::min(shape.ny, y0 + sy); ++y) {
          for (int x = x0; x < std::min(shape.nx, x0 + sx); ++x) o.free[shape.index({x, y, z})] = 0;
        }
      }
    }
    const std::vector<float> esdf = brute_esdf(o, res);
    const double radius = 0.15;
    Oracle safe = o;  // the oracle's view of "traversable" with the robot radius
    for (std::size_t i = 0; i < esdf.size(); ++i) safe.free[i] = static_cast<double>(esdf[i]) > radius;
    const Index3 s = random_free(rng, safe);
    const Index3 t = random_free(rng, safe);
    if (s.x < 0 || t.x < 0 || std::isinf(safe.dijkstra(s)[shape.index(t)])) continue;

    AstarConfig c = exact_config(shape);
    c.robot_radius_m = radius;
    AstarStage shortest = make_stage(c);
    c.obstacle_weight = 5.0;
    c.clearance_ref_m = 2.0;  // above every clearance in these rooms: the penalty always acts
    AstarStage careful = make_stage(c);
    PathBuffer b1(static_cast<uint32_t>(shape.voxels())), b2(static_cast<uint32_t>(shape.voxels()));
    PathView p1 = b1.view(), p2 = b2.view();
    const GridView<const float> view{esdf.data(), shape};
    const AstarResult r1 = shortest.plan(view, res, s, t, {}, p1);
    const AstarResult r2 = careful.plan(view, res, s, t, {}, p2);
    ASSERT_EQ(r1.status, AstarStatus::kFound);
    ASSERT_EQ(r2.status, AstarStatus::kFound);
    // Radius-only A* is still exactly shortest on the radius-shrunk free space.
    EXPECT_NEAR(r1.length, safe.dijkstra(s)[shape.index(t)], 1e-9);
    EXPECT_GE(r2.length, r1.length - 1e-9);
    EXPECT_GE(r2.cost, r2.length - 1e-9);  // f_dist only adds
    check_path(safe, p2, s, t);
    for (uint32_t i = 0; i < p2.count; ++i) {
      EXPECT_GT(static_cast<double>(esdf[shape.index(p2.voxels[i])]), radius);
    }
    EXPECT_GE(mean_clearance(p2, esdf, shape), mean_clearance(p1, esdf, shape) - 1e-6)
        << "trial " << trial;
    // Guaranteed by optimality: L2 + W P2 <= L1 + W P1 and L2 >= L1, so P2 <= P1.
    auto penalty_sum = [&](const PathView& p) {
      double sum = 0.0;
      for (uint32_t i = 1; i < p.count; ++i) {
        const double d = static_cast<double>(esdf[shape.index(p.voxels[i])]);
        const double u = std::max(0.0, (c.clearance_ref_m - d) / c.clearance_ref_m);
        sum += u * u;
      }
      return sum;
    };
    EXPECT_LE(penalty_sum(p2), penalty_sum(p1) + 1e-9);
    EXPECT_NEAR(r2.cost, r2.length + c.obstacle_weight * penalty_sum(p2), 1e-6);
    ++compared;
  }
  EXPECT_GE(compared, 20);
}

// ---- Pohl's dynamic weighting -------------------------------------------------------------

TEST(AstarEpsilon, StillFindsValidPathsNoShorterThanOptimal) {
  std::mt19937 rng(99);
  for (int dims : {2, 3}) {
    const GridShape max_shape = dims == 2 ? GridShape{40, 40, 1} : GridShape{14, 14, 14};
    AstarConfig c = exact_config(max_shape);
    c.epsilon = 2.0;
    AstarStage weighted = make_stage(c);
    PathBuffer buffer(static_cast<uint32_t>(max_shape.voxels()));
    int found = 0;
    uint64_t weighted_expansions = 0, exact_expansions = 0;
    AstarStage exact = make_stage(exact_config(max_shape));
    for (int g = 0; g < 60; ++g) {
      const Oracle o = random_grid(rng, max_shape, 0.2);
      const std::vector<float> esdf = plus_minus_one(o);
      const Index3 s = random_free(rng, o);
      const Index3 t = random_free(rng, o);
      const double best = o.dijkstra(s)[max_shape.index(t)];
      PathView path = buffer.view();
      const AstarResult r = weighted.plan({esdf.data(), max_shape}, 0.1, s, t, {}, path);
      if (std::isinf(best)) {
        EXPECT_EQ(r.status, AstarStatus::kNoPath);
        continue;
      }
      ASSERT_EQ(r.status, AstarStatus::kFound);
      EXPECT_GE(r.length, best - 1e-9);
      EXPECT_LE(r.length, (1.0 + c.epsilon) * best + 1e-9);  // weighted A* bound
      EXPECT_NEAR(check_path(o, path, s, t), r.length, 1e-9);
      PathView p2 = buffer.view();
      weighted_expansions += r.expansions;
      exact_expansions += exact.plan({esdf.data(), max_shape}, 0.1, s, t, {}, p2).expansions;
      ++found;
    }
    EXPECT_GT(found, 30);
    EXPECT_LE(weighted_expansions, exact_expansions);  // the point of the weighting
  }
}

// ---- ties ---------------------------------------------------------------------------------

// On an empty grid every voxel of the octile "diamond" between start and goal has the same f;
// ties go to the larger g (the smaller h), so the search runs straight down one optimal path
// and expands its voxels only, instead of most of the diamond.
TEST(AstarTies, EqualFGoesToTheLargerGSoAnOpenGridExpandsOnlyThePath) {
  for (const GridShape shape : {GridShape{60, 60, 1}, GridShape{24, 24, 24}}) {
    AstarStage stage = make_stage(exact_config(shape));
    const std::vector<float> esdf(shape.voxels(), 1.0f);
    PathBuffer buffer(static_cast<uint32_t>(shape.voxels()));
    const Index3 s{1, 2, 0};
    const Index3 t = shape.nz == 1 ? Index3{55, 40, 0} : Index3{20, 13, 22};
    PathView path = buffer.view();
    const AstarResult r = stage.plan({esdf.data(), shape}, 0.1, s, t, {}, path);
    ASSERT_EQ(r.status, AstarStatus::kFound);
    EXPECT_EQ(r.expansions + 1, path.count) << shape.nx << "x" << shape.ny << "x" << shape.nz;
  }
}

// ---- one stage, many queries --------------------------------------------------------------

TEST(AstarReuse, RepeatedQueriesGiveTheSameAnswersAndPlanDoesNotAllocate) {
  std::mt19937 rng(5);
  const GridShape max_shape{30, 30, 6};
  AstarStage stage = make_stage(exact_config(max_shape));
  struct Case {
    GridShape shape;
    std::vector<float> esdf;
    Index3 s, t;
    AstarResult first;
    std::vector<Index3> path;
  };
  std::vector<Case> cases;
  for (int k = 0; k < 40; ++k) {
    // Alternate shapes inside max_shape, so linear indices of one query mean other voxels in
    // the next: only correct stamps keep them apart.
    const GridShape shape = k % 3 == 0 ? GridShape{30, 30, 1} : k % 3 == 1 ? GridShape{30, 30, 6}
                                                                           : GridShape{17, 23, 4};
    const Oracle o = random_grid(rng, shape, 0.25);
    cases.push_back(Case{shape, plus_minus_one(o), random_free(rng, o), random_free(rng, o), {}, {}});
  }
  PathBuffer buffer(static_cast<uint32_t>(max_shape.voxels()));
  for (Case& c : cases) {
    PathView path = buffer.view();
    c.first = stage.plan({c.esdf.data(), c.shape}, 0.1, c.s, c.t, {}, path);
    c.path.assign(path.voxels, path.voxels + path.count);
  }
  long allocations = 0;
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      Case& c = cases[(i * 7 + static_cast<std::size_t>(round)) % cases.size()];  // other order
      PathView path = buffer.view();
      const long before = heap_allocations_here();
      const AstarResult r = stage.plan({c.esdf.data(), c.shape}, 0.1, c.s, c.t, {}, path);
      allocations += heap_allocations_here() - before;
      EXPECT_EQ(r.status, c.first.status);
      EXPECT_EQ(r.length, c.first.length);
      EXPECT_EQ(r.expansions, c.first.expansions);
      EXPECT_EQ(path.count, c.path.size());
      EXPECT_TRUE(std::equal(c.path.begin(), c.path.end(), path.voxels));
    }
  }
  EXPECT_EQ(allocations, 0) << "plan() allocated";
}

}  // namespace
}  // namespace adit
