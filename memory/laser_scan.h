#pragma once
// LaserScan: one 2D range scan, ROS LaserScan convention: body frame, x forward,
// counter-clockwise positive; beam i points at angle_min + i * angle_increment.
// Fixed capacity so that a scan lives inside a preallocated frame slot.
#include <array>
#include <cstdint>

namespace adit {

inline constexpr uint32_t kMaxScanBeams = 4096;

struct LaserScan {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  uint32_t count = 0;                         // beams in use, <= kMaxScanBeams
  std::array<float, kMaxScanBeams> ranges_m{};  // +inf: no return; NaN or <= 0: invalid beam
};

}  // namespace adit
