#pragma once
// What a sample from another program must satisfy before adit plans on it. Odometry and
// scans come over DDS from processes adit does not control (a ROS 2 driver, PX4, a test
// publisher, an attacker): each is checked here and, if anything is wrong, rejected with
// one reason, counted by that reason; adit never plans on it. The checks are pure
// functions over plain values (no DDS types), so they are unit-tested alone and shared by
// the ROS and PX4 readers.
// Thread-safety: pure functions, no allocation.
#include <array>
#include <atomic>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>

namespace adit::vehicle {

enum class RejectReason : uint8_t {
  kNonFinitePose,       // NaN/inf in a position or quaternion component
  kNonUnitQuaternion,   // | |q| - 1 | > kQuaternionTolerance
  kBadStamp,            // sec < 0 or nanosec >= 1e9 (or a zero PX4 timestamp)
  kStampBackwards,      // not after the previous accepted sample of its topic
  kStampFuture,         // more than max_future_s after this host's CLOCK_REALTIME
  kWrongFrame,          // frame_id / child_frame_id / PX4 pose_frame not the expected one
  kBadAngleIncrement,   // angle_increment <= 0 or not finite
  kBadScanGeometry,     // non-finite angles or range limits, range_max <= range_min < 0, too many beams
  kRangesLength,        // ranges.size() disagrees with (angle_max - angle_min) / angle_increment + 1
  kNoPose,              // a scan with no odometry within odom_timeout_s of its stamp
  kCount
};
inline constexpr std::size_t kRejectReasonCount = static_cast<std::size_t>(RejectReason::kCount);
// snake_case names, as the summary and telemetry spell them ("non_finite_pose", ...).
const char* reject_reason_name(RejectReason reason) noexcept;

inline constexpr double kQuaternionTolerance = 1e-3;
inline constexpr uint32_t kMaxInputBeams = 16384;

// Rejections by reason, written by the one reader thread, read by any thread.
struct RejectCounters {
  std::array<std::atomic<uint64_t>, kRejectReasonCount> by_reason{};
  void count(RejectReason r) noexcept {
    by_reason[static_cast<std::size_t>(r)].fetch_add(1, std::memory_order_relaxed);
  }
  uint64_t get(RejectReason r) const noexcept {
    return by_reason[static_cast<std::size_t>(r)].load(std::memory_order_relaxed);
  }
  uint64_t total() const noexcept;
};

// A ROS builtin_interfaces/Time as nanoseconds; false when it is not a valid time.
bool stamp_to_ns(int32_t sec, uint32_t nanosec, int64_t& ns) noexcept;

// The stamp of a new sample against the previous accepted one of its topic (0: none) and
// this host's CLOCK_REALTIME (ns): kCount when it is acceptable.
RejectReason check_stamp(int64_t stamp_ns, int64_t previous_ns, int64_t now_real_ns,
                         double max_future_s) noexcept;

// A pose: position (m) and quaternion (x, y, z, w). kCount when acceptable.
RejectReason check_pose(const Eigen::Vector3d& position, const Eigen::Vector4d& xyzw) noexcept;

// A frame name against the expected one (exact match, as tf2 compares them).
inline bool frame_is(std::string_view got, std::string_view expected) noexcept { return got == expected; }

// The LaserScan geometry: angles, range limits and the length of ranges. kCount when
// acceptable.
RejectReason check_scan(double angle_min, double angle_max, double angle_increment,
                        double range_min, double range_max, uint32_t ranges_count) noexcept;

// Yaw (rad, CCW about +z) of a unit quaternion (x, y, z, w), roll and pitch ignored (the
// planner's state is [x, y, z, psi]).
double yaw_of(const Eigen::Vector4d& xyzw) noexcept;

}  // namespace adit::vehicle
