#pragma once
// The closed loop of issue 5: the simulator (world, vehicle, scanner, scan-built map), the
// Explorer, and the pipeline's frames in between. ClosedLoopDriver is the glue used both by
// the fast mode (run_fast: simulated time as fast as the CPU goes, serial stages) and by
// the real-time source of `adit run` (fill() on the release thread, accept_plan() on the
// A* thread).
//
// Hand-off: accept_plan() writes the latest plan (world points, status, end-point) into a
// lock-free triple buffer; fill() takes the newest one. Nothing else is shared.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "platform/json_io.h"
#include "runtime/frame_slot.h"
#include "runtime/pipeline_config.h"
#include "stages/exploration.h"
#include "tools/sim/closed_loop_sim.h"

namespace adit::cli {

struct ClosedLoopResult {
  std::string world;
  uint64_t seed = 0;
  double exploration_time_s = 0.0;  // simulated, until DONE at home (or the time limit)
  double distance_m = 0.0;
  double avg_speed_mps = 0.0;       // distance / exploration time
  uint64_t collisions = 0;
  double min_clearance_m = 0.0;
  double explored_fraction = 0.0;   // of the free space reachable from the start (ground truth)
  bool returned_home = false;       // within 1 m of the start at the end
  bool finished = false;            // DONE at home before the time limit
  uint32_t dead_ends = 0;
  uint32_t oscillations = 0;
  uint64_t frames = 0;
  bool interrupted = false;         // run_fast stopped by FastRunOptions::stop (not in to_json)

  // The result as a JSON object (distances and times rounded to 1 mm / 1 ms), for a summary.
  Json to_json() const;
};

// The closed-loop pipeline defaults: A* keeps a margin beyond the vehicle radius and is
// pushed away from walls (the pure-pursuit vehicle cuts corners of a wall-hugging path).
PipelineConfig closed_loop_pipeline_config();

class ClosedLoopDriver {
 public:
  // Allocates everything: the sim (frames at pipeline.resolution_m, local_map_size_m),
  // the explorer (samples/horizon/max range taken from pipeline.endpoint), plan buffers
  // sized by pipeline.path_capacity(), the picture marks for max_time_s.
  static Expected<std::unique_ptr<ClosedLoopDriver>> create(const sim::ClosedLoopConfig& loop,
                                                            const ExplorerConfig& explorer,
                                                            const PipelineConfig& pipeline,
                                                            double max_time_s);

  // Release thread: advance the sim to t_s (10 ms physics steps), apply the newest plan
  // (or the explorer's direct path), sense into the slot (shape, occupancy, frame, scan,
  // pose), decide, and set slot.goal_override. False when sensing failed.
  bool fill(FrameSlot& slot, double t_s) noexcept;
  // A* thread, after A* of a frame: publishes its path (world points) and status.
  void accept_plan(const FrameSlot& slot) noexcept;

  // DONE and hovering at home, or past max_time_s.
  bool finished() const noexcept;
  double time_s() const noexcept { return t_s_; }
  ExplorerMode mode() const noexcept { return explorer_.mode(); }
  const sim::ClosedLoopSim& sim() const noexcept { return sim_; }
  const Explorer& explorer() const noexcept { return explorer_; }

  // End of run (allocates): the scores. world / seed names are filled by the caller.
  ClosedLoopResult result() const;
  Status write_picture(const std::string& path) const;

 private:
  struct PlanRecord {
    AstarStatus status = AstarStatus::kNoPath;
    EndpointResult endpoint{};
    uint32_t count = 0;
    std::unique_ptr<Eigen::Vector3d[]> points;
  };
  ClosedLoopDriver(sim::ClosedLoopSim s, Explorer e) : sim_(std::move(s)), explorer_(std::move(e)) {}

  sim::ClosedLoopSim sim_;
  Explorer explorer_;
  double max_time_s_ = 900.0;
  double physics_dt_s_ = 0.01;
  double t_s_ = 0.0;
  uint32_t plan_capacity_ = 0;
  // Triple buffer: the writer owns back_, the reader front_, middle_ holds the third
  // index plus kFresh when it carries a plan the reader has not taken.
  static constexpr uint8_t kFresh = 4;
  PlanRecord plans_[3];
  uint8_t back_ = 0;
  uint8_t front_ = 1;
  alignas(64) std::atomic<uint8_t> middle_{2};
  bool has_plan_ = false;
  AstarStatus plan_status_ = AstarStatus::kNoPath;
  EndpointResult endpoint_{};
  uint64_t frames_ = 0;
  double finish_time_s_ = -1.0;
  Eigen::Vector3d start_m_ = Eigen::Vector3d::Zero();
  // Picture marks, fixed capacity (extra marks are dropped).
  std::vector<Eigen::Vector2d> trajectory_m_;
  std::vector<Eigen::Vector2d> endpoints_m_;
  std::vector<Eigen::Vector2d> dead_ends_m_;
  std::vector<Eigen::Vector2d> collisions_m_;
  std::size_t trajectory_count_ = 0;
  std::size_t endpoints_count_ = 0;
  std::size_t dead_ends_count_ = 0;
  std::size_t collisions_count_ = 0;
};

struct FastRunOptions {
  std::string world = "small";   // small|subt|office|forest|FILE
  uint64_t seed = 1;
  double resolution_m = 0.1;     // frame voxel edge (overrides pipeline.resolution_m)
  double max_time_s = 900.0;     // simulated
  std::string picture;           // PNG path; empty = none
  bool quiet = true;             // false: a progress line to stderr every 10 s of wall time
  PipelineConfig pipeline = closed_loop_pipeline_config();
  ExplorerConfig explorer{};
  // Non-zero (set by a SIGINT/SIGTERM handler): stop after the current frame, and return
  // what was flown so far with `interrupted` set.
  const std::atomic<int>* stop = nullptr;
};

// Runs the whole closed loop in simulated time. Errors: bad world / config / picture path.
Expected<ClosedLoopResult> run_fast(const FastRunOptions& options);

}  // namespace adit::cli
