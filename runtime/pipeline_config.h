#pragma once
// PipelineConfig: everything the executor needs, plain structs with defaults and units in
// the names. The file loader (platform/) starts from these defaults. validate() names the
// first bad field and its value. Thread table defaults follow the shared DESIGN.md
// (2 cores: the release thread and the stages on core 1, telemetry on core 0).
#include <cstdint>
#include <vector>

#include "memory/expected.h"
#include "memory/grid_shape.h"
#include "platform/rt/rt_thread.h"
#include "runtime/fault_injection.h"
#include "stages/astar.h"
#include "stages/endpoint.h"
#include "stages/esdt.h"
#include "stages/threshold.h"

namespace adit {

// Time each stage may take (ms). Exceeding it is a kStageOverrun event, not by itself a
// miss; the sum should leave room within deadline_ms. esdt comes from the worst frame kind
// measured at 100^3 = 0.05 m, the stress case (issue 15: bench BM_EsdtKind and
// tools/scripts/esdt_vs_scipy.py --kinds all), margin beside it; the others were not
// re-measured.
struct StageBudgetsMs {
  double threshold_ms = 10.0;
  double esdt_ms = 15.0;   // worst kind single-threaded: 7.0 ms (blobs1, fastest of 3 paired
                           // bench rounds) to 13.1 ms (median of 11, load average 3-5 on 2
                           // cores); x2 / x1.15. The pipeline shares a frame with a helper
                           // thread: office at 0.05 m in real time, esdt p99.9 4.3 ms
  double endpoint_ms = 5.0;
  double astar_ms = 40.0;  // not lowered: A* is still bounded only by the deadline (below)
};

// astar.max_expansions stays 0 (no cap) in the pipeline, on measurement: an expansion costs
// 175-245 ns (BM_AstarKind, loaded 2-core x86), so a 5 ms A* would be a cap of ~20 000; but
// a search the cap ends returns kPartial, a path to the expanded voxel nearest the goal, and
// the closed loop follows it: with 20 000 at 0.1 m, `adit run --world office --seed 1 --fast`
// took 193 s with a collision instead of 156 s; with 40 000 at 0.05 m it was stuck at 22 %
// explored after 900 s instead of 100 % in 146 s (40 000 at 0.1 m: unchanged). The key is
// there to set per deployment; what a stuck search costs is bounded by the frame deadline
// (the executor's AstarBudget) and, for goals sealed in a pocket, by astar.goal_pocket_voxels.

struct PipelineThreads {
  rt::ThreadConfig release{"adit-release", 1, rt::SchedPolicy::kFifo, 80};
  rt::ThreadConfig threshold{"adit-threshold", 1, rt::SchedPolicy::kFifo, 70};
  rt::ThreadConfig esdt{"adit-esdt", 1, rt::SchedPolicy::kFifo, 70};
  rt::ThreadConfig endpoint{"adit-endpoint", 1, rt::SchedPolicy::kFifo, 70};
  rt::ThreadConfig astar{"adit-astar", 1, rt::SchedPolicy::kFifo, 70};
  rt::ThreadConfig telemetry{"adit-telemetry", 0, rt::SchedPolicy::kOther, 0};
  // A second ESDT thread ("adit-esdt-help", runtime/fork_join.h) that takes a share of each
  // frame's EDT line passes on the other core, which is otherwise idle between frames. It
  // runs with the policy and priority of `esdt`, pinned to esdt_helper_cpu (-1: unpinned).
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

  ThresholdConfig threshold{};
  EsdtConfig esdt{};        // max_shape is set from max_shape() by the executor
  EndpointConfig endpoint{};
  AstarConfig astar{};      // max_shape is set from max_shape() by the executor

  // Voxels per edge: round(local_map_size_m / resolution_m).
  int32_t voxels_per_edge() const noexcept;
  // The largest frame a slot holds: a cube of voxels_per_edge(); frames may be smaller
  // (e.g. fewer layers for a 2.5D map).
  GridShape max_shape() const noexcept;
  uint32_t path_capacity() const noexcept;
  // Checks ranges of every field above (stage configs are checked by their create()).
  Status validate() const;
};

}  // namespace adit
