#pragma once
// VehicleInterfaceConfig: what adit expects of a real vehicle's inputs and how it answers
// (`adit run --source dds`; config sections [vehicle] and [setpoint]). Frame names follow
// REP 105: odometry in `odom_frame` with child `base_frame`, scans in `laser_frame` (the
// vehicle's own frame, or a laser frame at laser_offset_m / laser_yaw_rad in it). adit
// plans and publishes in the odometry's frame, so a vehicle whose odometry comes in `map`
// works by setting odom_frame = "map".
#include <array>
#include <string>

#include "memory/expected.h"

namespace adit::vehicle {

struct VehicleInterfaceConfig {
  std::string odom_frame = "odom";        // Odometry header.frame_id
  std::string base_frame = "base_link";   // Odometry child_frame_id
  std::string laser_frame = "base_link";  // LaserScan header.frame_id
  std::array<double, 3> laser_offset_m{0.0, 0.0, 0.0};  // laser origin in base_frame, m
  double laser_yaw_rad = 0.0;             // laser x axis against base_frame's, CCW
  double odom_timeout_s = 0.25;           // no odometry this long: the frame is stale (hold)
  double scan_timeout_s = 0.3;            // no scan this long: stale
  double max_future_s = 0.5;              // stamps later than now + this are rejected
  // The map's height band around the vehicle's height at its first good odometry (the
  // 2D scan is extruded over it); must exceed the A* clearance radius.
  double band_half_height_m = 1.0;
  double lookahead_m = 0.6;               // setpoint: this far along the path beyond its nearest point
  double setpoint_rate_hz = 10.0;         // setpoint / status / PX4 offboard stream
  double map_rate_hz = 1.0;               // rt/NS/adit/map (OccupancyGrid)
  uint32_t map_max_cells = 1u << 20;      // the grid is coarsened until it fits (1 M cells)
  double max_speed_mps = 2.0;             // PX4 trajectory setpoint: feed-forward speed cap

  // Errors name the field and value.
  Status validate() const;
};

}  // namespace adit::vehicle
