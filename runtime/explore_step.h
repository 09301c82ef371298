#pragma once
// The explorer's step, off the frame path: what the A* thread hands the explorer after each
// frame (ExploreInputRecord), what the explorer decides (ExploreOutcome: to the vehicle,
// and its goal to a later frame), and ExploreStep, which runs the Explorer on one record
// against the mapping stage's map. The executor's adit-explore thread and the serial loop
// (`adit run --fast`, tests) run this same step.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"
#include "runtime/pipeline_config.h"
#include "stages/astar.h"
#include "stages/endpoint.h"
#include "stages/exploration.h"
#include "stages/nearest_frontier.h"
#include "stages/occupancy_map.h"

namespace adit {

struct FrameSlot;

// One frame as the explorer needs it (A* thread -> explorer, through a LatestValue).
struct ExploreInputRecord {
  uint64_t frame = 0;          // release count
  int64_t stamp_ns = 0;        // the sample's time stamp
  Pose pose{};
  LaserScan scan{};
  EndpointResult endpoint{};
  AstarStatus plan_status = AstarStatus::kNoPath;  // kBadInput for a bad frame
};

// Fills `out` from a finished frame (A* thread). noexcept, no allocation.
void record_for_explorer(const FrameSlot& slot, ExploreInputRecord& out) noexcept;

// What the explorer decided on one record.
struct ExploreOutcome {
  uint64_t frame = 0;          // the frame it answers
  int64_t stamp_ns = 0;
  ExplorerMode mode = ExplorerMode::kExplore;
  bool goal_override = false;  // later frames plan to goal_m instead of the end-point
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
  // The explorer's direct path (RETURN/HOME/DONE): path_m[0, path_count), world metres.
  bool path_is_trail = false;  // the vehicle's own trail (flyable without a plan)
  uint32_t path_count = 0;
  std::vector<Eigen::Vector3d> path_m;  // sized once (ExploreStep::outcome_prototype())
  bool dead_end = false;
  bool oscillation = false;
  uint32_t dead_ends = 0;      // totals so far
  uint32_t oscillations = 0;
};

// Copies `from` into `to` without allocating (to.path_m keeps its size; a longer path is
// cut to it). For handing an outcome over through a LatestValue.
void copy_outcome(const ExploreOutcome& from, ExploreOutcome& to) noexcept;

// The explorer's goal for the frames to come (explorer -> release thread).
struct ExplorerGoal {
  uint64_t frame = 0;
  bool goal_override = false;
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
};

class ExploreStep {
 public:
  // The explorer config.explorer_kind names. kAdit: the Explorer from config.explorer with
  // the end-point rule's parameters of config.endpoint. kNearestFrontier: the baseline,
  // with config.explorer's frontier search, arrival, progress and route parameters (an
  // error when config.explorer has no frontier search), its search on cells of the
  // frame's voxel edge kept A*'s robot_radius_m off the walls (reachable as A* means it). Either search reads the mapping
  // stage's map (lattice config.map.origin_m, resolution config.map.resolution_m).
  // Allocates: start-up only.
  static Expected<ExploreStep> create(const PipelineConfig& config);

  // A buffer for run()'s outcome with room for the longest direct path.
  ExploreOutcome outcome_prototype() const;

  // One explorer step. `out` must come from outcome_prototype(). noexcept, no allocation.
  void run(const ExploreInputRecord& in, const OccupancyMap& map, ExploreOutcome& out) noexcept;

  // The paper's Explorer (idle, and without a frontier search, when the baseline runs).
  const Explorer& explorer() const noexcept { return explorer_; }
  ExplorerKind kind() const noexcept { return baseline_ ? ExplorerKind::kNearestFrontier : ExplorerKind::kAdit; }
  // Dead ends of the explorer that runs (the baseline's: targets given up as unreachable).
  uint32_t dead_ends() const noexcept { return baseline_ ? baseline_->dead_ends() : explorer_.dead_ends(); }

 private:
  explicit ExploreStep(Explorer e) : explorer_(std::move(e)) {}
  Explorer explorer_;
  std::optional<NearestFrontierExplorer> baseline_;
  bool has_epoch_ = false;
  int64_t epoch_ns_ = 0;  // the first record's stamp: the explorer's time 0
};

}  // namespace adit
