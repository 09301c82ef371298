// Signed EDT step() on tunnel-like local frames (BM_Esdt/N, N^3 voxels over a 5 m cube), on
// random 30%-occupied grids (BM_EsdtRandom/N), and on the frames `adit run --scripted`
// feeds the pipeline (BM_EsdtScripted/N: 64 frames along the small mine's route, thresholded,
// cycled; each iteration a different frame, as in the ring), alone and shared with a
// helper thread (BM_EsdtScriptedSplit/N, real time); and on every frame kind of
// tools/sim/frame_kinds.h (BM_EsdtKind/KIND/N, issue 15: the worst kind bounds the stage).
// tools/scripts/esdt_vs_scipy.py builds the same tunnel frame; keep the two in step.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "memory/grid.h"
#include "runtime/esdt_chunks.h"
#include "runtime/fork_join.h"
#include "stages/esdt.h"
#include "stages/threshold.h"
#include "tools/sim/frame_kinds.h"
#include "tools/sim/scripted_source.h"

namespace {

constexpr double kFrameSizeM = 5.0;

// A 5 m cube around a vehicle in a horizontal tunnel along x (2.4 m wide, 2 m high, centre
// line 0.2 m to the vehicle's left) with a 2 m wide side branch leaving to +y at x 0.4-2.4 m.
// Rock everywhere else, so most voxels are occupied, as in the mine world's frames.
// Voxel centres never fall on a wall at 0.1 m or 0.05 m, so this matches the script exactly.
std::vector<uint8_t> tunnel_frame(int n) {
  return adit::sim::cube_frame(n, kFrameSizeM, [](double x, double y, double z) {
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

void run(benchmark::State& state, const std::vector<uint8_t>& occ, int n,
         adit::EsdtKernel kernel = adit::EsdtKernel::kVector) {
  const adit::GridShape shape{n, n, n};
  adit::EsdtConfig config;
  config.max_shape = shape;
  config.kernel = kernel;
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

// The scripted source's frames (the mine's ground truth cut around the centreline),
// thresholded as the pipeline does. Input and output move with the frame, so the caches
// hold what they would between two releases (nothing of the next frame's input).
struct ScriptedFrames {
  static constexpr int kFrames = 64;
  adit::GridShape shape{};
  double resolution_m = 0.1;
  std::vector<uint8_t> occ;
  std::vector<float> esdf;
  adit::GridView<const uint8_t> in(std::size_t f) const {
    return {occ.data() + shape.voxels() * f, shape};
  }
  adit::GridView<float> out(std::size_t f) { return {esdf.data() + shape.voxels() * f, shape}; }
};

bool scripted_frames(int n, ScriptedFrames& frames) {
  adit::sim::ScriptedSourceConfig sc;
  sc.resolution_m = kFrameSizeM / n;
  auto source = adit::sim::ScriptedSource::create(sc);
  auto threshold = adit::ThresholdStage::create(adit::ThresholdConfig{});
  if (!source || !threshold || source->frame_shape() != adit::GridShape{n, n, n}) return false;
  frames.shape = source->frame_shape();
  frames.resolution_m = sc.resolution_m;
  const std::size_t voxels = frames.shape.voxels();
  frames.occ.resize(voxels * ScriptedFrames::kFrames);
  frames.esdf.resize(voxels * ScriptedFrames::kFrames);
  std::vector<uint8_t> occupancy(voxels);
  adit::VoxelFrame frame;
  adit::LaserScan scan;
  adit::Pose pose;
  for (int f = 0; f < ScriptedFrames::kFrames; ++f) {
    const double t = source->duration_s() * (f + 0.5) / ScriptedFrames::kFrames;
    source->next(t, {occupancy.data(), frames.shape}, frame, scan, pose);
    threshold->step({occupancy.data(), frames.shape},
                    {frames.occ.data() + voxels * static_cast<std::size_t>(f), frames.shape});
  }
  return true;
}

void BM_EsdtScripted(benchmark::State& state) {
  ScriptedFrames frames;
  if (!scripted_frames(static_cast<int>(state.range(0)), frames)) {
    state.SkipWithError("scripted source set-up failed");
    return;
  }
  adit::EsdtConfig config;
  config.max_shape = frames.shape;
  auto stage = adit::EsdtStage::create(config);
  if (!stage) {
    state.SkipWithError(stage.error().message.c_str());
    return;
  }
  std::size_t f = 0;
  for (auto _ : state) {
    const auto status = stage->step(frames.in(f), frames.resolution_m, frames.out(f));
    benchmark::DoNotOptimize(status);
    benchmark::ClobberMemory();
    f = (f + 1) % ScriptedFrames::kFrames;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.shape.voxels()));
}

// The same frames shared with a helper thread as the executor does (runtime/esdt_chunks.h).
// Unpinned and normal priority here, so on a busy machine the helper may take few chunks:
// helper_share says which fraction it took.
void BM_EsdtScriptedSplit(benchmark::State& state) {
  ScriptedFrames frames;
  if (!scripted_frames(static_cast<int>(state.range(0)), frames)) {
    state.SkipWithError("scripted source set-up failed");
    return;
  }
  adit::EsdtConfig config;
  config.max_shape = frames.shape;
  config.workers = adit::ForkJoin::kParticipants;
  auto stage = adit::EsdtStage::create(config);
  adit::ForkJoin fork_join;
  if (!stage || !fork_join.start({"esdt-bench-help", -1, adit::rt::SchedPolicy::kOther, 0})) {
    state.SkipWithError("set-up failed");
    return;
  }
  adit::EsdtChunks task(*stage);
  std::size_t f = 0;
  uint64_t chunks = 0;
  for (auto _ : state) {
    const auto status = stage->prepare(frames.in(f), frames.resolution_m, frames.out(f));
    fork_join.run(task);
    chunks += static_cast<uint64_t>(stage->chunks(0) + stage->chunks(1));
    benchmark::DoNotOptimize(status);
    benchmark::ClobberMemory();
    f = (f + 1) % ScriptedFrames::kFrames;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.shape.voxels()));
  state.counters["helper_share"] =
      static_cast<double>(fork_join.helper_chunks()) / static_cast<double>(chunks == 0 ? 1 : chunks);
}

// One benchmark per frame kind and size, named BM_EsdtKind/KIND/N; BM_EsdtKindRef/KIND/N is
// the same frame on the reference kernel (EsdtKernel::kReference, the transform before
// issue 15), registered next to it so that one run times both side by side.
void BM_EsdtKind(benchmark::State& state, adit::sim::FrameKind kind, int n) {
  run(state, adit::sim::make_kind_frame(kind, n), n);
}
void BM_EsdtKindRef(benchmark::State& state, adit::sim::FrameKind kind, int n) {
  run(state, adit::sim::make_kind_frame(kind, n), n, adit::EsdtKernel::kReference);
}

const bool kKindsRegistered = [] {
  for (int n : {50, 100}) {
    for (int k = 0; k < adit::sim::kFrameKindCount; ++k) {
      const adit::sim::FrameKind kind = adit::sim::all_frame_kinds()[k];
      const std::string name =
          std::string("BM_EsdtKind/") + adit::sim::frame_kind_name(kind) + "/" + std::to_string(n);
      benchmark::RegisterBenchmark(name.c_str(), BM_EsdtKind, kind, n)
          ->Unit(benchmark::kMicrosecond);
      const std::string ref_name = std::string("BM_EsdtKindRef/") +
                                   adit::sim::frame_kind_name(kind) + "/" + std::to_string(n);
      benchmark::RegisterBenchmark(ref_name.c_str(), BM_EsdtKindRef, kind, n)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK(BM_EsdtScripted)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EsdtScriptedSplit)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Esdt)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EsdtRandom)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
