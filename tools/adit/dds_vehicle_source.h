#pragma once
// Built with DDS only (ADIT_WITH_DDS).
// DdsVehicleSource: a real vehicle on DDS (platform/dds/vehicle_link.h) as the pipeline's
// FrameSource and PlanSink (adit run --source dds). It only translates: the link's
// checked samples into frames and the map's backlog, the A* thread's voxel path into world
// points, the explorer's mode into the status state, and the vehicle's own map
// (stages/occupancy_map.h) into the OccupancyGrid the link publishes for RViz.
// Thread-safety: as FrameSource / PlanSink / OccupancyGridSource (each method on the one
// thread its interface names); done() from any thread.
#include <atomic>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "platform/dds/vehicle_link.h"
#include "runtime/frame_source.h"
#include "runtime/plan_sink.h"
#include "stages/occupancy_map.h"

namespace adit::cli {

// The vehicle's map as the link's OccupancyGrid (its output thread, once a second).
class MapGridFiller final : public dds::OccupancyGridSource {
 public:
  // The map to publish (the executor's, once created); null: none yet.
  void set_map(const OccupancyMap* map) noexcept { map_.store(map, std::memory_order_release); }
  bool fill(dds::OccupancyGridBuffer& grid) noexcept override;

 private:
  std::atomic<const OccupancyMap*> map_{nullptr};
};

class DdsVehicleSource final : public FrameSource, public PlanSink {
 public:
  // link is borrowed; max_path_points sizes the plan buffer (start-up allocation).
  DdsVehicleSource(dds::VehicleLink& link, uint32_t max_path_points);

  bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept override;
  bool take_unmapped(int64_t frame_stamp_ns, MapSample& out) noexcept override;
  void on_plan(const FrameSlot& slot) noexcept override;
  void on_explore(const ExploreOutcome& outcome) noexcept override;

  // The explorer said DONE (the vehicle is home and the exploration over).
  bool done() const noexcept { return done_.load(std::memory_order_acquire); }

 private:
  dds::VehicleLink& link_;
  std::vector<Eigen::Vector3d> plan_points_;  // A* thread
  std::atomic<bool> done_{false};
  uint64_t releases_ = 0;  // release thread
};

}  // namespace adit::cli
