#pragma once
// SimDdsMalformed: `adit vehicle --malformed RATE`, a publisher of bad samples beside the
// good stream, from a second DDS participant on the same topics (rt/NS/scan, and
// rt/NS/odom or with px4 rt/NS/fmu/out/vehicle_odometry), so that a soak can check that
// the planner rejects and counts every one (platform/vehicle/input_check.h).
//
// The samples cycle through every rejection reason a single sample can carry:
// non_finite_pose, non_unit_quaternion, bad_stamp, stamp_backwards, stamp_future,
// wrong_frame (frame_id, child_frame_id, or PX4 pose_frame), bad_angle_increment,
// bad_scan_geometry, ranges_length. (no_pose is left out: whether a scan finds a pose
// depends on the planner's odometry timeout and history, and forcing it would need a
// stamp that could push the good scans back.) Each sample is good but for its one fault,
// and never disturbs the good stream's stamps: a sample whose fault is not its stamp
// carries a stamp newer than the last good one of its topic (the planner keeps the last
// stamps of accepted samples only, so a rejected one moves nothing); a "backwards" sample
// is 0.5 s older than the last good one; a "future" one an hour ahead. Nothing is sent on
// a topic before its first good sample.
// Thread-safety: one thread (the vehicle's loop); noexcept after open(), and nothing
// allocated of its own (Cyclone's serializer allocates inside dds_write).
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "tools/adit/sim_dds_vehicle.h"

namespace adit::cli {

struct SimDdsMalformedConfig {
  std::string ns;              // normalised ROS namespace
  bool px4 = false;            // bad PX4 odometry instead of bad ROS odometry
  double rate_hz = 1.0;        // bad samples a second, (0, 1000]
  double range_min_m = 0.05;   // the good scans' limits, kept in the bad ones
  double range_max_m = 20.0;
  dds::SecurityConfig security{};  // the vehicle's identity when it is secured
};

class SimDdsMalformed {
 public:
  // Its own participant and writers. Errors name the topic or the DDS failure.
  static Expected<std::unique_ptr<SimDdsMalformed>> open(const SimDdsMalformedConfig& config);
  ~SimDdsMalformed();
  SimDdsMalformed(const SimDdsMalformed&) = delete;
  SimDdsMalformed& operator=(const SimDdsMalformed&) = delete;

  // The good stream, as the vehicle publishes it (the bad samples copy it but for a fault).
  void note_good_scan(const LaserScan& scan, int64_t stamp_real_ns) noexcept;
  void note_good_odometry(const OdometryState& state, int64_t stamp_real_ns) noexcept;
  // Sends the samples due by t_s (monotonic seconds, any origin), at most 50 at once.
  void run_until(double t_s, int64_t now_real_ns) noexcept;

  // (reason name, samples sent) for every reason of the cycle; and their sum.
  std::vector<std::pair<std::string, uint64_t>> sent_by_reason() const;
  uint64_t sent_total() const noexcept;
  uint64_t write_errors() const noexcept;

 private:
  struct Impl;
  explicit SimDdsMalformed(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit::cli
