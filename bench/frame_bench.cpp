// The whole frame, single thread: the default world's local map through threshold, signed
// EDT, end-point selection and A* (runtime/plan_frame.h), at 0.1 m (50^3) and 0.05 m
// (100^3). The frame source's own work (cut, scan) is outside the timing.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "runtime/frame_slot.h"
#include "runtime/pipeline_config.h"
#include "runtime/plan_frame.h"
#include "stages/astar.h"
#include "stages/endpoint.h"
#include "stages/esdt.h"
#include "stages/threshold.h"
#include "tools/sim/scripted_source.h"

namespace adit {
namespace {

void BM_Frame(benchmark::State& state) {
  PipelineConfig config;
  config.resolution_m = state.range(0) == 50 ? 0.1 : 0.05;
  config.esdt.max_shape = config.max_shape();
  config.astar.max_shape = config.max_shape();
  sim::ScriptedSourceConfig sc;
  sc.resolution_m = config.resolution_m;
  auto source = sim::ScriptedSource::create(sc);
  auto threshold = ThresholdStage::create(config.threshold);
  auto esdt = EsdtStage::create(config.esdt);
  auto endpoint = EndpointStage::create(config.endpoint);
  auto astar = AstarStage::create(config.astar);
  if (!source || !threshold || !esdt || !endpoint || !astar) {
    state.SkipWithError("set-up failed");
    return;
  }
  FrameSlot slot(config.max_shape(), config.path_capacity());
  uint64_t frame = 0;
  uint64_t planned = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const double t = static_cast<double>(frame++ % 600) * 0.1;  // one minute of the route
    slot.set_shape(source->frame_shape());
    source->next(t, slot.occupancy.view(), slot.frame, slot.scan, slot.pose);
    state.ResumeTiming();
    threshold->step(slot.occupancy.view(), slot.occupied.view());
    esdt->step(slot.occupied.view(), slot.frame.resolution_m, slot.esdf_m.view());
    slot.endpoint = endpoint->step(slot.scan, slot.pose, 0.1);
    slot.astar = plan_frame(*astar, slot, AstarBudget{});
    planned += slot.astar.status == AstarStatus::kFound || slot.astar.status == AstarStatus::kGoalMoved;
    benchmark::DoNotOptimize(slot.path.count);
  }
  state.counters["planned_fraction"] =
      static_cast<double>(planned) / static_cast<double>(frame == 0 ? 1 : frame);
}

BENCHMARK(BM_Frame)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adit
