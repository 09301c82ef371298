#ifdef ADIT_WITH_DDS
#include "tools/adit/dds_vehicle_source.h"

#include <algorithm>
#include <cmath>

#include "runtime/hold_point.h"
#include "stages/mapping.h"

namespace adit::cli {
namespace {

dds::PlannerState state_of(ExplorerMode mode) noexcept {
  switch (mode) {
    case ExplorerMode::kExplore: return dds::PlannerState::kExplore;
    case ExplorerMode::kReturn: return dds::PlannerState::kReturn;
    case ExplorerMode::kHome: return dds::PlannerState::kHome;
    case ExplorerMode::kDone: return dds::PlannerState::kDone;
  }
  return dds::PlannerState::kExplore;
}

}  // namespace

DdsVehicleSource::DdsVehicleSource(dds::VehicleLink& link, uint32_t max_path_points)
    : link_(link), plan_points_(std::max<uint32_t>(max_path_points, 1), Eigen::Vector3d::Zero()) {}

bool DdsVehicleSource::take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept {
  link_.set_frames(++releases_);
  return link_.take_latest(release_ns, stamp_ns, pose, scan);
}

bool DdsVehicleSource::take_unmapped(int64_t frame_stamp_ns, MapSample& out) noexcept {
  return link_.take_unmapped(frame_stamp_ns, out.stamp_ns, out.pose, out.scan);
}

void DdsVehicleSource::on_plan(const FrameSlot& slot) noexcept {
  const AstarStatus status = slot.astar.status;
  const bool usable = !slot.bad() && (status == AstarStatus::kFound || status == AstarStatus::kGoalMoved ||
                                      status == AstarStatus::kPartial);
  uint32_t count = 0;
  if (usable) {
    count = std::min<uint32_t>(slot.path.count, static_cast<uint32_t>(plan_points_.size()));
    for (uint32_t i = 0; i < count; ++i) plan_points_[i] = slot.frame.center_of(slot.path.voxels[i]);
  }
  Eigen::Vector3d hold = Eigen::Vector3d::Zero();
  const bool has_hold = !slot.bad() && clearest_hold(slot, hold);
  link_.set_plan(slot.frame_number, slot.scheduled_release_ns, slot.sample_stamp_ns, usable && count > 0,
                 plan_points_.data(), count, has_hold ? &hold : nullptr);
}

void DdsVehicleSource::on_explore(const ExploreOutcome& outcome) noexcept {
  link_.set_decision(state_of(outcome.mode), outcome.path_is_trail, outcome.path_m.data(), outcome.path_count);
  if (outcome.mode == ExplorerMode::kDone) done_.store(true, std::memory_order_release);
}

bool MapGridFiller::fill(dds::OccupancyGridBuffer& grid) noexcept {
  const OccupancyMap* map = map_.load(std::memory_order_acquire);
  if (map == nullptr || grid.cells.empty()) return false;
  Eigen::Vector2d lo, hi;
  if (!occupancy_map_bounds(map, lo, hi)) return false;
  // Coarsen by whole cells until the grid fits its buffer.
  const double base = map->config().resolution_m;
  const double cells_x = std::ceil((hi.x() - lo.x()) / base);
  const double cells_y = std::ceil((hi.y() - lo.y()) / base);
  const double capacity = static_cast<double>(grid.cells.size());
  const double k = std::max(1.0, std::ceil(std::sqrt(cells_x * cells_y / capacity)));
  const double res = base * k;
  auto w = static_cast<uint32_t>(std::ceil((hi.x() - lo.x()) / res));
  auto h = static_cast<uint32_t>(std::ceil((hi.y() - lo.y()) / res));
  while (static_cast<double>(w) * h > capacity) {  // rounding up may overshoot by a row
    h = h > 1 ? h - 1 : 1;
    if (static_cast<double>(w) * h > capacity) w = w > 1 ? w - 1 : 1;
  }
  grid.resolution_m = res;
  grid.origin_x_m = lo.x();
  grid.origin_y_m = lo.y();
  grid.width = w;
  grid.height = h;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const uint8_t v = map->value_at(lo.x() + (x + 0.5) * res, lo.y() + (y + 0.5) * res);
      grid.cells[static_cast<std::size_t>(y) * w + x] = v > 100 ? int8_t{-1} : static_cast<int8_t>(v);
    }
  }
  return true;
}

}  // namespace adit::cli
#endif  // ADIT_WITH_DDS
