#pragma once
// The closed loop: the simulator (world, vehicle, scanner) as the pipeline's vehicle. It
// gives the pipeline what a real vehicle gives it, a time-stamped pose and scan, and flies
// what comes back: the A* thread's plans and the explorer's direct paths (PlanSink). The
// pipeline's mapping stage builds the map from the scans alone; the driver reads that map
// only at the end, to score it against the ground truth (explored fraction, picture).
//
// Used by the fast mode (run_fast: simulated time as fast as the CPU goes, the frame step
// and the explorer step in order on one thread) and by the real-time `adit run`, where the
// vehicle runs on its own thread (sim_thread_source.h) and the plans and decisions arrive
// from the pipeline's threads through latest-value buffers.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/latest_value.h"
#include "runtime/explore_step.h"
#include "platform/json_io.h"
#include "runtime/frame_slot.h"
#include "runtime/pipeline_config.h"
#include "runtime/plan_sink.h"
#include "stages/exploration.h"
#include "stages/occupancy_map.h"
#include "tools/adit/sim_vehicle.h"
#include "tools/sim/closed_loop_sim.h"

namespace adit::cli {

struct ClosedLoopResult {
  std::string world;
  uint64_t seed = 0;
  std::string explorer = "adit";    // the pipeline's explorer_kind (explorer_kind_name)
  double exploration_time_s = 0.0;  // simulated, until DONE at home (or the time limit)
  double distance_m = 0.0;
  double avg_speed_mps = 0.0;       // distance / exploration time
  uint64_t collisions = 0;
  double min_clearance_m = 0.0;
  // Of the free space the vehicle could ever see (ground truth): from where a disc of
  // reach_radius_m (the planner's, planner_reach_radius_m) can go from the start, and from
  // where the airframe's own can.
  double explored_fraction = 0.0;
  double explored_fraction_vehicle_disc = 0.0;
  double reach_radius_m = 0.0;
  bool returned_home = false;       // within 1 m of the start at the end
  bool finished = false;            // DONE at home before the time limit
  // Where and when each contact began (the first 1024): simulated seconds, world metres.
  struct Contact {
    double t_s = 0.0;
    Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  };
  std::vector<Contact> contacts;
  uint32_t dead_ends = 0;
  uint32_t oscillations = 0;
  uint64_t frames = 0;              // scans the vehicle gave the pipeline
  uint32_t map_blocks_used = 0;     // of the vehicle's map (map.pool_blocks)
  // A* per planned frame (frames the A* stage ran on): expansions (nearest rank), and the
  // frames by AstarStatus (kPartial: the expansion budget or the deadline ended the search).
  double astar_expansions_p50 = 0.0, astar_expansions_p99 = 0.0, astar_expansions_p999 = 0.0;
  double astar_expansions_max = 0.0;
  std::array<uint64_t, kAstarStatusCount> plan_status{};
  // Fast mode only (run_fast): the CPU time of each frame stage on every frame of this
  // closed loop (ms, nearest rank), one thread in order, so that a stage's cost is seen on
  // the frames of every world and map flown, not only on the benchmarks'. Empty in real
  // time, where the executor measures the stages itself (latency_ms).
  struct StageMs {
    double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
  };
  std::vector<StageMs> stage_ms;  // index = pipeline position (memory/stage_table.h)
  bool interrupted = false;         // run_fast stopped by FastRunOptions::stop (not in to_json)

  // The result as a JSON object (distances and times rounded to 1 mm / 1 ms), for a summary.
  Json to_json() const;
  Json plan_status_json() const;  // {"found": N, ...} by astar_status_name
};

// The closed-loop pipeline defaults: A* keeps a margin beyond the vehicle radius and is
// pushed away from walls (the pure-pursuit vehicle cuts corners of a wall-hugging path);
// the explorer's frontier search covers the vehicle's known map (no extent in advance).
PipelineConfig closed_loop_pipeline_config();

// The clearance (metres) explored_fraction counts the vehicle's reach with when the loop
// config sets none: A*'s robot_radius_m less half a frame voxel's planar diagonal. A* holds
// the ESDF of its path's voxel centres above the radius, and the true distance from such a
// centre to a wall can be that much less (0.4 - 0.071 = 0.329 m at 0.1 m), so every voxel
// centre A* plans through is inside this reach: the denominator leaves out only space no
// plan can fly to see.
double planner_reach_radius_m(const PipelineConfig& pipeline) noexcept;

// The world a closed loop would fly (name as --world; cell_m: a Moving AI map's cell edge),
// checked for a vehicle with the pipeline's A* clearance (sim::check_flyable). Errors name
// the world and what fails: unreadable, no free disc around the start, smaller than the
// vehicle. Builds the world (allocates): before a run or a table only.
Status check_world_flyable(const std::string& world, double cell_m, const PipelineConfig& pipeline);

class ClosedLoopDriver final : public PlanSink, public SimVehicle {
 public:
  // Allocates everything: the sim, the plan buffers sized by pipeline.path_capacity(), the
  // picture marks for max_time_s. A world the vehicle cannot fly from its start
  // (sim::check_flyable with pipeline.astar.robot_radius_m) is an error naming it.
  static Expected<std::unique_ptr<ClosedLoopDriver>> create(const sim::ClosedLoopConfig& loop,
                                                            const PipelineConfig& pipeline,
                                                            double max_time_s);
  // What the pipeline must know of this vehicle: its flight band (map.band_*), and the
  // world's cell lattice for the map (map.origin_m: frames on the lattice the world was
  // drawn on, so a one-cell wall stays one cell). Nothing of the world's content.
  void configure_pipeline(PipelineConfig& pipeline) const noexcept;

  // SimVehicle (the vehicle's thread, or the serial loop): fly the newest plan or direct
  // path, physics to t_s in 10 ms steps; the pose and scan there.
  void advance_to(double t_s) noexcept override;
  bool sense(double t_s, LaserScan& scan, Pose& pose) noexcept override;
  // DONE and hovering at home, or past max_time_s (the vehicle's thread).
  bool finished() const noexcept override;

  // PlanSink: the A* thread's plan, the explorer's decision.
  void on_plan(const FrameSlot& slot) noexcept override;
  void on_explore(const ExploreOutcome& outcome) noexcept override;

  double time_s() const noexcept { return t_s_; }
  ExplorerMode mode() const noexcept { return mode_; }
  const sim::ClosedLoopSim& sim() const noexcept { return sim_; }

  // End of run (allocates): the scores against the vehicle's own map. world / seed names
  // are filled by the caller.
  ClosedLoopResult result(const OccupancyMap& map) const;
  Status write_picture(const std::string& path, const OccupancyMap& map) const;

 private:
  struct PlanRecord {
    AstarStatus status = AstarStatus::kNoPath;
    EndpointResult endpoint{};
    uint32_t count = 0;
    std::vector<Eigen::Vector3d> points;
    sim::StopEnvelope envelope{};  // from the plan's frame (invalid for a bad frame)
    // Where to hover when the plan failed: the clearest point of the frame within 0.3 m of
    // the vehicle (its own position when none is clearer).
    bool has_hold = false;
    Eigen::Vector3d hold_m = Eigen::Vector3d::Zero();
  };
  explicit ClosedLoopDriver(sim::ClosedLoopSim s) : sim_(std::move(s)) {}
  void apply_inputs() noexcept;
  bool over_home() const noexcept;  // within vehicle::kOverHomeM of the start (x, y)

  sim::ClosedLoopSim sim_;
  double max_time_s_ = 900.0;
  ExplorerKind explorer_kind_ = ExplorerKind::kAdit;
  double physics_dt_s_ = 0.01;
  double t_s_ = 0.0;
  uint32_t plan_capacity_ = 0;
  std::unique_ptr<LatestValue<PlanRecord>> plans_;          // A* -> vehicle
  std::unique_ptr<LatestValue<ExploreOutcome>> decisions_;  // explorer -> vehicle
  // The vehicle's view (its thread only).
  bool has_plan_ = false;
  AstarStatus plan_status_ = AstarStatus::kNoPath;
  EndpointResult endpoint_{};
  ExplorerMode mode_ = ExplorerMode::kExplore;
  uint32_t dead_ends_ = 0;
  uint32_t oscillations_ = 0;
  uint64_t frames_ = 0;
  double finish_time_s_ = -1.0;
  Eigen::Vector3d start_m_ = Eigen::Vector3d::Zero();
  // Picture marks, fixed capacity (extra marks are dropped).
  std::vector<Eigen::Vector2d> trajectory_m_;
  std::vector<Eigen::Vector2d> endpoints_m_;
  std::vector<Eigen::Vector2d> dead_ends_m_;
  std::vector<ClosedLoopResult::Contact> contacts_;  // where and when each contact began
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> choices_m_;  // dead end -> target
  std::size_t trajectory_count_ = 0;
  // A* expansions of every planned frame (the A* side's; read by result() after the run).
  std::vector<uint32_t> expansions_;
  std::size_t expansions_count_ = 0;
  std::array<uint64_t, kAstarStatusCount> plan_status_counts_{};
  std::size_t endpoints_count_ = 0;
  std::size_t dead_ends_count_ = 0;
  std::size_t contacts_count_ = 0;
  std::size_t choices_count_ = 0;
};

struct FastRunOptions {
  std::string world = "small";   // small|subt|office|forest|FILE
  uint64_t seed = 1;
  double movingai_cell_m = 0.1;  // a Moving AI .map's cell edge (it has none of its own)
  double resolution_m = 0.1;     // frame voxel edge (overrides pipeline.resolution_m)
  double max_time_s = 900.0;     // simulated
  std::string picture;           // PNG path; empty = none
  bool quiet = true;             // false: a progress line to stderr every 10 s of wall time
  PipelineConfig pipeline = closed_loop_pipeline_config();
  // Non-zero (set by a SIGINT/SIGTERM handler): stop after the current frame, and return
  // what was flown so far with `interrupted` set.
  const std::atomic<int>* stop = nullptr;
};

// Runs the whole closed loop in simulated time: the same frame step and explorer step as
// the executor, in order on this thread. Errors: bad world / config / picture path.
Expected<ClosedLoopResult> run_fast(const FastRunOptions& options);

}  // namespace adit::cli
