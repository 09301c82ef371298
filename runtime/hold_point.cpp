#include "runtime/hold_point.h"

namespace adit {

bool clearest_hold(const FrameSlot& slot, Eigen::Vector3d& hold_m) noexcept {
  const Index3 v0 = slot.frame.voxel_of(slot.pose.position_m);
  const GridShape shape = slot.esdf_m.shape();
  if (!slot.pose.position_m.allFinite() || !shape.contains(v0)) return false;
  Index3 best = v0;
  float best_d = slot.esdf_m.at(v0);
  for (int32_t dy = -3; dy <= 3; ++dy) {
    for (int32_t dx = -3; dx <= 3; ++dx) {
      const Index3 q{v0.x + dx, v0.y + dy, v0.z};
      if (dx * dx + dy * dy <= 9 && shape.contains(q) && slot.esdf_m.at(q) > best_d) {
        best = q;
        best_d = slot.esdf_m.at(q);
      }
    }
  }
  if (best == v0) return false;
  hold_m = slot.frame.center_of(best);
  hold_m.z() = slot.pose.position_m.z();
  return true;
}

}  // namespace adit
