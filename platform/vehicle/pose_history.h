#pragma once
// PoseHistory: the last kCapacity accepted odometry poses (stamp order), from which a
// scan's pose at its own stamp is interpolated (position linearly, yaw along the shorter
// arc). A scanner at 40 Hz and odometry at 50 Hz are not in step: each scan is placed
// where the vehicle was when it was taken, not where the newest odometry says.
// Thread-safety: one thread (the DDS reader's). No allocation.
#include <array>
#include <cstddef>
#include <cstdint>

#include "memory/pose.h"

namespace adit::vehicle {

class PoseHistory {
 public:
  static constexpr std::size_t kCapacity = 128;  // 2.5 s of 50 Hz odometry

  // Stamps must increase (the reader rejects the rest before).
  void push(int64_t stamp_ns, const Pose& pose) noexcept;

  // The pose at stamp_ns: interpolated between the two poses around it; the newest when
  // stamp_ns is after it by at most max_extrapolate_ns; false when the history has no pose
  // that close (older than the oldest kept, or too far after the newest, or empty).
  bool at(int64_t stamp_ns, int64_t max_extrapolate_ns, Pose& pose) const noexcept;

  bool empty() const noexcept { return count_ == 0; }
  int64_t newest_stamp_ns() const noexcept;
  const Pose& newest() const noexcept;

 private:
  struct Entry {
    int64_t stamp_ns = 0;
    Pose pose{};
  };
  const Entry& from_newest(std::size_t k) const noexcept {
    return entries_[(head_ + kCapacity - 1 - k) % kCapacity];
  }
  std::array<Entry, kCapacity> entries_{};
  std::size_t head_ = 0;   // next write
  std::size_t count_ = 0;
};

}  // namespace adit::vehicle
