#pragma once
// Reader for CARMEN 2D laser logs (the Radish / Freiburg logs in ../shared/data/lidar2d;
// format in SOURCES.md section 3). Only the old front-laser message is read:
//   FLASER n r_0 ... r_{n-1} x y theta odom_x odom_y odom_theta ipc_ts host logger_ts
// Beam 0 points at -90 degrees (the robot's right), beams go counter-clockwise; the step is
// 180/n degrees for even n (180, 360) and 180/(n-1) for odd n (181, 361: last beam at +90).
// The scan pose is the FLASER x y theta (the corrected pose in the "-corrected" logs); the
// laser sits at the robot pose. Every other message (ODOM, NEFF, PARAM, RAWLASER, ...) and
// '#' comments are skipped. Plain text only: a gzip file is rejected ("gunzip first").
//
// Start-up / tool code: allocates, not thread-safe.
#include <cstddef>
#include <string>
#include <vector>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"

namespace adit {

struct CarmenLogConfig {
  // A range >= this is the scanner's max-range "no return" value and becomes +inf. The
  // logs use 81.83 (intel), 81.91 (fr079, mit-csail): 80 m; aces uses 50.0: 50 m.
  double no_return_m = 80.0;
};

struct CarmenScan {
  double timestamp_s = 0.0;  // ipc_timestamp (not strictly monotonic in the intel log)
  Pose pose{};               // x, y in metres, yaw = theta in radians; z = 0
  LaserScan scan{};
  int line = 0;              // 1-based line of the FLASER message
};

struct CarmenLog {
  std::vector<CarmenScan> scans;
  std::size_t skipped_lines = 0;      // non-FLASER messages and comments
  std::size_t no_return_readings = 0; // ranges converted to +inf
};

// Errors name the file, line and field ("intel.log:12: FLASER field r_3: ..."), and the
// config field when no_return_m is not finite and > 0.
Expected<CarmenLog> load_carmen_log(const std::string& path, const CarmenLogConfig& config = {});

}  // namespace adit
