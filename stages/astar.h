#pragma once
// A* on the ESDF grid (paper Eq. 4-6): 26-connected in 3D, 8-connected in 2D, no corner
// cutting (a move is legal only if every voxel of the box it spans is traversable, the
// Moving AI rule). Per step: cost = step length (voxels) + f_dist of the voxel entered;
// f = g + (1 + epsilon * w(n)) * h with Pohl's dynamic weighting w = 1 - depth/N for
// depth <= N, else 0, N the estimated path length in steps (octile distance start-goal).
// A voxel is traversable when its ESDF value is > robot_radius_m (so radius 0 = free).
// With obstacle_weight 0 and epsilon 0 the result is an exact shortest path.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/path.h"

namespace adit {

struct AstarConfig {
  GridShape max_shape{50, 50, 50};   // node arrays are sized from it at create()
  double robot_radius_m = 0.175;     // voxels with ESDF <= this are not traversable
  double epsilon = 0.0;              // Pohl's epsilon, >= 0
  double obstacle_weight = 0.0;      // weight of f_dist, >= 0 (0 = pure shortest path)
  double clearance_ref_m = 1.0;      // f_dist penalty grows as clearance falls below this:
                                     // f_dist(d) = obstacle_weight * max(0, (ref - d) / ref)^2,
                                     // d = ESDF (m) of the voxel entered; > 0
  double goal_search_radius_m = 0.5; // a blocked goal moves to the nearest traversable voxel
                                     // within this radius
  uint32_t max_expansions = 0;       // node budget; 0 = no limit besides the grid. When it
                                     // ends: kPartial, the path to the expanded voxel closest
                                     // (by h) to the goal
  uint32_t goal_pocket_voxels = 4096;  // before the search, flood the goal's side up to this
                                     // many traversable voxels (26-connected, any move A*
                                     // could make and more): if it closes off without
                                     // reaching the start the goal is unreachable, kNoPath at
                                     // once (a goal sealed in a pocket otherwise costs a
                                     // search of all the start's free space). 0 = off
  // 3D only: h = max(octile, the exact cost-to-go over the frame's plan view), computed per
  // query by a 2D Dijkstra from the goal's column (see stages/astar.cpp, "plane
  // heuristic"). A relaxation of the 3D search, so still admissible and consistent (the same
  // path cost as octile alone), but it knows the obstacle cost: on frames extruded from a
  // 2.5D map A* expands little more than the path instead of the tunnel's whole volume, and
  // a goal no column path reaches is kNoPath before the search. Costs a Dijkstra over nx * ny
  // cells per query. Off: octile only (the Moving AI benchmarks).
  bool plane_heuristic = false;
  bool prefault = true;              // touch every page of the node arrays at create() so the
                                     // run phase never page-faults; off for huge offline grids
                                     // (Moving AI A1: 89 M voxels) where only the searched
                                     // region should become resident
};

enum class AstarStatus : uint8_t {
  kFound,         // a complete path to the goal
  kGoalMoved,     // goal was blocked; a complete path to the nearest traversable voxel
  kPartial,       // budget hit: path to the expanded node closest (by h) to the goal
  kStartBlocked,  // start outside the grid or not traversable
  kGoalBlocked,   // goal outside the grid, or blocked with no traversable voxel in radius
  kNoPath,        // search space exhausted, or the goal's pocket closed off (expansions 0,
                  // AstarResult::goal_sealed)
  kPathTooLong,   // the path does not fit the caller's buffer (count = 0)
  kBadInput,      // shape too large, bad resolution
};
inline constexpr std::size_t kAstarStatusCount = 8;
// "found", "goal_moved", "partial", "start_blocked", "goal_blocked", "no_path",
// "path_too_long", "bad_input" (the summaries' keys); "unknown" for any other value.
const char* astar_status_name(AstarStatus status) noexcept;

struct AstarBudget {
  uint32_t max_expansions = 0;        // 0 = config's value
  int64_t deadline_ns = 0;            // 0 = none; else stop when now_ns() >= deadline_ns
  int64_t (*now_ns)() noexcept = nullptr;  // a clock supplied by the caller (stages own none)
};

struct AstarResult {
  AstarStatus status = AstarStatus::kNoPath;
  Index3 goal{};                 // the goal actually planned to (after a move)
  double cost = 0.0;             // g of the last path voxel (voxel units, incl. f_dist)
  double length = 0.0;           // geometric length of the path (voxel units)
  uint32_t expansions = 0;
  bool goal_sealed = false;      // kNoPath found before any search: by the goal-side flood,
                                 // or because no column path reaches the start (plane
                                 // heuristic)
  uint32_t plane_cells = 0;      // plane heuristic: cells its Dijkstra settled (0 when off)
};

class AstarStage {
 public:
  // Validates the config (finite, non-negative, max_shape non-empty) and preallocates the
  // node arrays and the open-list heap for max_shape.
  static Expected<AstarStage> create(const AstarConfig& config);

  // esdf_m: the ESDF of the frame (metres); resolution_m converts it to voxels.
  // Writes the path (start first) into `path`. Thread-safety: not reentrant. No allocation.
  AstarResult plan(GridView<const float> esdf_m, double resolution_m, Index3 start, Index3 goal,
                   const AstarBudget& budget, PathView& path) noexcept;

  const AstarConfig& config() const noexcept { return config_; }

  AstarStage(AstarStage&&) noexcept;
  AstarStage& operator=(AstarStage&&) noexcept;
  ~AstarStage();

 private:
  struct Nodes;
  AstarStage(const AstarConfig& config, std::unique_ptr<Nodes> nodes);
  AstarConfig config_;
  std::unique_ptr<Nodes> nodes_;
};

}  // namespace adit
