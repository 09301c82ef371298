// The signed EDT's vector kernel (EsdtKernel::kVector: SIMD x rows, bounded column sweeps,
// envelope fallback) against its reference kernel (EsdtKernel::kReference: scalar run lengths
// and the exact envelope on every column, the transform as it was before issue 15), bit for
// bit: every frame kind at 50^3 and 100^3, random grids of many shapes (both sweep widths,
// blocks wider than 128 columns, axes longer than the sweep's reach) and densities, sparse
// grids whose answers lie beyond the sweep's reach (the fallback), and the split form on two
// workers. The brute-force and scipy tests (esdt_test, esdt_kinds_test, esdt_scipy_test) hold
// both to the definition; this one proves the fast path changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "stages/esdt.h"
#include "stages/esdt_sweep.h"
#include "tools/sim/frame_kinds.h"

namespace adit {
namespace {

EsdtStage make_stage(GridShape max_shape, EsdtKernel kernel, uint32_t workers = 1) {
  EsdtConfig config;
  config.max_shape = max_shape;
  config.kernel = kernel;
  config.workers = workers;
  auto created = EsdtStage::create(config);
  EXPECT_TRUE(created) << created.error().message;
  return std::move(*created);
}

std::vector<float> run(EsdtStage& stage, const std::vector<uint8_t>& occ, GridShape shape,
                       float res) {
  std::vector<float> out(occ.size(), std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(stage.step({occ.data(), shape}, res, {out.data(), shape}), EsdtStatus::kOk);
  return out;
}

// Index of the first voxel whose bits differ, or -1.
int64_t first_difference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) return static_cast<int64_t>(i);
  }
  return -1;
}

std::string shape_text(GridShape s) {
  return std::to_string(s.nx) + "x" + std::to_string(s.ny) + "x" + std::to_string(s.nz);
}

TEST(EsdtKernels, VectorMatchesReferenceOnEveryFrameKind) {
  const GridShape max{100, 100, 100};
  EsdtStage vec = make_stage(max, EsdtKernel::kVector);
  EsdtStage ref = make_stage(max, EsdtKernel::kReference);
  for (int n : {50, 100}) {
    for (uint64_t seed : {1u, 2u}) {
      for (int k = 0; k < sim::kFrameKindCount; ++k) {
        const sim::FrameKind kind = sim::all_frame_kinds()[k];
        const std::vector<uint8_t> occ = sim::make_kind_frame(kind, n, seed);
        const GridShape shape{n, n, n};
        const float res = static_cast<float>(sim::kFrameKindSideM / n);
        const std::vector<float> want = run(ref, occ, shape, res);
        const std::vector<float> got = run(vec, occ, shape, res);
        const int64_t i = first_difference(got, want);
        ASSERT_EQ(i, -1) << sim::frame_kind_name(kind) << " n " << n << " seed " << seed
                         << " voxel " << i << ": vector " << got[static_cast<std::size_t>(i)]
                         << ", reference " << want[static_cast<std::size_t>(i)] << " ("
                         << esdt_detail::sweep_isa() << ")";
      }
    }
  }
}

// A random grid: i.i.d. voxels at `density`, or (blobs) balls of random radius around
// i.i.d. centres, or (sparse) a handful of occupied voxels in free space or of free voxels
// in rock, so that some answers are farther than the sweep's reach.
std::vector<uint8_t> random_grid(std::mt19937& rng, GridShape s, int style) {
  const std::size_t n = static_cast<std::size_t>(s.voxels());
  std::vector<uint8_t> occ(n, 0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (style == 0) {
    const double density = unit(rng);
    for (uint8_t& v : occ) v = unit(rng) < density ? 1 : 0;
  } else if (style == 1) {
    const double density = 0.002 + 0.05 * unit(rng);
    const int r = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int z = 0; z < s.nz; ++z) {
      for (int y = 0; y < s.ny; ++y) {
        for (int x = 0; x < s.nx; ++x) {
          if (unit(rng) >= density) continue;
          for (int dz = -r; dz <= r; ++dz) {
            for (int dy = -r; dy <= r; ++dy) {
              for (int dx = -r; dx <= r; ++dx) {
                const int X = x + dx, Y = y + dy, Z = z + dz;
                if (dx * dx + dy * dy + dz * dz > r * r || X < 0 || Y < 0 || Z < 0 ||
                    X >= s.nx || Y >= s.ny || Z >= s.nz) {
                  continue;
                }
                occ[s.index({X, Y, Z})] = 1;
              }
            }
          }
        }
      }
    }
  } else {
    const uint8_t background = style == 2 ? 0 : 1;
    std::fill(occ.begin(), occ.end(), background);
    const int count = std::uniform_int_distribution<int>(1, 6)(rng);
    std::uniform_int_distribution<std::size_t> where(0, n - 1);
    for (int i = 0; i < count; ++i) occ[where(rng)] = static_cast<uint8_t>(1 - background);
  }
  return occ;
}

TEST(EsdtKernels, VectorMatchesReferenceOnRandomGrids) {
  std::mt19937 rng(1515);
  // Narrow (16-bit) sweeps up to 115^3, wide ones beyond; x blocks wider than 128 columns;
  // axes longer than the sweep's reach (64) and than the narrow sweep's length limit (200).
  const GridShape fixed[] = {{130, 9, 7},  {17, 230, 5}, {5, 6, 300},    {117, 117, 117},
                             {115, 115, 115}, {200, 3, 70}, {1, 1, 257}, {257, 1, 1},
                             {1, 257, 1},  {64, 64, 1},  {129, 1, 130}, {33, 80, 90}};
  const GridShape max{257, 257, 300};
  EsdtStage vec = make_stage(max, EsdtKernel::kVector);
  EsdtStage ref = make_stage(max, EsdtKernel::kReference);
  int cases = 0;
  auto check = [&](GridShape s, int style) {
    const std::vector<uint8_t> occ = random_grid(rng, s, style);
    const float res = 0.05f;
    const std::vector<float> want = run(ref, occ, s, res);
    const std::vector<float> got = run(vec, occ, s, res);
    const int64_t i = first_difference(got, want);
    ++cases;
    ASSERT_EQ(i, -1) << "shape " << shape_text(s) << " style " << style << " voxel " << i;
  };
  for (const GridShape& s : fixed) {
    for (int style = 0; style < 4; ++style) {
      check(s, style);
      if (HasFatalFailure()) return;
    }
  }
  std::uniform_int_distribution<int> axis(1, 48);
  for (int t = 0; t < 300; ++t) {
    const GridShape s{axis(rng), axis(rng), axis(rng)};
    check(s, t % 4);
    if (HasFatalFailure()) return;
  }
  EXPECT_EQ(cases, 12 * 4 + 300);
}

TEST(EsdtKernels, SplitFormOnTwoWorkersMatchesReference) {
  std::mt19937 rng(16);
  const GridShape max{100, 100, 100};
  EsdtStage vec = make_stage(max, EsdtKernel::kVector, 2);
  EsdtStage ref = make_stage(max, EsdtKernel::kReference);
  for (int k = 0; k < sim::kFrameKindCount; ++k) {
    const sim::FrameKind kind = sim::all_frame_kinds()[k];
    const int n = 100;
    const std::vector<uint8_t> occ = sim::make_kind_frame(kind, n, 3);
    const GridShape shape{n, n, n};
    const float res = static_cast<float>(sim::kFrameKindSideM / n);
    const std::vector<float> want = run(ref, occ, shape, res);
    std::vector<float> got(occ.size(), std::numeric_limits<float>::quiet_NaN());
    ASSERT_EQ(vec.prepare({occ.data(), shape}, res, {got.data(), shape}), EsdtStatus::kOk);
    // Chunks in a shuffled order, alternating workers, as two threads might claim them.
    uint32_t worker = 0;
    for (int phase = 0; phase < EsdtStage::kPhases; ++phase) {
      std::vector<int> order(static_cast<std::size_t>(vec.chunks(phase)));
      for (std::size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
      std::shuffle(order.begin(), order.end(), rng);
      for (int c : order) {
        vec.run_chunk(phase, c, worker);
        worker = 1 - worker;
      }
    }
    const int64_t i = first_difference(got, want);
    ASSERT_EQ(i, -1) << sim::frame_kind_name(kind) << " voxel " << i;
  }
}

TEST(EsdtKernels, CreateRejectsAnUnknownKernel) {
  EsdtConfig config;
  config.kernel = static_cast<EsdtKernel>(7);
  auto created = EsdtStage::create(config);
  ASSERT_FALSE(created);
  EXPECT_NE(created.error().message.find("kernel"), std::string::npos) << created.error().message;
}

}  // namespace
}  // namespace adit
