#pragma once
// MappingStage: the first stage of every frame. Integrates the frame's scan at its pose
// into the vehicle's own OccupancyMap (stages/occupancy_map.h) and cuts the local-map
// frame around the vehicle from that map. step() writes only the part of the scan the
// frame shows (OccupancyMap::integrate_near) before the cut; finish_scan(), called once the
// frame has been handed on, writes the rest (most of a 20 m beam lies outside the 5 m
// frame), so the frame does not wait for far cells it never reads. The map lives here, in
// the stage, for the whole run; other threads may read it (map(): the explorer's frontier
// search) while step() runs.
// Thread-safety: step() on one thread; noexcept, allocation-free.
#include <cstdint>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"
#include "memory/voxel_frame.h"
#include "stages/occupancy_map.h"

namespace adit {

enum class MappingStatus : uint8_t {
  kOk,
  kBadInput,       // non-finite pose or scan angles: nothing integrated, no frame
  kShapeMismatch,  // `occupancy` is not frame_shape(): nothing written
  kMapFull,        // the block pool is exhausted and an update within the frame was lost
};
const char* mapping_status_name(MappingStatus status) noexcept;

struct MappingResult {
  MappingStatus status = MappingStatus::kOk;
  IntegrateResult integrated{};
};

class MappingStage {
 public:
  // Errors: the map's (naming the field and value).
  static Expected<MappingStage> create(const OccupancyMapConfig& config);

  // Integrates the part of `scan` at `pose` within the frame (unless integrate_scan is
  // false: a scan already in the map), then cuts the frame around pose.position_m into
  // `occupancy` (0-100, 255 unknown; outside the height band 100) and sets `frame`.
  MappingResult step(const LaserScan& scan, const Pose& pose, GridView<uint8_t> occupancy,
                     VoxelFrame& frame, bool integrate_scan = true) noexcept;

  // Integrates the rest of the last scan step() took; true when there was any. Any later
  // step() or integrate() does it first if this was not called, so no update is ever lost.
  bool finish_scan() noexcept;

  // Integrates a scan into the map without cutting a frame (a scan no frame takes: see
  // FrameSource::take_unmapped). False when the pose or scan is not usable.
  bool integrate(const LaserScan& scan, const Pose& pose) noexcept;

  const OccupancyMap& map() const noexcept { return map_; }
  GridShape frame_shape() const noexcept { return map_.frame_shape(); }
  // Updates lost to an exhausted pool since start (this stage's thread; a statistic).
  uint64_t cells_dropped() const noexcept { return cells_dropped_; }

 private:
  explicit MappingStage(OccupancyMap m) : map_(std::move(m)) {}
  OccupancyMap map_;
  uint64_t cells_dropped_ = 0;
};

// The ExplorerMap / FrontierSearch readers of an OccupancyMap (context: the map): a cell's
// value, and the rectangle of its blocks in world metres (false when it has none).
uint8_t occupancy_map_value(const void* map, double x_m, double y_m) noexcept;
bool occupancy_map_bounds(const void* map, Eigen::Vector2d& lo_m, Eigen::Vector2d& hi_m) noexcept;

}  // namespace adit
