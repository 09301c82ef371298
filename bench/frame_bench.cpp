// The whole frame, single thread, through the pipeline's one frame step
// (runtime/frame_step.h: map, threshold, signed EDT, end-point selection, A*) on the
// default world's scripted flight, at 0.1 m (50^3) and 0.05 m (100^3). The simulated
// vehicle's own work (its scan) is outside the timing; the mapping stage is inside.
#include <benchmark/benchmark.h>

#include "runtime/frame_slot.h"
#include "runtime/frame_step.h"
#include "runtime/pipeline_config.h"
#include "runtime/pipeline_stages.h"
#include "tools/sim/scripted_source.h"

namespace adit {
namespace {

void BM_Frame(benchmark::State& state) {
  PipelineConfig config;
  config.resolution_m = state.range(0) == 50 ? 0.1 : 0.05;
  sim::ScriptedSourceConfig sc;
  sc.resolution_m = config.resolution_m;
  auto source = sim::ScriptedSource::create(sc);
  if (!source) {
    state.SkipWithError("world set-up failed");
    return;
  }
  const sim::Band band = source->world().flyable_band();
  config.map.band_floor_m = static_cast<double>(band.floor_m);
  config.map.band_ceiling_m = static_cast<double>(band.ceiling_m);
  config.map.origin_m = source->world().origin_m();
  auto stages = PipelineStages::create(config);
  if (!stages) {
    state.SkipWithError("stage set-up failed");
    return;
  }
  FrameSlot slot(config.max_shape(), config.path_capacity());
  FrameStepState step;
  uint64_t frame = 0;
  uint64_t planned = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const double t = static_cast<double>(frame % 600) * 0.1;  // one minute of the route
    slot.reset(frame, frame, 0, 0);
    slot.sample_stamp_ns = static_cast<int64_t>(frame) * 100000000;
    ++frame;
    source->sample(t, slot.scan, slot.pose);
    state.ResumeTiming();
    run_frame(*stages, slot, step);
    planned += slot.astar.status == AstarStatus::kFound || slot.astar.status == AstarStatus::kGoalMoved;
    benchmark::DoNotOptimize(slot.path.count);
  }
  state.counters["planned_fraction"] =
      static_cast<double>(planned) / static_cast<double>(frame == 0 ? 1 : frame);
}

BENCHMARK(BM_Frame)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adit
