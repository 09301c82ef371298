#pragma once
// PipelineConfig: everything the executor needs, plain structs with defaults and units in
// the names. The file loader (platform/) starts from these defaults. validate() names the
// first bad field and its value. Thread table defaults follow the shared DESIGN.md
// (2 cores: the release thread and the stages on core 1, telemetry on core 0).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "memory/expected.h"
#include "memory/grid_shape.h"
#include "memory/stage_table.h"
#include "platform/rt/rt_thread.h"
#include "platform/vehicle/vehicle_interface_config.h"
#include "runtime/fault_injection.h"
#include "stages/astar.h"
#include "stages/endpoint.h"
#include "stages/esdt.h"
#include "stages/exploration.h"
#include "stages/occupancy_map.h"
#include "stages/threshold.h"

namespace adit {

// Time each frame stage may take (ms), by pipeline position (memory/stage_table.h), and
// the explorer's. Exceeding it is a kStageOverrun event, not by itself a miss; the sum of
// the frame stages should leave room within deadline_ms.
struct StageBudgetsMs {
  std::array<double, kFrameStageCount> stage_ms = default_stage_budgets_ms();
  double explore_ms = kExploreStage.default_budget_ms;

  double& operator[](StageId id) noexcept { return stage_ms[stage_position(id)]; }
  double operator[](StageId id) const noexcept { return stage_ms[stage_position(id)]; }
  static constexpr std::array<double, kFrameStageCount> default_stage_budgets_ms() noexcept {
    std::array<double, kFrameStageCount> b{};
    for (std::size_t i = 0; i < kFrameStageCount; ++i) b[i] = kFrameStages[i].default_budget_ms;
    return b;
  }
};

// A*'s cost per frame is bounded by content, not by the frames it was tuned on: the plane
// heuristic (stages/astar.cpp) costs one Dijkstra over the frame's nx * ny columns, and the
// search is capped at astar.max_expansions voxels. 0 there (the default) derives the cap
// from the A* stage budget: floor(budgets.astar_ms * 1e6 / astar.ns_per_expansion), with
// ns_per_expansion measured (BM_AstarKind; set it per machine: a TX2 core is slower). A
// search the cap ends returns kPartial, the path to the expanded voxel of least cost-to-go,
// flown like any plan and counted in the summary (plan_status.partial).
// The pipeline's A*: the plane heuristic on (its frames are extruded from the 2.5D map:
// stages/astar.cpp), the rest the stage's defaults.
inline AstarConfig pipeline_astar_defaults() noexcept {
  AstarConfig c;
  c.plane_heuristic = true;
  return c;
}

// Which explorer decides where the frames go (issue 16): the paper's (stages/exploration.h)
// or the nearest-frontier baseline (stages/nearest_frontier.h), flown with the same
// vehicle, mapper and A*.
enum class ExplorerKind : uint8_t { kAdit, kNearestFrontier };
// "adit", "frontier" (the names of `--explorer`).
const char* explorer_kind_name(ExplorerKind kind) noexcept;
// By name; false (kind unchanged) for any other string.
bool explorer_kind_from_name(const std::string& name, ExplorerKind& kind) noexcept;

struct PipelineThreads {
  rt::ThreadConfig release{"adit-release", 1, rt::SchedPolicy::kFifo, 80};
  // One thread per frame stage, by pipeline position, named as the stage table says.
  std::array<rt::ThreadConfig, kFrameStageCount> stages = default_stage_threads();
  // The explorer, off the frame path: normal priority on the non-RT core, so it never
  // starves the stages nor the input reader.
  rt::ThreadConfig explore{kExploreStage.thread_name, 0, rt::SchedPolicy::kOther, 0};
  rt::ThreadConfig telemetry{"adit-telemetry", 0, rt::SchedPolicy::kOther, 0};

  // Every thread unpinned at normal priority (tests and runs without RT permission).
  void make_all_normal_unpinned() noexcept {
    for (rt::ThreadConfig* t : {&release, &explore, &telemetry}) {
      t->cpu = -1;
      t->policy = rt::SchedPolicy::kOther;
    }
    for (rt::ThreadConfig& t : stages) {
      t.cpu = -1;
      t.policy = rt::SchedPolicy::kOther;
    }
    esdt_helper_cpu = -1;
  }
  rt::ThreadConfig& stage(StageId id) noexcept { return stages[stage_position(id)]; }
  const rt::ThreadConfig& stage(StageId id) const noexcept { return stages[stage_position(id)]; }
  static std::array<rt::ThreadConfig, kFrameStageCount> default_stage_threads() {
    return stage_threads_of(std::make_index_sequence<kFrameStageCount>{});
  }

 private:
  // Each element constructed in place (assigning strings into a default-constructed array
  // makes GCC 12 warn -Wmaybe-uninitialized wherever a config is destroyed).
  template <std::size_t... I>
  static std::array<rt::ThreadConfig, kFrameStageCount> stage_threads_of(std::index_sequence<I...>) {
    return {{rt::ThreadConfig{kFrameStages[I].thread_name, 1, rt::SchedPolicy::kFifo,
                              default_stage_priority(I)}...}};
  }
  // SCHED_FIFO 70 on core 1, but the map's thread one below: after it hands a frame on it
  // integrates the scan's far cells (frame_step.h), and at equal priority FIFO would make
  // the frame's later stages wait for that (a woken thread does not preempt its equal).
  static constexpr int default_stage_priority(std::size_t position) noexcept {
    return kFrameStages[position].id == StageId::kMap ? 65 : 70;
  }

 public:
  // A second ESDT thread ("adit-esdt-help", runtime/fork_join.h) that takes a share of each
  // frame's EDT line passes on the other core, which is otherwise idle between frames. It
  // runs with the policy and priority of the ESDT stage's thread, pinned to
  // esdt_helper_cpu (-1: unpinned).
  bool esdt_helper_enabled = true;
  int esdt_helper_cpu = 0;
};

struct PipelineConfig {
  double period_ms = 100.0;       // release period (10 Hz)
  double deadline_ms = 100.0;     // plan due this long after the scheduled release
  uint32_t slots = 4;             // frames in flight at most (ring size K)
  double resolution_m = 0.1;      // voxel edge; the frame is local_map_size_m / resolution_m
  double local_map_size_m = 5.0;  // edge of the local-map cube around the vehicle
  uint32_t max_path_voxels = 0;   // path buffer per slot; 0 = 64 x voxels along one edge
  StageBudgetsMs budgets_ms{};
  PipelineThreads threads{};
  bool lock_memory = true;        // mlockall at start (a warning if refused)
  uint32_t telemetry_queue_capacity = 1024;  // events per RT thread queue
  uint32_t plan_queue_capacity = 16;         // PlanEvents (about 3 KiB each)
  std::vector<FaultInjection> inject_overruns;  // at most one per stage

  // The vehicle's own map (the mapping stage); its frame_resolution_m and frame_size_m
  // are set from resolution_m and local_map_size_m by PipelineStages.
  OccupancyMapConfig map{};
  ThresholdConfig threshold{};
  EsdtConfig esdt{};        // max_shape is set from max_shape() by the executor
  EndpointConfig endpoint{};
  AstarConfig astar = pipeline_astar_defaults();  // max_shape: set from max_shape() by the executor
  double astar_ns_per_expansion = 250.0;  // ns one A* expansion costs (astar.ns_per_expansion)
  // The explorer (adit-explore, after A*). Its samples / horizon / max range are taken
  // from `endpoint`; its frontier search reads the mapping stage's map.
  bool explore_enabled = true;
  ExplorerConfig explorer{};
  // A real vehicle's inputs and setpoints (adit run --source dds; [vehicle], [setpoint]).
  vehicle::VehicleInterfaceConfig vehicle{};
  // The baseline takes its search, arrival and progress parameters from `explorer` too.
  ExplorerKind explorer_kind = ExplorerKind::kAdit;

  // Voxels per edge: round(local_map_size_m / resolution_m).
  int32_t voxels_per_edge() const noexcept;
  // The largest frame a slot holds: a cube of voxels_per_edge(); frames may be smaller
  // (e.g. fewer layers for a 2.5D map).
  GridShape max_shape() const noexcept;
  uint32_t path_capacity() const noexcept;
  // The A* stage's expansion cap: astar.max_expansions, or when that is 0 the stage budget
  // over astar_ns_per_expansion (at least 1, at most 2^30).
  uint32_t astar_expansion_cap() const noexcept;
  // Checks ranges of every field above (stage configs are checked by their create()).
  Status validate() const;
};

}  // namespace adit
