// Signed EDT step() on tunnel-like local frames (BM_Esdt/N, N^3 voxels over a 5 m cube) and
// on random 30%-occupied grids (BM_EsdtRandom/N). tools/scripts/esdt_vs_scipy.py builds
// the same tunnel frame; keep the two in step.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "bench/cube_frame.h"
#include "stages/esdt.h"

namespace {

constexpr double kFrameSizeM = 5.0;

// A 5 m cube around a vehicle in a horizontal tunnel along x (2.4 m wide, 2 m high, centre
// line 0.2 m to the vehicle's left) with a 2 m wide side branch leaving to +y at x 0.4-2.4 m.
// Rock everywhere else, so most voxels are occupied, as in the mine world's frames.
// Voxel centres never fall on a wall at 0.1 m or 0.05 m, so this matches the script exactly.
std::vector<uint8_t> tunnel_frame(int n) {
  return adit::bench::cube_frame(n, kFrameSizeM, [](double x, double y, double z) {
    const bool in_height = z > -0.8 && z < 1.2;
    const bool tunnel = y > -1.0 && y < 1.4;
    const bool branch = x > 0.4 && x < 2.4 && y > 0.2;
    return in_height && (tunnel || branch);
  });
}

std::vector<uint8_t> random_frame(int n, double occupied_fraction) {
  std::mt19937 rng(42);
  std::bernoulli_distribution occupied(occupied_fraction);
  std::vector<uint8_t> occ(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) *
                           static_cast<std::size_t>(n));
  for (auto& v : occ) v = occupied(rng) ? 1 : 0;
  return occ;
}

void run(benchmark::State& state, const std::vector<uint8_t>& occ, int n) {
  const adit::GridShape shape{n, n, n};
  adit::EsdtConfig config;
  config.max_shape = shape;
  auto stage = adit::EsdtStage::create(config);
  if (!stage) {
    state.SkipWithError(stage.error().message.c_str());
    return;
  }
  std::vector<float> esdf(shape.voxels());
  const double res = kFrameSizeM / n;
  for (auto _ : state) {
    const auto status = stage->step({occ.data(), shape}, res, {esdf.data(), shape});
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(esdf.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(shape.voxels()));
  std::size_t occupied = 0;
  for (uint8_t v : occ) occupied += v != 0;
  state.counters["occupied_frac"] =
      static_cast<double>(occupied) / static_cast<double>(occ.size());
}

void BM_Esdt(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  run(state, tunnel_frame(n), n);
}

void BM_EsdtRandom(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  run(state, random_frame(n, 0.3), n);
}

}  // namespace

BENCHMARK(BM_Esdt)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EsdtRandom)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
