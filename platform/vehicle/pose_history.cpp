#include "platform/vehicle/pose_history.h"

#include "platform/vehicle/px4_frames.h"

namespace adit::vehicle {

void PoseHistory::push(int64_t stamp_ns, const Pose& pose) noexcept {
  entries_[head_] = Entry{stamp_ns, pose};
  head_ = (head_ + 1) % kCapacity;
  if (count_ < kCapacity) ++count_;
}

int64_t PoseHistory::newest_stamp_ns() const noexcept { return count_ == 0 ? 0 : from_newest(0).stamp_ns; }

const Pose& PoseHistory::newest() const noexcept { return from_newest(0).pose; }

bool PoseHistory::at(int64_t stamp_ns, int64_t max_extrapolate_ns, Pose& pose) const noexcept {
  if (count_ == 0) return false;
  const Entry& newest = from_newest(0);
  if (stamp_ns >= newest.stamp_ns) {
    if (stamp_ns - newest.stamp_ns > max_extrapolate_ns) return false;
    pose = newest.pose;
    return true;
  }
  for (std::size_t k = 1; k < count_; ++k) {
    const Entry& before = from_newest(k);
    if (before.stamp_ns > stamp_ns) continue;
    const Entry& after = from_newest(k - 1);
    const double u = static_cast<double>(stamp_ns - before.stamp_ns) /
                     static_cast<double>(after.stamp_ns - before.stamp_ns);
    pose.position_m = before.pose.position_m + u * (after.pose.position_m - before.pose.position_m);
    pose.yaw_rad = wrap_angle(before.pose.yaw_rad + u * wrap_angle(after.pose.yaw_rad - before.pose.yaw_rad));
    return true;
  }
  return false;  // older than the oldest pose kept
}

}  // namespace adit::vehicle
