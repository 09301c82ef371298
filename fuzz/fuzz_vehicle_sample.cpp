// libFuzzer target: a vehicle's LaserScan and odometry as they arrive over DDS from another
// program (platform/vehicle/: input checks, the scan model, the pose history, the
// setpoint). The input's bytes are the sample's fields; whatever they hold, a sample the
// checks accept must convert into a model scan whose every range is invalid (NaN), no
// return (+inf) or a range within the scan's limits, and a pose with a finite yaw.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "platform/vehicle/input_check.h"
#include "platform/vehicle/pose_history.h"
#include "platform/vehicle/scan_model.h"
#include "platform/vehicle/setpoint.h"

namespace {

template <class T>
T take(const uint8_t*& p, const uint8_t* end) {
  T v{};
  if (static_cast<std::size_t>(end - p) >= sizeof(T)) {
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
  }
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adit;
  using namespace adit::vehicle;
  const uint8_t* p = data;
  const uint8_t* end = data + size;
  // Odometry: position, quaternion, stamp.
  const Eigen::Vector3d position(take<double>(p, end), take<double>(p, end), take<double>(p, end));
  const Eigen::Vector4d q(take<double>(p, end), take<double>(p, end), take<double>(p, end), take<double>(p, end));
  const int64_t stamp = take<int64_t>(p, end);
  PoseHistory history;
  // The reader's order: the stamp against "now" (a fixed CLOCK_REALTIME here), then the pose.
  constexpr int64_t kNow = 1700000000LL * 1000000000LL;
  const bool stamp_ok = check_stamp(stamp, 0, kNow, 0.5) == RejectReason::kCount;
  if (stamp_ok && check_pose(position, q) == RejectReason::kCount) {
    Pose pose;
    pose.position_m = position;
    pose.yaw_rad = yaw_of(q);
    if (!std::isfinite(pose.yaw_rad)) __builtin_trap();
    history.push(stamp, pose);
    history.push(stamp + 20000000, pose);
    Pose at;
    if (history.at(stamp + take<int32_t>(p, end), 100000000, at) && !at.position_m.allFinite()) __builtin_trap();
    const Eigen::Vector3d path[3] = {position, position + Eigen::Vector3d(take<float>(p, end), 0, 0),
                                     position + Eigen::Vector3d(0, take<float>(p, end), 0)};
    (void)setpoint_on_path(path, 3, pose, 0.6);
  }
  // LaserScan: geometry, laser yaw, then the ranges (as many floats as are left).
  const float angle_min = take<float>(p, end);
  const float angle_max = take<float>(p, end);
  const float increment = take<float>(p, end);
  const float range_min = take<float>(p, end);
  const float range_max = take<float>(p, end);
  const double laser_yaw = static_cast<double>(take<float>(p, end));
  std::vector<float> ranges(static_cast<std::size_t>(end - p) / sizeof(float));
  if (!ranges.empty()) std::memcpy(ranges.data(), p, ranges.size() * sizeof(float));
  const auto count = static_cast<uint32_t>(ranges.size());
  if (check_scan(angle_min, angle_max, increment, range_min, range_max, count) != RejectReason::kCount) return 0;
  if (!std::isfinite(laser_yaw) || std::abs(laser_yaw) > 7.0) return 0;  // the config's range
  ScanGeometry g{angle_min, increment, range_min, range_max, count};
  static LaserScan out;
  resample_to_model(g, ranges.data(), laser_yaw, out);
  if (out.count != kModelBeams) __builtin_trap();
  const float lo = range_min > 0.01f ? range_min : 0.01f;
  for (uint32_t i = 0; i < out.count; ++i) {
    const float r = out.ranges_m[i];
    if (std::isnan(r) || (std::isinf(r) && r > 0)) continue;
    if (!(r >= std::min(lo, range_min) - 1e-6f && r <= range_max + 1e-6f) && !(r == lo)) __builtin_trap();
  }
  return 0;
}
