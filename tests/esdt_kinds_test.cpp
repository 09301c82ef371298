// The signed EDT on every synthetic frame kind (tools/sim/frame_kinds.h) against a simple
// separable reference that shares no code with the stage (each 1D pass by exhaustive
// minimum over the whole line), bit for bit; and the column kernel's two builds (baseline
// and, on CPUs that have it, AVX2) against a brute-force 1D minimum on random blocks.
#include <gtest/gtest.h>

#include <cmath>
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

constexpr int64_t kNone = std::numeric_limits<int64_t>::max() / 4;

// Squared distance (voxels^2) from every voxel to the nearest voxel of the other class, by
// three exhaustive 1D passes (exact: the squared Euclidean distance is separable).
std::vector<int64_t> reference_d2(const std::vector<uint8_t>& occ, int n) {
  const std::size_t sn = static_cast<std::size_t>(n);
  auto at = [sn](std::size_t x, std::size_t y, std::size_t z) { return (z * sn + y) * sn + x; };
  std::vector<int64_t> g(occ.size());
  // Pass 1 (x): 0 on a voxel of the other class, as a site.
  for (std::size_t z = 0; z < sn; ++z) {
    for (std::size_t y = 0; y < sn; ++y) {
      for (std::size_t x = 0; x < sn; ++x) {
        const bool c = occ[at(x, y, z)] != 0;
        int64_t best = kNone;
        for (std::size_t q = 0; q < sn; ++q) {
          if ((occ[at(q, y, z)] != 0) == c) continue;
          const int64_t d = static_cast<int64_t>(q) - static_cast<int64_t>(x);
          best = std::min(best, d * d);
        }
        g[at(x, y, z)] = best;
      }
    }
  }
  // Passes 2 and 3 (y, z): sites of the voxel's own class carry g; the other class is 0.
  for (int axis = 1; axis <= 2; ++axis) {
    std::vector<int64_t> next(g.size());
    for (std::size_t a = 0; a < sn; ++a) {
      for (std::size_t b = 0; b < sn; ++b) {
        for (std::size_t u = 0; u < sn; ++u) {
          const std::size_t iu = axis == 1 ? at(a, u, b) : at(a, b, u);
          const bool c = occ[iu] != 0;
          int64_t best = kNone;
          for (std::size_t q = 0; q < sn; ++q) {
            const std::size_t iq = axis == 1 ? at(a, q, b) : at(a, b, q);
            const int64_t site = (occ[iq] != 0) == c ? g[iq] : 0;
            if (site >= kNone) continue;
            const int64_t d = static_cast<int64_t>(q) - static_cast<int64_t>(u);
            best = std::min(best, site + d * d);
          }
          next[iu] = best;
        }
      }
    }
    g.swap(next);
  }
  return g;
}

TEST(EsdtKinds, EveryKindMatchesTheSeparableReferenceBitForBit) {
  EsdtConfig config;
  config.max_shape = {50, 50, 50};
  auto stage = EsdtStage::create(config);
  ASSERT_TRUE(stage) << stage.error().message;
  for (int n : {13, 32, 50}) {
    for (uint64_t seed : {1u, 5u}) {
      for (int k = 0; k < sim::kFrameKindCount; ++k) {
        const sim::FrameKind kind = sim::all_frame_kinds()[k];
        const std::string what = std::string(sim::frame_kind_name(kind)) + " n " + std::to_string(n) +
                                 " seed " + std::to_string(seed);
        const std::vector<uint8_t> occ = sim::make_kind_frame(kind, n, seed);
        const GridShape shape{n, n, n};
        const float res = static_cast<float>(sim::kFrameKindSideM / n);
        std::vector<float> got(occ.size(), std::numeric_limits<float>::quiet_NaN());
        ASSERT_EQ(stage->step({occ.data(), shape}, res, {got.data(), shape}), EsdtStatus::kOk) << what;
        const std::vector<int64_t> d2 = reference_d2(occ, n);
        for (std::size_t i = 0; i < occ.size(); ++i) {
          const float d = d2[i] >= kNone ? std::numeric_limits<float>::infinity()
                                         : std::sqrt(static_cast<float>(d2[i])) * res;
          const float want = occ[i] != 0 ? -d : d;
          ASSERT_EQ(std::memcmp(&got[i], &want, sizeof(float)), 0)
              << what << " voxel " << i << ": got " << got[i] << ", want " << want;
        }
      }
    }
  }
}

// min(b^2, min over q of |in[q]| + (u - q)^2), b the distance to the nearest voxel of the
// other class along the column, signed: the column pass as the header defines it.
int32_t brute_column(const std::vector<int32_t>& in, int32_t len, int32_t stride, int32_t lane,
                     int32_t u) {
  const int32_t hu = in[static_cast<std::size_t>(u * stride + lane)];
  int64_t best = esdt_detail::kSweepInf;
  for (int32_t q = 0; q < len; ++q) {
    const int32_t hq = in[static_cast<std::size_t>(q * stride + lane)];
    const int64_t d = q - u;
    const int64_t site = (hq < 0) != (hu < 0) ? 0 : (hq < 0 ? -int64_t{hq} : hq);
    if (site >= esdt_detail::kSweepInf) continue;
    best = std::min(best, site + d * d);
  }
  const int32_t b = static_cast<int32_t>(best);
  return hu < 0 ? -b : b;
}

using SweepFn = void (*)(const int32_t*, std::size_t, int32_t, int32_t*, int32_t*, int32_t,
                         int32_t, int32_t, uint8_t*) noexcept;

// Both widths: 32-bit lanes, and 16-bit lanes (exact here: every answer < 4000 + 70^2).
class EsdtSweep : public ::testing::TestWithParam<bool> {};

TEST_P(EsdtSweep, BothBuildsMatchBruteForceOnRandomBlocks) {
  const bool narrow = GetParam();
  const SweepFn dispatched = narrow ? esdt_detail::sweep_columns_narrow : esdt_detail::sweep_columns;
  const SweepFn baseline =
      narrow ? esdt_detail::sweep_columns_narrow_baseline : esdt_detail::sweep_columns_baseline;
  const int32_t group = narrow ? 2 * esdt_detail::kSweepLanes : esdt_detail::kSweepLanes;
  std::mt19937 rng(narrow ? 16 : 15);
  int proven = 0, handed_back = 0;
  for (int t = 0; t < 400; ++t) {
    const int32_t len = std::uniform_int_distribution<int32_t>(1, 70)(rng);
    const int32_t pitch = group * std::uniform_int_distribution<int32_t>(1, 4)(rng);
    const int32_t radius = std::uniform_int_distribution<int32_t>(0, 72)(rng);
    const double p_inf = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const double p_occ = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const int32_t max_m = t % 2 == 0 ? 9 : 4000;
    // Rows `stride` apart, of which the sweep reads `pitch` and solves the first `width`:
    // whatever lies past width (any int32 here) must not change the columns.
    const int32_t extra = std::uniform_int_distribution<int32_t>(0, 20)(rng);
    const int32_t stride = pitch + (t % 3 == 0 ? 0 : extra);
    const int32_t some_width = std::uniform_int_distribution<int32_t>(1, pitch)(rng);
    const int32_t width = t % 4 == 0 ? pitch : some_width;
    std::vector<int32_t> in(static_cast<std::size_t>(len * stride));
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (static_cast<int32_t>(k % static_cast<std::size_t>(stride)) >= width) {
        in[k] = static_cast<int32_t>(rng());
        continue;
      }
      const bool occupied = std::bernoulli_distribution(p_occ)(rng);
      const int32_t m = std::bernoulli_distribution(p_inf)(rng)
                            ? esdt_detail::kSweepInf
                            : std::uniform_int_distribution<int32_t>(1, max_m)(rng);
      in[k] = occupied ? -m : m;
    }
    const std::size_t block = static_cast<std::size_t>(len * pitch);
    std::vector<int32_t> out_a(block), out_b(block);
    std::vector<int32_t> mag(esdt_detail::sweep_scratch_int32(len, pitch));
    std::vector<uint8_t> needs_a(static_cast<std::size_t>(pitch)), needs_b(needs_a.size());
    const std::size_t us = static_cast<std::size_t>(stride);
    dispatched(in.data(), us, width, out_a.data(), mag.data(), len, pitch, radius, needs_a.data());
    baseline(in.data(), us, width, out_b.data(), mag.data(), len, pitch, radius, needs_b.data());
    for (int32_t lane = 0; lane < width; ++lane) {
      const std::size_t ul = static_cast<std::size_t>(lane);
      ASSERT_EQ(needs_a[ul], needs_b[ul]) << "case " << t << " lane " << lane;
    }
    for (int32_t lane = 0; lane < width; ++lane) {
      if (needs_a[static_cast<std::size_t>(lane)] != 0) {
        ++handed_back;
        continue;
      }
      ++proven;
      for (int32_t u = 0; u < len; ++u) {
        const std::size_t i = static_cast<std::size_t>(u * pitch + lane);
        ASSERT_EQ(out_a[i], brute_column(in, len, stride, lane, u))
            << "case " << t << " lane " << lane << " voxel " << u << " (" << esdt_detail::sweep_isa() << ")";
        ASSERT_EQ(out_b[i], out_a[i]) << "case " << t << " lane " << lane << " voxel " << u;
      }
    }
    if (radius >= len && !narrow) {
      for (uint8_t f : needs_a) ASSERT_EQ(f, 0) << "case " << t << ": a radius >= len proves every lane";
    }
  }
  EXPECT_GT(proven, 0);
  EXPECT_GT(handed_back, 0);
}

using RowsXFn = void (*)(const uint8_t* const*, int32_t* const*, int32_t, int32_t,
                         int32_t*) noexcept;

// The x pass of up to 8 rows at once, both builds, against the definition: sign (- occupied)
// times the squared distance along the row to the nearest voxel of the other class, or
// kSweepInf when the row has none. Rows need not be adjacent; widths not a multiple of 8.
TEST(EsdtRowsX, BothBuildsMatchTheDefinition) {
  std::mt19937 rng(8);
  for (const RowsXFn fn : {esdt_detail::rows_x, esdt_detail::rows_x_baseline}) {
    for (int t = 0; t < 300; ++t) {
      const int32_t nx = std::uniform_int_distribution<int32_t>(1, 150)(rng);
      const int32_t count =
          std::uniform_int_distribution<int32_t>(1, esdt_detail::kSweepLanes)(rng);
      const double p_occ = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      const std::size_t un = static_cast<std::size_t>(nx);
      std::vector<std::vector<uint8_t>> rows(static_cast<std::size_t>(count),
                                             std::vector<uint8_t>(un));
      std::vector<std::vector<int32_t>> outs(rows.size(), std::vector<int32_t>(un, 12345));
      std::vector<const uint8_t*> in;
      std::vector<int32_t*> out;
      for (std::size_t r = 0; r < rows.size(); ++r) {
        for (uint8_t& v : rows[r]) {
          const bool occupied = std::bernoulli_distribution(p_occ)(rng);
          v = occupied ? static_cast<uint8_t>(1 + rng() % 255) : uint8_t{0};
        }
        in.push_back(rows[r].data());
        out.push_back(outs[r].data());
      }
      std::vector<int32_t> scratch(2 * un * static_cast<std::size_t>(esdt_detail::kSweepLanes));
      fn(in.data(), out.data(), count, nx, scratch.data());
      for (std::size_t r = 0; r < rows.size(); ++r) {
        for (std::size_t x = 0; x < un; ++x) {
          const bool occ = rows[r][x] != 0;
          int64_t best = esdt_detail::kSweepInf;
          for (std::size_t q = 0; q < un; ++q) {
            if ((rows[r][q] != 0) == occ) continue;
            const int64_t d = static_cast<int64_t>(q) - static_cast<int64_t>(x);
            best = std::min(best, d * d);
          }
          const int32_t want = static_cast<int32_t>(occ ? -best : best);
          ASSERT_EQ(outs[r][x], want)
              << "case " << t << " row " << r << " x " << x << " nx " << nx
              << (fn == esdt_detail::rows_x_baseline ? " (baseline)" : "");
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Widths, EsdtSweep, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? std::string("Narrow16") : std::string("Wide32");
                         });

}  // namespace
}  // namespace adit
