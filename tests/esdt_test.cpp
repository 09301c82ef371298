// Signed EDT against a brute-force oracle that shares no code with the stage: for every
// voxel, the nearest voxel centre of the other class by exhaustive search.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "stages/esdt.h"

namespace adit {
namespace {

// Brute force: O(voxels^2). Distances in metres, signed as the stage documents.
std::vector<float> brute_force(const std::vector<uint8_t>& occ, GridShape sh, double res) {
  std::vector<float> out(occ.size());
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < occ.size(); ++i) {
    const Index3 p = sh.unindex(i);
    const bool occupied = occ[i] != 0;
    long best = -1;
    for (std::size_t j = 0; j < occ.size(); ++j) {
      if ((occ[j] != 0) == occupied) continue;
      const Index3 q = sh.unindex(j);
      const long dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
      const long d2 = dx * dx + dy * dy + dz * dz;
      if (best < 0 || d2 < best) best = d2;
    }
    const float d = best < 0 ? inf : static_cast<float>(std::sqrt(static_cast<double>(best)) * res);
    out[i] = occupied ? -d : d;
  }
  return out;
}

struct Case {
  GridShape shape;
  std::vector<uint8_t> occ;
  double res = 0.1;
};

// Runs the stage on one case and compares every voxel with the oracle.
void expect_matches(EsdtStage& stage, const Case& c, const std::string& what) {
  std::vector<float> got(c.occ.size(), 12345.0f);
  const EsdtStatus st = stage.step(GridView<const uint8_t>{c.occ.data(), c.shape}, c.res,
                                   GridView<float>{got.data(), c.shape});
  ASSERT_EQ(st, EsdtStatus::kOk) << what;
  const std::vector<float> want = brute_force(c.occ, c.shape, c.res);
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (std::isinf(want[i])) {
      ASSERT_EQ(got[i], want[i]) << what << " voxel " << i;
    } else {
      ASSERT_NEAR(got[i], want[i], 1e-5f * std::fabs(want[i]))
          << what << " voxel " << i << " shape " << c.shape.nx << "x" << c.shape.ny << "x"
          << c.shape.nz;
    }
  }
}

EsdtStage make_stage(GridShape max_shape) {
  EsdtConfig config;
  config.max_shape = max_shape;
  auto stage = EsdtStage::create(config);
  EXPECT_TRUE(stage.has_value());
  return std::move(stage).value();
}

Case random_case(std::mt19937& rng, GridShape sh, double density) {
  Case c;
  c.shape = sh;
  c.occ.resize(sh.voxels());
  std::bernoulli_distribution occupied(density);
  std::uniform_int_distribution<int> value(1, 255);  // any non-zero value is occupied
  for (auto& v : c.occ) v = occupied(rng) ? static_cast<uint8_t>(value(rng)) : 0;
  std::uniform_real_distribution<double> res(0.01, 2.0);
  c.res = res(rng);
  return c;
}

TEST(Esdt, RandomGrids2D) {
  std::mt19937 rng(12345);
  EsdtStage stage = make_stage({24, 24, 1});
  std::uniform_int_distribution<int> axis(1, 24);
  std::uniform_real_distribution<double> density(0.0, 1.0);
  int cases = 0;
  for (int t = 0; t < 300; ++t) {
    const GridShape sh{axis(rng), axis(rng), 1};
    // Mix of sparse, dense and uniform densities.
    const double d = t % 3 == 0 ? 0.02 : (t % 3 == 1 ? 0.95 : density(rng));
    expect_matches(stage, random_case(rng, sh, d), "2D case " + std::to_string(t));
    ++cases;
  }
  EXPECT_EQ(cases, 300);
}

TEST(Esdt, RandomGrids3D) {
  std::mt19937 rng(777);
  EsdtStage stage = make_stage({12, 12, 12});
  std::uniform_int_distribution<int> axis(1, 12);
  std::uniform_real_distribution<double> density(0.0, 1.0);
  for (int t = 0; t < 300; ++t) {
    const GridShape sh{axis(rng), axis(rng), axis(rng)};
    const double d = t % 3 == 0 ? 0.03 : (t % 3 == 1 ? 0.9 : density(rng));
    expect_matches(stage, random_case(rng, sh, d), "3D case " + std::to_string(t));
  }
}

TEST(Esdt, AnisotropicShapes) {
  std::mt19937 rng(99);
  EsdtStage stage = make_stage({40, 40, 40});
  const GridShape shapes[] = {{1, 1, 1},  {1, 40, 1}, {40, 1, 1},  {1, 1, 40}, {7, 3, 11},
                              {11, 7, 3}, {3, 11, 7}, {40, 2, 1},  {2, 40, 1}, {1, 2, 40},
                              {40, 1, 3}, {1, 17, 5}, {33, 1, 1},  {5, 5, 40}, {40, 3, 2}};
  int t = 0;
  for (const GridShape& sh : shapes) {
    for (double d : {0.05, 0.3, 0.5, 0.8, 0.97}) {
      expect_matches(stage, random_case(rng, sh, d), "anisotropic case " + std::to_string(t++));
    }
  }
}

// Long thin grids: long envelopes and long runs along each axis in turn.
TEST(Esdt, LongAxes) {
  std::mt19937 rng(2024);
  EsdtStage stage = make_stage({300, 300, 300});
  const GridShape shapes[] = {{300, 3, 2}, {2, 300, 3}, {3, 2, 300}, {1, 300, 1}, {257, 5, 1}};
  int t = 0;
  for (const GridShape& sh : shapes) {
    for (double d : {0.01, 0.2, 0.9}) {
      expect_matches(stage, random_case(rng, sh, d), "long-axis case " + std::to_string(t++));
    }
  }
}

// Structured frames like the real ones: solid rock with a tunnel, a side branch and rough
// walls, at a few sizes; and a frame that is half clutter, half open space, so the window
// shortcut and the envelope (and the switching between them) both run within one pass.
TEST(Esdt, TunnelAndMixedFrames) {
  std::mt19937 rng(31);
  EsdtStage stage = make_stage({20, 20, 20});
  std::bernoulli_distribution rough(0.15);
  for (int n : {9, 14, 20}) {
    Case c;
    c.shape = {n, n, n};
    c.occ.assign(c.shape.voxels(), 1);
    for (std::size_t i = 0; i < c.occ.size(); ++i) {
      const Index3 p = c.shape.unindex(i);
      const bool in_height = p.z > n / 4 && p.z < 3 * n / 4;
      const bool tunnel = p.y > n / 3 && p.y < 2 * n / 3;
      const bool branch = p.x > n / 2 && p.x < 3 * n / 4 && p.y >= n / 3;
      if (in_height && (tunnel || branch) && !rough(rng)) c.occ[i] = 0;
    }
    c.res = 0.1;
    expect_matches(stage, c, "tunnel " + std::to_string(n));
  }
  for (int n : {12, 20}) {
    Case c = random_case(rng, {n, n, n}, 0.3);
    for (std::size_t i = 0; i < c.occ.size(); ++i) {
      if (c.shape.unindex(i).x >= n / 2) c.occ[i] = 0;  // open half
    }
    expect_matches(stage, c, "half clutter " + std::to_string(n));
    for (std::size_t i = 0; i < c.occ.size(); ++i) {
      if (c.shape.unindex(i).y % 7 == 3) c.occ[i] = 1;  // walls across both halves
    }
    expect_matches(stage, c, "half clutter with walls " + std::to_string(n));
  }
}

// A grid that is smaller than the stage's max_shape, after a larger one: nothing of the
// previous frame may leak into the next.
TEST(Esdt, SmallerFrameAfterLargerOne) {
  std::mt19937 rng(5);
  EsdtStage stage = make_stage({20, 20, 20});
  expect_matches(stage, random_case(rng, {20, 20, 20}, 0.2), "large");
  expect_matches(stage, random_case(rng, {5, 9, 4}, 0.4), "small");
  expect_matches(stage, random_case(rng, {20, 20, 1}, 0.1), "2D");
}

// The split form (prepare + run_chunk, as the executor's ForkJoin runs it): chunks of one
// phase in any order and on any worker give step()'s result bit for bit, and the brute
// force's. Chunks here run in reverse order, alternating between the two workers.
void run_split(EsdtStage& stage, const Case& c, std::vector<float>& out) {
  out.assign(c.occ.size(), 12345.0f);
  ASSERT_EQ(stage.prepare(GridView<const uint8_t>{c.occ.data(), c.shape}, c.res,
                          GridView<float>{out.data(), c.shape}),
            EsdtStatus::kOk);
  uint32_t worker = 0;
  for (int phase = 0; phase < EsdtStage::kPhases; ++phase) {
    for (int k = stage.chunks(phase) - 1; k >= 0; --k) {
      stage.run_chunk(phase, k, worker);
      worker = 1 - worker;
    }
  }
}

TEST(Esdt, SplitFormMatchesStepAndBruteForce) {
  std::mt19937 rng(77);
  EsdtConfig config;
  config.max_shape = {23, 21, 19};
  config.workers = 2;
  auto created = EsdtStage::create(config);
  ASSERT_TRUE(created) << created.error().message;
  EsdtStage& stage = *created;
  const GridShape shapes[] = {{23, 21, 19}, {7, 13, 9}, {23, 21, 1}, {1, 21, 19}, {23, 1, 19},
                              {5, 1, 1}, {1, 1, 19}};
  for (const GridShape& sh : shapes) {
    for (double density : {0.05, 0.3, 0.8}) {
      const Case c = random_case(rng, sh, density);
      std::vector<float> split;
      run_split(stage, c, split);
      std::vector<float> whole(c.occ.size());
      ASSERT_EQ(stage.step(GridView<const uint8_t>{c.occ.data(), c.shape}, c.res,
                           GridView<float>{whole.data(), c.shape}),
                EsdtStatus::kOk);
      const std::vector<float> want = brute_force(c.occ, c.shape, c.res);
      for (std::size_t i = 0; i < want.size(); ++i) {
        ASSERT_EQ(std::memcmp(&split[i], &whole[i], sizeof(float)), 0)
            << "voxel " << i << " shape " << sh.nx << "x" << sh.ny << "x" << sh.nz;
        if (std::isinf(want[i])) {
          ASSERT_EQ(split[i], want[i]) << "voxel " << i;
        } else {
          ASSERT_NEAR(split[i], want[i], 1e-5f * std::fabs(want[i])) << "voxel " << i;
        }
      }
    }
  }
}

TEST(Esdt, SplitFormRejectsBadInputWithNoChunks) {
  EsdtStage stage = make_stage({8, 8, 8});
  std::vector<uint8_t> occ(8 * 8 * 8, 0);
  std::vector<float> out(occ.size());
  EXPECT_EQ(stage.prepare({occ.data(), {8, 8, 8}}, 0.0, {out.data(), {8, 8, 8}}),
            EsdtStatus::kBadResolution);
  EXPECT_EQ(stage.chunks(0), 0);
  EXPECT_EQ(stage.chunks(1), 0);
  EXPECT_EQ(stage.prepare({occ.data(), {9, 8, 8}}, 0.1, {out.data(), {9, 8, 8}}),
            EsdtStatus::kShapeTooLarge);
  EXPECT_EQ(stage.chunks(0), 0);
  stage.run_chunk(0, 0, 0);  // no chunk: does nothing
  EXPECT_EQ(stage.prepare({occ.data(), {8, 8, 8}}, 0.1, {out.data(), {8, 8, 8}}), EsdtStatus::kOk);
  EXPECT_GT(stage.chunks(0), 0);
  EXPECT_GT(stage.chunks(1), 0);
}

TEST(Esdt, CreateRejectsBadWorkerCount) {
  for (uint32_t w : {0u, 9u, 1000u}) {
    EsdtConfig config;
    config.workers = w;
    auto stage = EsdtStage::create(config);
    ASSERT_FALSE(stage) << w;
    EXPECT_NE(stage.error().message.find("workers = " + std::to_string(w)), std::string::npos)
        << stage.error().message;
  }
}

TEST(Esdt, EmptyGridIsPlusInfinity) {
  EsdtStage stage = make_stage({10, 10, 10});
  for (GridShape sh : {GridShape{10, 10, 10}, GridShape{7, 3, 1}, GridShape{1, 1, 1}}) {
    std::vector<uint8_t> occ(sh.voxels(), 0);
    std::vector<float> out(sh.voxels(), 0.0f);
    ASSERT_EQ(stage.step({occ.data(), sh}, 0.1, {out.data(), sh}), EsdtStatus::kOk);
    for (float v : out) ASSERT_EQ(v, std::numeric_limits<float>::infinity());
  }
}

TEST(Esdt, FullGridIsMinusInfinity) {
  EsdtStage stage = make_stage({10, 10, 10});
  for (GridShape sh : {GridShape{10, 10, 10}, GridShape{7, 3, 1}, GridShape{1, 1, 1}}) {
    std::vector<uint8_t> occ(sh.voxels(), 1);
    std::vector<float> out(sh.voxels(), 0.0f);
    ASSERT_EQ(stage.step({occ.data(), sh}, 0.1, {out.data(), sh}), EsdtStatus::kOk);
    for (float v : out) ASSERT_EQ(v, -std::numeric_limits<float>::infinity());
  }
}

TEST(Esdt, SingleOccupiedVoxel) {
  EsdtStage stage = make_stage({9, 8, 7});
  const GridShape sh{9, 8, 7};
  const Index3 centre{2, 5, 3};
  std::vector<uint8_t> occ(sh.voxels(), 0);
  occ[sh.index(centre)] = 100;
  std::vector<float> out(sh.voxels(), 0.0f);
  ASSERT_EQ(stage.step({occ.data(), sh}, 0.25, {out.data(), sh}), EsdtStatus::kOk);
  for (std::size_t i = 0; i < sh.voxels(); ++i) {
    const Index3 p = sh.unindex(i);
    const double dx = p.x - centre.x, dy = p.y - centre.y, dz = p.z - centre.z;
    const double want = p == centre ? -0.25 : 0.25 * std::sqrt(dx * dx + dy * dy + dz * dz);
    ASSERT_NEAR(out[i], want, 1e-5 * std::fabs(want)) << i;
  }
  Case c{sh, occ, 0.25};
  expect_matches(stage, c, "single occupied");
}

TEST(Esdt, SingleFreeVoxel) {
  EsdtStage stage = make_stage({9, 8, 7});
  const GridShape sh{9, 8, 7};
  const Index3 centre{8, 0, 6};
  std::vector<uint8_t> occ(sh.voxels(), 1);
  occ[sh.index(centre)] = 0;
  std::vector<float> out(sh.voxels(), 0.0f);
  ASSERT_EQ(stage.step({occ.data(), sh}, 0.5, {out.data(), sh}), EsdtStatus::kOk);
  for (std::size_t i = 0; i < sh.voxels(); ++i) {
    const Index3 p = sh.unindex(i);
    const double dx = p.x - centre.x, dy = p.y - centre.y, dz = p.z - centre.z;
    const double want = p == centre ? 0.5 : -0.5 * std::sqrt(dx * dx + dy * dy + dz * dz);
    ASSERT_NEAR(out[i], want, 1e-5 * std::fabs(want)) << i;
  }
}

// A long 1D row where the answer is far from both ends: checks large distances exactly.
TEST(Esdt, LongRowsAndColumns) {
  EsdtStage stage = make_stage({200, 200, 200});
  for (GridShape sh : {GridShape{200, 1, 1}, GridShape{1, 200, 1}, GridShape{1, 1, 200}}) {
    std::vector<uint8_t> occ(200, 0);
    occ.at(3) = 1;
    occ.at(150) = 1;
    std::vector<float> out(sh.voxels(), 0.0f);
    ASSERT_EQ(stage.step({occ.data(), sh}, 1.0, {out.data(), sh}), EsdtStatus::kOk);
    for (std::size_t i = 0; i < sh.voxels(); ++i) {
      const long a = std::labs(static_cast<long>(i) - 3), b = std::labs(static_cast<long>(i) - 150);
      const float want = (i == 3 || i == 150) ? -1.0f : static_cast<float>(std::min(a, b));
      ASSERT_EQ(out[i], want) << i;
    }
  }
}

TEST(Esdt, RejectsShapeLargerThanMax) {
  EsdtStage stage = make_stage({8, 8, 8});
  for (GridShape sh : {GridShape{9, 8, 8}, GridShape{8, 9, 8}, GridShape{8, 8, 9},
                       GridShape{64, 1, 1}}) {
    std::vector<uint8_t> occ(sh.voxels(), 0);
    std::vector<float> out(sh.voxels(), 0.0f);
    EXPECT_EQ(stage.step({occ.data(), sh}, 0.1, {out.data(), sh}), EsdtStatus::kShapeTooLarge);
  }
}

TEST(Esdt, RejectsEmptyShape) {
  EsdtStage stage = make_stage({8, 8, 8});
  uint8_t occ = 0;
  float out = 0.0f;
  for (GridShape sh : {GridShape{0, 8, 1}, GridShape{8, 0, 1}, GridShape{8, 8, 0},
                       GridShape{-1, 2, 1}}) {
    EXPECT_NE(stage.step({&occ, sh}, 0.1, {&out, sh}), EsdtStatus::kOk);
  }
}

TEST(Esdt, RejectsShapeMismatch) {
  EsdtStage stage = make_stage({8, 8, 8});
  std::vector<uint8_t> occ(64, 0);
  std::vector<float> out(64, 0.0f);
  EXPECT_EQ(stage.step({occ.data(), {8, 8, 1}}, 0.1, {out.data(), {4, 16, 1}}),
            EsdtStatus::kShapeMismatch);
  EXPECT_EQ(stage.step({occ.data(), {4, 4, 4}}, 0.1, {out.data(), {4, 4, 2}}),
            EsdtStatus::kShapeMismatch);
}

TEST(Esdt, RejectsBadResolution) {
  EsdtStage stage = make_stage({8, 8, 8});
  std::vector<uint8_t> occ(64, 0);
  std::vector<float> out(64, 7.0f);
  const GridShape sh{8, 8, 1};
  for (double r : {0.0, -0.1, -0.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(stage.step({occ.data(), sh}, r, {out.data(), sh}), EsdtStatus::kBadResolution) << r;
  }
}

TEST(Esdt, CreateRejectsBadMaxShape) {
  for (GridShape sh : {GridShape{0, 5, 5}, GridShape{5, 0, 5}, GridShape{5, 5, 0},
                       GridShape{-3, 5, 5}, GridShape{0, 0, 0}}) {
    EsdtConfig config;
    config.max_shape = sh;
    auto stage = EsdtStage::create(config);
    ASSERT_FALSE(stage.has_value());
    EXPECT_NE(stage.error().message.find("max_shape"), std::string::npos)
        << stage.error().message;
  }
  EsdtConfig huge;
  huge.max_shape = {100000, 100000, 100000};
  auto stage = EsdtStage::create(huge);
  ASSERT_FALSE(stage.has_value());
  EXPECT_NE(stage.error().message.find("too large"), std::string::npos) << stage.error().message;
}

TEST(Esdt, StageIsMovable) {
  EsdtStage a = make_stage({6, 6, 6});
  EsdtStage b = std::move(a);
  std::mt19937 rng(1);
  expect_matches(b, random_case(rng, {6, 6, 6}, 0.3), "moved");
  EXPECT_EQ(b.config().max_shape, (GridShape{6, 6, 6}));
}

}  // namespace
}  // namespace adit
