#pragma once
// VehicleLink: the planner's side of a real vehicle on DDS (adit run --source dds). Two
// normal-priority threads on the non-real-time core do all DDS work; the real-time threads
// only copy in and out of preallocated buffers:
//  - adit-dds-in takes every odometry and scan sample (rt/NS/odom or PX4's
//    rt/NS/fmu/out/vehicle_odometry; rt/NS/scan), checks each (input_check.h: a rejected
//    sample is counted by reason, never used), converts it (ENU/FLU, the paper's scan model,
//    the scan's pose interpolated from the odometry at its own stamp) and hands it over: the
//    newest scan with its pose to the release thread (take_latest), every scan to the map
//    thread (take_unmapped), the newest pose to the output thread.
//  - adit-dds-out publishes what the pipeline decided: rt/NS/adit/path for every plan, and
//    at setpoint.rate_hz the setpoint (the path point lookahead_m beyond the one nearest
//    the vehicle; its stamp the stamp of the scan it answers), the status and, with --px4,
//    PX4's offboard_control_mode (from start-up) and trajectory_setpoint (from the first
//    good odometry); the vehicle's map as an OccupancyGrid at map_rate_hz.
// Stale inputs (no odometry for odom_timeout_s, no scan for scan_timeout_s) make take_latest
// refuse the frame and the output thread stream a hold setpoint at the last good pose until
// fresh inputs return. All DDS entities are created in create().
// Thread-safety: create/start/stop from one control thread; take_latest from the release
// thread; take_unmapped from the map thread; set_plan from the A* thread; set_decision
// from the explorer thread; status()/counters from any thread.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "memory/latest_value.h"
#include "memory/pose.h"
#include "memory/spsc_queue.h"
#include "platform/dds/transport.h"
#include "platform/rt/rt_thread.h"
#include "platform/vehicle/input_check.h"
#include "platform/vehicle/vehicle_interface_config.h"

namespace adit::dds {

// What the planner is doing, as rt/NS/adit/status says it.
enum class PlannerState : uint8_t { kExplore, kReturn, kHome, kHold, kDone };
const char* planner_state_name(PlannerState state) noexcept;  // "explore", ...

// The vehicle's map for rt/NS/adit/map, filled on the output thread (it reads the map
// while the map thread writes it: the reader must tolerate that).
struct OccupancyGridBuffer {
  double resolution_m = 0.1;
  double origin_x_m = 0.0, origin_y_m = 0.0;  // world position of cell (0, 0)'s corner
  uint32_t width = 0, height = 0;             // cells; width * height <= cells.size()
  std::vector<int8_t> cells;                  // row-major from origin, -1 unknown, 0..100
};
class OccupancyGridSource {
 public:
  virtual ~OccupancyGridSource() = default;
  // Fills `grid` (never beyond grid.cells.size()); false: nothing to publish yet.
  virtual bool fill(OccupancyGridBuffer& grid) noexcept = 0;
};

struct VehicleLinkConfig {
  DomainConfig domain{};
  std::string ros_namespace;       // normalised (ros_names.h); "" = root
  bool px4 = false;                // odometry from PX4, setpoints to PX4 as well
  vehicle::VehicleInterfaceConfig vehicle{};
  uint32_t max_path_points = 4096; // longest path published / flown
  // Scans queued for the map: 3.2 s of a 40 Hz scanner (5.8 KiB each). Scans are accepted
  // from the first odometry on, while `adit run` is still creating its pipeline (the map's
  // 48 MiB pool, locked memory): 32 overflowed there once on a loaded 2-core machine.
  uint32_t backlog_capacity = 128;
  uint32_t latency_capacity = 1u << 20;  // setpoint latencies / scan ages kept
  int cpu_core = 0;                // adit-dds-in / adit-dds-out affinity; -1 unpinned
};

// Counters since start; written by the link's threads (relaxed), read by any.
struct VehicleLinkCounters {
  std::atomic<uint64_t> odometry_accepted{0};
  std::atomic<uint64_t> scans_accepted{0};
  std::atomic<uint64_t> scans_backlog_lost{0};  // the map thread fell behind (queue full)
  std::atomic<uint64_t> stale_frames{0};        // take_latest refused: inputs stale
  std::atomic<uint64_t> hold_setpoints{0};
  std::atomic<uint64_t> setpoints_written{0};
  std::atomic<uint64_t> paths_written{0};
  std::atomic<uint64_t> statuses_written{0};
  std::atomic<uint64_t> maps_written{0};
  std::atomic<uint64_t> px4_offboard_written{0};
  std::atomic<uint64_t> px4_setpoints_written{0};
  std::atomic<uint64_t> write_failures{0};
  std::atomic<uint64_t> take_errors{0};
};

// Percentiles of a run (ms).
struct LinkPercentiles {
  uint64_t count = 0;
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
};

class VehicleLink {
 public:
  // Opens the participant and every reader and writer. `map` may be null (no map topic).
  static Expected<std::unique_ptr<VehicleLink>> create(const VehicleLinkConfig& config,
                                                       OccupancyGridSource* map);
  ~VehicleLink();  // stop()
  VehicleLink(const VehicleLink&) = delete;
  VehicleLink& operator=(const VehicleLink&) = delete;

  Status start();  // both threads
  void stop();     // idempotent

  // Control thread, before the pipeline starts: waits up to timeout_s for the first good
  // odometry and gives its pose (the map's height band is set around it).
  bool wait_for_odometry(double timeout_s, Pose& first) const noexcept;

  // Release thread: the newest scan and its pose (stamp: the scan's, CLOCK_REALTIME ns);
  // false (counted in stale_frames) when odometry or scans are stale at release_ns
  // (CLOCK_MONOTONIC), or none came yet.
  bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept;
  // Map thread: see FrameSource::take_unmapped.
  bool take_unmapped(int64_t frame_stamp_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept;

  // A* thread, once per frame: the frame's plan in world points (odometry frame). usable:
  // a path to fly (found / goal moved / partial); else the vehicle hovers at `hold` (the
  // frame's clearest point next to it) or, when null, where it is. release_ns: the frame's
  // scheduled release (CLOCK_MONOTONIC), for the latency figure; stamp_ns: its scan's stamp
  // (0: the frame had none), which the path and setpoint carry.
  void set_plan(uint64_t frame, int64_t release_ns, int64_t stamp_ns, bool usable,
                const Eigen::Vector3d* points, uint32_t count,
                const Eigen::Vector3d* hold = nullptr) noexcept;
  // Explorer thread: its state, and its direct path (the trail back) when it has one.
  void set_decision(PlannerState state, bool trail, const Eigen::Vector3d* points, uint32_t count) noexcept;
  // Any thread: frames released so far (for the status).
  void set_frames(uint64_t frames) noexcept { frames_.store(frames, std::memory_order_relaxed); }

  // The state last published on rt/NS/adit/status (hold while inputs are stale).
  PlannerState published_state() const noexcept { return static_cast<PlannerState>(published_state_.load()); }
  const VehicleLinkCounters& counters() const noexcept { return counters_; }
  // Samples DDS reports lost before adit saw them (SAMPLE_LOST on the scan and odometry
  // readers: gaps in a best-effort stream), since start. Any thread.
  uint64_t samples_lost() const noexcept;
  const vehicle::RejectCounters& rejects() const noexcept { return rejects_; }
  // After stop(): plan-to-setpoint latency from the release (the figure of issue 14) and
  // the scan's age at its release (CLOCK_REALTIME at release minus the scan's stamp).
  LinkPercentiles setpoint_latency_ms() const;
  LinkPercentiles scan_age_ms() const;
  bool shm() const noexcept { return shm_; }
  const DdsParticipant& participant() const noexcept { return participant_; }

 private:
  struct Impl;
  explicit VehicleLink(std::unique_ptr<Impl> impl, DdsParticipant participant);
  std::unique_ptr<Impl> impl_;
  DdsParticipant participant_;
  VehicleLinkCounters counters_;
  vehicle::RejectCounters rejects_;
  std::atomic<uint64_t> frames_{0};
  std::atomic<uint8_t> published_state_{0};
  bool shm_ = false;
};

}  // namespace adit::dds
