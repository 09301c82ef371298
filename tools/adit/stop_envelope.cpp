#include "tools/adit/stop_envelope.h"

#include <algorithm>
#include <cmath>

namespace adit::cli {

// Until 25 Dec a fixed 0.125 m beyond the radius stood for both terms of clearance_bound,
// less than the 0.141 m they add up to at a 0.1 m voxel's corner: the baseline touched a
// wall corner of willow-full by 3 mm (t 8.19 s, met diagonally at 1.2 m/s, braking at the
// full 2 m/s^2 to keep the ESDF at 0.3 m).
std::optional<double> clearance_bound(const FrameSlot& slot, const Eigen::Vector3d& q) noexcept {
  const VoxelFrame& f = slot.frame;
  const Index3 v = f.voxel_of(q);
  if (!slot.esdf_m.shape().contains(v)) return std::nullopt;
  const double off_centre_m = (q - f.center_of(v)).head<2>().norm();
  const double half_diagonal_m = f.resolution_m * std::sqrt(0.5);
  return static_cast<double>(slot.esdf_m.at(v)) - off_centre_m - half_diagonal_m;
}

sim::StopEnvelope stop_envelope(const FrameSlot& slot, double radius_m) noexcept {
  sim::StopEnvelope e;
  const Eigen::Vector3d p0 = slot.pose.position_m;
  if (!p0.allFinite()) return e;
  const std::optional<double> own = clearance_bound(slot, p0);
  if (!own) return e;
  const double limit = std::min(radius_m + kStopStepM, *own - 0.02);
  for (uint32_t k = 0; k < sim::kStopDirections; ++k) {
    const Eigen::Vector2d d2 = sim::stop_direction(k);
    const Eigen::Vector3d dir(d2.x(), d2.y(), 0.0);
    double s = 0.0;
    while (s < kStopLookM) {
      const std::optional<double> d = clearance_bound(slot, p0 + s * dir);
      if (!d || *d < limit) break;
      s += std::max(kStopStepM, *d - limit);
    }
    e.free_m[k] = static_cast<float>(std::min(s, kStopLookM));
  }
  e.origin_m = p0.head<2>();
  e.valid = true;
  return e;
}

}  // namespace adit::cli
