// Simulator costs on the default `adit run` world (small mine, seed 1), positions cycling
// along the scripted route: the local frame cut (runs in the release thread every 100 ms),
// the 1440-beam scan, and the scan-only mapper (integrate + frame cut from the map).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <vector>

#include "memory/grid.h"
#include "stages/mapping.h"
#include "stages/occupancy_map.h"
#include "tools/sim/closed_loop_sim.h"
#include "tools/sim/frame_cutter.h"
#include "tools/sim/mine_world.h"
#include "tools/sim/route_follower.h"
#include "tools/sim/scanner.h"

namespace {

using namespace adit;
using namespace adit::sim;

const MineWorld& bench_world() {
  static const MineWorld m = [] {
    auto w = build_mine_world(MineWorldConfig{});
    if (!w) {
      std::fprintf(stderr, "sim_bench: %s\n", w.error().message.c_str());
      std::abort();
    }
    return std::move(*w);
  }();
  return m;
}

// 256 poses spread along the route.
std::vector<Pose> route_poses() {
  const MineWorld& m = bench_world();
  auto r = RouteFollower::create(m.route_m);
  std::vector<Pose> poses;
  for (int i = 0; i < 256; ++i) poses.push_back(r->sample(r->duration_s() * i / 256.0));
  return poses;
}

void BM_FrameCut(benchmark::State& state) {
  const MineWorld& m = bench_world();
  const auto n = static_cast<double>(state.range(0));
  auto cutter = FrameCutter::create({5.0 / n, 5.0});
  Grid<uint8_t> grid(cutter->shape());
  VoxelFrame frame;
  const std::vector<Pose> poses = route_poses();
  std::size_t i = 0;
  for (auto _ : state) {
    cutter->cut(m.world, poses[i++ % poses.size()].position_m, grid.view(), frame);
    benchmark::DoNotOptimize(grid.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(grid.size()));
}
BENCHMARK(BM_FrameCut)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_Scan(benchmark::State& state) {
  const MineWorld& m = bench_world();
  auto scanner = Scanner::create({});
  LaserScan scan;
  const std::vector<Pose> poses = route_poses();
  std::size_t i = 0;
  for (auto _ : state) {
    scanner->scan(m.world, poses[i++ % poses.size()], scan);
    benchmark::DoNotOptimize(scan.ranges_m.data());
  }
}
BENCHMARK(BM_Scan)->Unit(benchmark::kMicrosecond);

// The pipeline's map (0.05 m cells, the default pool) on the world's lattice.
OccupancyMapConfig map_for(const World& w, double frame_res) {
  OccupancyMapConfig c;
  c.origin_m = w.origin_m();
  c.frame_resolution_m = frame_res;
  return c;
}

void BM_MapIntegrate(benchmark::State& state) {
  const MineWorld& m = bench_world();
  auto mapper = OccupancyMap::create(map_for(m.world, 0.1));
  auto scanner = Scanner::create({});
  const std::vector<Pose> poses = route_poses();
  std::vector<LaserScan> scans(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) scanner->scan(m.world, poses[k], scans[k]);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % poses.size();
    benchmark::DoNotOptimize(mapper->integrate(scans[k], poses[k]));
  }
}
BENCHMARK(BM_MapIntegrate)->Unit(benchmark::kMicrosecond);

void BM_MapFrameCut(benchmark::State& state) {
  const MineWorld& m = bench_world();
  const auto n = static_cast<double>(state.range(0));
  auto mapper = OccupancyMap::create(map_for(m.world, 5.0 / n));
  auto scanner = Scanner::create({});
  const std::vector<Pose> poses = route_poses();
  LaserScan scan;
  for (const Pose& p : poses) {
    scanner->scan(m.world, p, scan);
    mapper->integrate(scan, p);
  }
  Grid<uint8_t> grid(mapper->frame_shape());
  VoxelFrame frame;
  std::size_t i = 0;
  for (auto _ : state) {
    mapper->cut(poses[i++ % poses.size()].position_m, grid.view(), frame);
    benchmark::DoNotOptimize(grid.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MapFrameCut)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

// One closed-loop sensing tick on the small mine while flying the route: the vehicle's
// scan (the simulator), then the pipeline's mapping stage (integrate + frame cut).
void BM_ClosedLoopSense(benchmark::State& state) {
  ClosedLoopConfig c;
  auto sim = ClosedLoopSim::create(c);
  std::vector<Eigen::Vector3d> path = bench_world().route_m;
  for (auto& p : path) p.z() = sim->flight_height_m();
  OccupancyMapConfig mc = map_for(sim->world(), 5.0 / static_cast<double>(state.range(0)));
  mc.band_floor_m = sim->band_floor_m();
  mc.band_ceiling_m = sim->band_ceiling_m();
  auto map = MappingStage::create(mc);
  Grid<uint8_t> grid(map->frame_shape());
  VoxelFrame frame;
  LaserScan scan;
  Pose pose;
  for (auto _ : state) {
    state.PauseTiming();
    if (sim->vehicle().path_size() == 0 ||
        (sim->vehicle().state().position_m - path.back()).norm() < 0.5) {
      sim = ClosedLoopSim::create(c);
      sim->set_path(path.data(), static_cast<uint32_t>(path.size()));
    }
    for (int k = 0; k < 10; ++k) sim->step(0.01);
    state.ResumeTiming();
    sim->sense(scan, pose);
    benchmark::DoNotOptimize(map->step(scan, pose, grid.view(), frame));
    benchmark::DoNotOptimize(grid.data());
  }
}
BENCHMARK(BM_ClosedLoopSense)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
