// A* plan() on every frame kind of tools/sim/frame_kinds.h (issue 15):
// BM_AstarKind/KIND/N/{octile,plane} plans from the traversable voxel nearest the frame
// centre to the one nearest a point 2.2 m out along +x+y (the corner of the frame, as a far
// end-point projects), with the closed loop's obstacle cost (weight 10, reference clearance
// 1 m), the stage's robot radius (0.175 m, so that the clutter kinds have room), epsilon 0
// and no budget, so that the costliest frames show whole; `octile` with the octile heuristic
// alone, `plane` with the pipeline's plane heuristic (stages/astar.cpp). Counters:
// expansions, plane_cells (columns the plane heuristic settled), ns_per_expansion (the
// whole plan() over the expansions: the figure astar.ns_per_expansion is set from,
// runtime/pipeline_config.h), status (AstarStatus).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "memory/path.h"
#include "stages/astar.h"
#include "stages/esdt.h"
#include "tools/sim/frame_kinds.h"

namespace {

// The traversable voxel nearest `p` by a growing cube search (the frame kinds are small).
bool nearest_traversable(const std::vector<float>& esdf, adit::GridShape s, adit::Index3 p,
                         double radius_m, adit::Index3* out) {
  for (int r = 0; r < s.nx; ++r) {
    for (int dz = -r; dz <= r; ++dz) {
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          const adit::Index3 q{p.x + dx, p.y + dy, p.z + dz};
          if (s.contains(q) && static_cast<double>(esdf[s.index(q)]) > radius_m) {
            *out = q;
            return true;
          }
        }
      }
    }
  }
  return false;
}

void BM_AstarKind(benchmark::State& state, adit::sim::FrameKind kind, int n, bool plane) {
  const adit::GridShape shape{n, n, n};
  const double res = adit::sim::kFrameKindSideM / n;
  const std::vector<uint8_t> occ = adit::sim::make_kind_frame(kind, n);
  std::vector<float> esdf(shape.voxels());
  auto esdt = adit::EsdtStage::create(adit::EsdtConfig{shape});
  if (!esdt || esdt->step({occ.data(), shape}, res, {esdf.data(), shape}) != adit::EsdtStatus::kOk) {
    state.SkipWithError("no ESDF");
    return;
  }
  adit::AstarConfig config;
  config.max_shape = shape;
  config.obstacle_weight = 10.0;
  config.clearance_ref_m = 1.0;
  config.plane_heuristic = plane;
  auto stage = adit::AstarStage::create(config);
  adit::Index3 start{}, goal{};
  const int far = static_cast<int>(n / 2 + 2.2 / res);
  if (!stage || !nearest_traversable(esdf, shape, {n / 2, n / 2, n / 2}, config.robot_radius_m, &start) ||
      !nearest_traversable(esdf, shape, {far, far, n / 2}, config.robot_radius_m, &goal)) {
    state.SkipWithError("no traversable start or goal in this kind");
    return;
  }
  std::vector<adit::Index3> storage(shape.voxels());
  adit::AstarResult r;
  double total_ns = 0.0;
  uint64_t total_expansions = 0;
  for (auto _ : state) {
    adit::PathView path{storage.data(), static_cast<uint32_t>(storage.size()), 0};
    const auto t0 = std::chrono::steady_clock::now();
    r = stage->plan({esdf.data(), shape}, res, start, goal, adit::AstarBudget{}, path);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(r);
    total_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
    total_expansions += r.expansions;
  }
  state.counters["expansions"] = r.expansions;
  state.counters["plane_cells"] = r.plane_cells;
  state.counters["ns_per_expansion"] =
      total_expansions > 0 ? total_ns / static_cast<double>(total_expansions) : 0.0;
  state.counters["status"] = static_cast<double>(r.status);
}

const bool kAstarKindsRegistered = [] {
  for (int n : {50, 100}) {
    for (int k = 0; k < adit::sim::kFrameKindCount; ++k) {
      const adit::sim::FrameKind kind = adit::sim::all_frame_kinds()[k];
      if (kind == adit::sim::FrameKind::kAllOccupied) continue;  // nowhere to start
      for (const bool plane : {false, true}) {
        const std::string name = std::string("BM_AstarKind/") + adit::sim::frame_kind_name(kind) + "/" +
                                 std::to_string(n) + (plane ? "/plane" : "/octile");
        benchmark::RegisterBenchmark(name.c_str(), BM_AstarKind, kind, n, plane)->Unit(benchmark::kMicrosecond);
      }
    }
  }
  return true;
}();

}  // namespace
