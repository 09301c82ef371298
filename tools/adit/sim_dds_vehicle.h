#pragma once
// SimDdsVehicle: the DDS side of `adit vehicle`, the simulator playing a vehicle on the
// topics a real one uses (platform/dds/vehicle_topics.h), under a ROS namespace:
//  - out: sensor_msgs/LaserScan on rt/NS/scan (frame "base_link"), and either
//    nav_msgs/Odometry on rt/NS/odom (frame "odom", child "base_link", ENU pose, body twist)
//    or, with px4, px4_msgs/VehicleOdometry on rt/NS/fmu/out/vehicle_odometry (NED, FRD);
//  - in: geometry_msgs/PoseStamped setpoints on rt/NS/adit/setpoint (frame "odom", ENU), or
//    with px4 px4_msgs/TrajectorySetpoint on rt/NS/fmu/in/trajectory_setpoint (NED) and
//    OffboardControlMode on rt/NS/fmu/in/offboard_control_mode; adit/PlannerStatus on
//    rt/NS/adit/status.
// Every sample read is untrusted: a setpoint with a non-finite or absurd position, a
// wrong frame_id or a bad stamp is counted (setpoints_rejected) and ignored; a status whose
// state is not NUL-terminated or not one of the five states is counted and ignored.
// The header names no DDS type, so the command's code builds without Cyclone.
// Thread-safety: one thread (the vehicle's loop). publish_*() and poll() are noexcept and
// allocate nothing of their own after open(), which allocates the sample buffers (Cyclone's
// serializer and deserializer allocate inside dds_write / dds_take: this is a simulator
// process, not a real-time thread).
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "platform/dds/transport.h"

namespace adit::cli {

struct SimDdsVehicleConfig {
  std::string ns;               // normalised ROS namespace ("" = root)
  bool px4 = false;             // PX4 odometry and trajectory setpoints instead of ROS's
  double range_min_m = 0.05;    // LaserScan.range_min
  double range_max_m = 20.0;    // LaserScan.range_max (the scanner's)
  double scan_period_s = 0.1;   // LaserScan.scan_time
  uint32_t max_beams = kMaxScanBeams;
  dds::DomainConfig domain{};   // domain id, SHM, DDS Security (identity vehicle)
};

// The vehicle's state as the odometry gives it: ENU world pose, world velocity, yaw rate.
struct OdometryState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // world (ENU)
  double yaw_rad = 0.0;                                    // ENU, CCW from east
  double yaw_rate_radps = 0.0;
};

// What poll() found since the previous poll.
struct VehicleInputs {
  bool new_setpoint = false;       // setpoint_m holds the newest accepted one
  bool hold = false;               // PX4: a NaN position (hold where you are)
  Eigen::Vector3d setpoint_m = Eigen::Vector3d::Zero();  // ENU
  bool new_status = false;         // state holds the newest accepted one
  char state[16] = {};             // "explore", "return", "home", "hold", "done"
};

struct SimDdsVehicleCounters {
  uint64_t scans_published = 0;
  uint64_t odometry_published = 0;
  uint64_t write_errors = 0;          // dds_write failures (the loop keeps its rate)
  uint64_t setpoints_received = 0;    // accepted (ROS PoseStamped or PX4 TrajectorySetpoint)
  uint64_t setpoints_rejected = 0;    // untrusted samples refused
  uint64_t statuses_received = 0;
  uint64_t statuses_rejected = 0;
  // PX4 only.
  uint64_t offboard_samples = 0;      // OffboardControlMode samples with position = true
  uint64_t trajectory_setpoints = 0;  // TrajectorySetpoint samples received (flown or not)
  bool offboard_before_first_setpoint = false;
  bool setpoint_z_negative = true;    // every finite setpoint z < 0 (NED: up is negative)
  bool offboard_active = false;       // the stream has lasted >= 1 s at >= 2 Hz
};

class SimDdsVehicle {
 public:
  // Joins the domain (DdsParticipant::open: ROS_DOMAIN_ID, CYCLONEDDS_URI) and creates the
  // readers and writers. Errors name the topic or the DDS failure.
  static Expected<std::unique_ptr<SimDdsVehicle>> open(const SimDdsVehicleConfig& config);
  ~SimDdsVehicle();
  SimDdsVehicle(const SimDdsVehicle&) = delete;
  SimDdsVehicle& operator=(const SimDdsVehicle&) = delete;

  // A scan taken at stamp_real_ns (CLOCK_REALTIME, ns); beams beyond max_beams are cut.
  void publish_scan(const LaserScan& scan, int64_t stamp_real_ns) noexcept;
  // The odometry (ROS or PX4, per config) of `state` at stamp_real_ns.
  void publish_odometry(const OdometryState& state, int64_t stamp_real_ns) noexcept;
  // Takes every pending sample; now_mono_s (CLOCK_MONOTONIC, s) times PX4's offboard rule.
  void poll(double now_mono_s, VehicleInputs& in) noexcept;

  const SimDdsVehicleCounters& counters() const noexcept { return counters_; }
  // True when a planner's readers of both the scans and the odometry are matched (so that
  // nothing published from now on is lost to discovery).
  bool planner_matched() const noexcept;
  // The DDS transport in use ("builtin"/"user" config, SHM or not), for the start-up line.
  std::string transport_description() const;

 private:
  struct Impl;
  explicit SimDdsVehicle(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  SimDdsVehicleCounters counters_;
};

}  // namespace adit::cli
