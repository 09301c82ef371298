#include "stages/mapping.h"

#include <cmath>
#include <utility>

namespace adit {

const char* mapping_status_name(MappingStatus status) noexcept {
  switch (status) {
    case MappingStatus::kOk: return "ok";
    case MappingStatus::kBadInput: return "bad_input";
    case MappingStatus::kShapeMismatch: return "shape_mismatch";
    case MappingStatus::kMapFull: return "map_full";
  }
  return "unknown";
}

Expected<MappingStage> MappingStage::create(const OccupancyMapConfig& config) {
  Expected<OccupancyMap> m = OccupancyMap::create(config);
  if (!m) return m.error();
  return MappingStage(std::move(*m));
}

MappingResult MappingStage::step(const LaserScan& scan, const Pose& pose,
                                 GridView<uint8_t> occupancy, VoxelFrame& frame,
                                 bool integrate_scan) noexcept {
  MappingResult r;
  if (occupancy.shape != map_.frame_shape() || occupancy.data == nullptr) {
    r.status = MappingStatus::kShapeMismatch;
    return r;
  }
  if (integrate_scan) {
    r.integrated = map_.integrate_near(scan, pose);
  } else {
    r.integrated.bad_pose = !pose.position_m.allFinite() || !std::isfinite(pose.yaw_rad);
  }
  if (r.integrated.bad_pose || !map_.cut(pose.position_m, occupancy, frame)) {
    r.status = MappingStatus::kBadInput;
    return r;
  }
  cells_dropped_ += r.integrated.cells_dropped;
  // A lost update this close may lie inside the frame (its half diagonal plus a cell).
  const OccupancyMapConfig& c = map_.config();
  const double reach = 0.5 * c.frame_size_m * std::sqrt(2.0) + c.resolution_m;
  if (r.integrated.cells_dropped > 0 && r.integrated.nearest_dropped_m <= reach) {
    r.status = MappingStatus::kMapFull;
  }
  return r;
}

bool MappingStage::finish_scan() noexcept {
  if (!map_.has_pending_rest()) return false;
  cells_dropped_ += map_.integrate_rest().cells_dropped;
  return true;
}

bool MappingStage::integrate(const LaserScan& scan, const Pose& pose) noexcept {
  const IntegrateResult r = map_.integrate(scan, pose);
  cells_dropped_ += r.cells_dropped;
  return !r.bad_pose;
}

uint8_t occupancy_map_value(const void* map, double x_m, double y_m) noexcept {
  return static_cast<const OccupancyMap*>(map)->value_at(x_m, y_m);
}

bool occupancy_map_bounds(const void* map, Eigen::Vector2d& lo_m, Eigen::Vector2d& hi_m) noexcept {
  const auto* m = static_cast<const OccupancyMap*>(map);
  int32_t lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
  if (!m->known_bounds(lo_x, lo_y, hi_x, hi_y)) return false;
  const double r = m->config().resolution_m;
  lo_m = m->config().origin_m + Eigen::Vector2d(lo_x, lo_y) * r;
  hi_m = m->config().origin_m + Eigen::Vector2d(hi_x + 1, hi_y + 1) * r;
  return true;
}

}  // namespace adit
