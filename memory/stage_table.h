#pragma once
// The stage table: every stage of adit named once (id, name, thread, default budget,
// config key). The executor, the config binder, the run summary, the trace, fault
// injection, the monitor, `adit profile` and the DDS stage_stats topic all take their
// stages from here, so adding a stage is one row plus its code.
//
// Two numberings:
//   - the pipeline position (0 .. kFrameStageCount-1): the order a frame flows through
//     the ring, and the index of every per-stage array (slot times, histograms, counters);
//   - the StageId: the number on the wire (DDS DeadlineMiss_.stage, trace CSV). The four
//     stages of the first version keep 0 threshold .. 3 A*, 4 is the release, new stages
//     take the next free numbers, so existing subscribers keep working.
// It lives in memory/ (vocabulary) so that platform/dds names stages without runtime/.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace adit {

enum class StageId : uint8_t {
  kThreshold = 0,
  kEsdt = 1,
  kEndpoint = 2,
  kAstar = 3,
  kRelease = 4,  // not a stage: the release thread (dropped frames are blamed on it)
  kMap = 5,
  kExplore = 6,  // off the frame path: the explorer thread, after A*
};

struct StageInfo {
  StageId id;
  const char* name;         // in the summary (latency_ms.NAME), trace, monitor, profile
  const char* thread_name;  // the thread it runs on (at most 15 characters)
  double default_budget_ms; // time it may take before it counts as an overrun
  const char* budget_key;   // config file key of that budget, under [budgets_ms]
};

// The frame's stages in pipeline order. Budgets (ms) from the worst frame measured of each
// stage (issue 15, 18 Dec): real time, idle machine, 600-3000 frames of small, subt,
// office, forest and willow-full at 0.1 m and 0.05 m (`adit run --world W --resolution R
// --frames 600 --summary F`, latency_ms.NAME.max), and fast mode on every world and
// occmaps map at both resolutions (`tools/scripts/stage_costs.py`, CPU ms, max). The margin
// over that worst frame is written beside each:
//   map 10: worst 5.06 ms real time (forest, 0.05 m) with the whole scan before the cut,
//     1.96 ms since its far cells follow the hand-off (25 Dec, the same runs), 5.14 ms CPU
//     for both parts (warehouse): x1.9, kept for sources whose scans come in bursts;
//   threshold 3: worst 0.43 ms real time (scripted, 0.05 m), 1.55 ms CPU (forest): x1.9;
//   esdt 15: worst 7.55 ms real time (small, 0.05 m, the frame shared with the helper
//     thread), 10.1 ms CPU on one thread (willow-full, 0.05 m): x1.5;
//   endpoint 1: worst 0.03 ms real time, 0.04 ms CPU: x25 (1 ms keeps timer noise out);
//   astar 10: worst 2.31 ms real time (subt, 0.05 m), 5.15 ms CPU (willow-full): x1.9. It
//     also sets A*'s expansion cap (runtime/pipeline_config.h): 10 ms / 250 ns = 40 000.
// Their sum, 39 ms, leaves the 100 ms deadline room for the hand-offs and a stalled VM.
inline constexpr std::array<StageInfo, 5> kFrameStages{{
    {StageId::kMap, "map", "adit-map", 10.0, "map_ms"},
    {StageId::kThreshold, "threshold", "adit-threshold", 3.0, "threshold_ms"},
    {StageId::kEsdt, "esdt", "adit-esdt", 15.0, "esdt_ms"},
    {StageId::kEndpoint, "endpoint", "adit-endpoint", 1.0, "endpoint_ms"},
    {StageId::kAstar, "astar", "adit-astar", 10.0, "astar_ms"},
}};
inline constexpr std::size_t kFrameStageCount = kFrameStages.size();

// The explorer: after A*, on its own thread, its decision used by a later frame.
inline constexpr StageInfo kExploreStage{StageId::kExplore, "explore", "adit-explore", 50.0,
                                         "explore_ms"};

// Pipeline position of a frame stage; kFrameStageCount for kRelease / kExplore / unknown.
constexpr std::size_t stage_position(StageId id) noexcept {
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    if (kFrameStages[i].id == id) return i;
  }
  return kFrameStageCount;
}

// Position of the stage called `name`, kFrameStageCount when none is.
constexpr std::size_t stage_position(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    if (name == kFrameStages[i].name) return i;
  }
  return kFrameStageCount;
}

// Name of any StageId ("release" and "explore" included); "unknown" otherwise.
constexpr const char* stage_name(StageId id) noexcept {
  if (id == StageId::kRelease) return "release";
  if (id == kExploreStage.id) return kExploreStage.name;
  const std::size_t i = stage_position(id);
  return i < kFrameStageCount ? kFrameStages[i].name : "unknown";
}

// Position of a stage by its wire number (a DDS sample, a trace line); kFrameStageCount
// for numbers that are no frame stage.
constexpr std::size_t stage_position_of_wire(uint32_t wire) noexcept {
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    if (static_cast<uint32_t>(kFrameStages[i].id) == wire) return i;
  }
  return kFrameStageCount;
}

static_assert(stage_position(StageId::kThreshold) == 1 && stage_position(StageId::kAstar) == 4,
              "pipeline order: map, threshold, esdt, endpoint, astar");

}  // namespace adit
