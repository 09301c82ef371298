// A* plan() on tunnel-like local frames: a 5 m cube (N^3 voxels, N = 50 at 0.1 m, 100 at
// 0.05 m) around a vehicle in a horizontal tunnel along x, 2.5 m wide and 2 m high, with a
// 2.5 m wide branch to +y whose near wall starts 0.25 m ahead of the vehicle (a junction).
// Rock elsewhere. The ESDF is the real one from EsdtStage. The vehicle sits at the frame
// centre; the end-point is 5 m away to its left (90 degrees), projected onto the frame as the
// pipeline does: it lands in the rock next to the branch and moves to the nearest traversable
// voxel, so the path runs along the tunnel and turns round the corner into the branch.
// BM_AstarPillar/N adds a 1.2 m square pillar between the vehicle and the branch (a detour).
//
// BM_Astar/N: robot radius 0.175 m, obstacle weight 1, clearance reference 1 m, epsilon 0.
// BM_AstarShortest/N: the same with weight 0. BM_AstarPohl/N: weight 1 and epsilon 1.
// Counters: p50_us / p99_us / max_us over every plan() of the run (steady_clock), expansions.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "memory/path.h"
#include "memory/voxel_frame.h"
#include "stages/astar.h"
#include "stages/esdt.h"
#include "stages/goal_projection.h"
#include "tools/sim/frame_kinds.h"

namespace {

constexpr double kSideM = 5.0;

std::vector<uint8_t> astar_tunnel_frame(int n, bool pillar) {
  // Frame coordinates relative to the centre (the vehicle).
  return adit::sim::cube_frame(n, kSideM, [pillar](double x, double y, double z) {
    const bool in_height = z > -1.0 && z < 1.0;
    const bool tunnel = y > -1.25 && y < 1.25;
    const bool branch = x > 0.25 && x < 2.75 && y >= 1.25;
    const bool in_pillar = pillar && x > 0.4 && x < 1.6 && y > -0.2 && y < 1.0;
    return in_height && (tunnel || branch) && !in_pillar;
  });
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void run(benchmark::State& state, double weight, double epsilon, bool pillar) {
  const int n = static_cast<int>(state.range(0));
  const adit::GridShape shape{n, n, n};
  const double res = kSideM / n;
  const std::vector<uint8_t> occ = astar_tunnel_frame(n, pillar);
  std::vector<float> esdf(shape.voxels());
  auto esdt = adit::EsdtStage::create(adit::EsdtConfig{shape});
  if (!esdt ||
      esdt->step({occ.data(), shape}, res, {esdf.data(), shape}) != adit::EsdtStatus::kOk) {
    state.SkipWithError("EsdtStage unavailable: no ESDF for the A* frame");
    return;
  }
  adit::AstarConfig config;
  config.max_shape = shape;
  config.robot_radius_m = 0.175;
  config.obstacle_weight = weight;
  config.clearance_ref_m = 1.0;
  config.epsilon = epsilon;
  auto stage = adit::AstarStage::create(config);
  if (!stage) {
    state.SkipWithError(stage.error().message.c_str());
    return;
  }
  adit::VoxelFrame frame;
  frame.resolution_m = res;
  frame.shape = shape;
  frame.origin_m = Eigen::Vector3d::Constant(-kSideM / 2);
  const Eigen::Vector3d vehicle(0.01, 0.01, 0.01);
  const double a = M_PI / 2;
  const adit::GoalProjection goal =
      adit::project_goal(frame, vehicle, Eigen::Vector2d(5.0 * std::cos(a), 5.0 * std::sin(a)));
  const adit::Index3 start = frame.voxel_of(vehicle);
  std::vector<adit::Index3> storage(shape.voxels());
  std::vector<double> times_us;
  times_us.reserve(1 << 16);
  uint32_t expansions = 0;
  double length_m = 0.0;
  bool moved = false;
  for (auto _ : state) {
    adit::PathView path{storage.data(), static_cast<uint32_t>(storage.size()), 0};
    const auto t0 = std::chrono::steady_clock::now();
    const adit::AstarResult r =
        stage->plan({esdf.data(), shape}, res, start, goal.voxel, adit::AstarBudget{}, path);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(r);
    if (r.status != adit::AstarStatus::kFound && r.status != adit::AstarStatus::kGoalMoved) {
      state.SkipWithError("A* found no path in the tunnel frame");
      return;
    }
    times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    expansions = r.expansions;
    length_m = r.length * res;
    moved = r.status == adit::AstarStatus::kGoalMoved;
  }
  state.counters["p50_us"] = percentile(times_us, 0.5);
  state.counters["p99_us"] = percentile(times_us, 0.99);
  state.counters["max_us"] = percentile(times_us, 1.0);
  state.counters["expansions"] = expansions;
  state.counters["length_m"] = length_m;
  state.counters["goal_moved"] = moved ? 1 : 0;
}

void BM_Astar(benchmark::State& state) { run(state, 1.0, 0.0, false); }
void BM_AstarShortest(benchmark::State& state) { run(state, 0.0, 0.0, false); }
void BM_AstarPohl(benchmark::State& state) { run(state, 1.0, 1.0, false); }
void BM_AstarPillar(benchmark::State& state) { run(state, 1.0, 0.0, true); }

BENCHMARK(BM_Astar)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AstarShortest)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AstarPohl)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AstarPillar)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
