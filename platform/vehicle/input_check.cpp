#include "platform/vehicle/input_check.h"

#include <cmath>

namespace adit::vehicle {

const char* reject_reason_name(RejectReason reason) noexcept {
  switch (reason) {
    case RejectReason::kNonFinitePose: return "non_finite_pose";
    case RejectReason::kNonUnitQuaternion: return "non_unit_quaternion";
    case RejectReason::kBadStamp: return "bad_stamp";
    case RejectReason::kStampBackwards: return "stamp_backwards";
    case RejectReason::kStampFuture: return "stamp_future";
    case RejectReason::kWrongFrame: return "wrong_frame";
    case RejectReason::kBadAngleIncrement: return "bad_angle_increment";
    case RejectReason::kBadScanGeometry: return "bad_scan_geometry";
    case RejectReason::kRangesLength: return "ranges_length";
    case RejectReason::kNoPose: return "no_pose";
    case RejectReason::kCount: break;
  }
  return "unknown";
}

uint64_t RejectCounters::total() const noexcept {
  uint64_t n = 0;
  for (const auto& c : by_reason) n += c.load(std::memory_order_relaxed);
  return n;
}

bool stamp_to_ns(int32_t sec, uint32_t nanosec, int64_t& ns) noexcept {
  if (sec < 0 || nanosec >= 1000000000u) return false;
  ns = static_cast<int64_t>(sec) * 1000000000 + static_cast<int64_t>(nanosec);
  return true;
}

RejectReason check_stamp(int64_t stamp_ns, int64_t previous_ns, int64_t now_real_ns,
                         double max_future_s) noexcept {
  if (stamp_ns <= 0) return RejectReason::kBadStamp;
  if (previous_ns != 0 && stamp_ns <= previous_ns) return RejectReason::kStampBackwards;
  if (static_cast<double>(stamp_ns - now_real_ns) > max_future_s * 1e9) return RejectReason::kStampFuture;
  return RejectReason::kCount;
}

RejectReason check_pose(const Eigen::Vector3d& position, const Eigen::Vector4d& xyzw) noexcept {
  if (!position.allFinite() || !xyzw.allFinite()) return RejectReason::kNonFinitePose;
  if (std::abs(xyzw.norm() - 1.0) > kQuaternionTolerance) return RejectReason::kNonUnitQuaternion;
  return RejectReason::kCount;
}

RejectReason check_scan(double angle_min, double angle_max, double angle_increment,
                        double range_min, double range_max, uint32_t ranges_count) noexcept {
  if (!std::isfinite(angle_increment) || !(angle_increment > 0.0)) return RejectReason::kBadAngleIncrement;
  if (!std::isfinite(angle_min) || !std::isfinite(angle_max) || !(angle_max >= angle_min) ||
      angle_max - angle_min > 2.0 * 3.14159265358979323846 + 1e-3 || !std::isfinite(range_min) ||
      !std::isfinite(range_max) || range_min < 0.0 || !(range_max > range_min) ||
      ranges_count > kMaxInputBeams) {
    return RejectReason::kBadScanGeometry;
  }
  // ROS drivers give n = (angle_max - angle_min) / angle_increment + 1 beams, within one
  // beam of rounding (float angles).
  const double expected = (angle_max - angle_min) / angle_increment + 1.0;
  if (ranges_count < 2 || std::abs(static_cast<double>(ranges_count) - expected) > 1.0 + 1e-3) {
    return RejectReason::kRangesLength;
  }
  return RejectReason::kCount;
}

double yaw_of(const Eigen::Vector4d& q) noexcept {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace adit::vehicle
