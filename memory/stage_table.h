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

// The frame's stages in pipeline order. Budgets (ms):
//   map 10: the map stage at 0.05 m in real time, p99.9 3.2 ms on the small mine (README);
//   esdt 15: the worst frame kind at 100^3 = 0.05 m single-threaded, 7.0 ms (blobs1,
//     fastest of 3 paired bench rounds, BM_EsdtKind) to 13.1 ms (median of 11, load
//     average 3-5 on 2 cores): x2 / x1.15. The pipeline shares a frame with a helper
//     thread: office at 0.05 m in real time, esdt p99.9 4.3 ms;
//   astar 40: not lowered, A* is still bounded only by the deadline (see astar.h);
//   threshold 10, endpoint 5: not re-measured.
inline constexpr std::array<StageInfo, 5> kFrameStages{{
    {StageId::kMap, "map", "adit-map", 10.0, "map_ms"},
    {StageId::kThreshold, "threshold", "adit-threshold", 10.0, "threshold_ms"},
    {StageId::kEsdt, "esdt", "adit-esdt", 15.0, "esdt_ms"},
    {StageId::kEndpoint, "endpoint", "adit-endpoint", 5.0, "endpoint_ms"},
    {StageId::kAstar, "astar", "adit-astar", 40.0, "astar_ms"},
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
