#pragma once
// FrameSlot: everything one frame needs on its way through the pipeline, allocated once
// for the config's maximum shape (grids, path buffer) and reused by sequence number
// through the FrameRing. It lives in runtime/ (not memory/) because it holds stage
// results. Thread-safety: owned by one thread at a time, as the ring's cursors say.
#include <array>
#include <cstdint>
#include <memory>

#include "memory/grid.h"
#include "memory/laser_scan.h"
#include "memory/path.h"
#include "memory/pose.h"
#include "memory/stage_table.h"
#include "memory/telemetry_event.h"
#include "memory/voxel_frame.h"
#include "stages/astar.h"
#include "stages/endpoint.h"
#include "stages/mapping.h"

namespace adit {

// FrameSlot::flags bits.
inline constexpr uint8_t kFrameBad = 1;   // bad input: counted and skipped downstream
inline constexpr uint8_t kFrameLate = 2;  // finished after its deadline (a miss)

// Why a frame is bad (the first reason found).
enum class BadReason : uint8_t { kNone, kSource, kShape, kThreshold, kEsdt, kEndpoint, kMap };

struct FrameSlot {
  uint64_t seq = 0;             // ring sequence (counts only released frames)
  uint64_t frame_number = 0;    // release count (counts dropped frames too)
  int64_t scheduled_release_ns = 0;
  int64_t actual_release_ns = 0;
  uint8_t flags = 0;
  BadReason bad_reason = BadReason::kNone;

  // Inputs, taken by the release thread: the FrameSource's newest time-stamped sample,
  // and the explorer's newest goal.
  int64_t sample_stamp_ns = 0;  // when pose and scan were taken (the source's clock)
  Pose pose{};
  LaserScan scan{};
  // Exploration: when set, A* plans to goal_override_m (world, metres; projected onto the
  // frame like an end-point) instead of the end-point stage's point.
  bool goal_override = false;
  Eigen::Vector3d goal_override_m = Eigen::Vector3d::Zero();

  // Stage outputs.
  MappingResult mapping{};      // map: the scan integrated, the frame cut
  VoxelFrame frame{};           // map: where the grids sit in the world
  Grid<uint8_t> occupancy;      // map: 0-100, 255 unknown
  Grid<uint8_t> occupied;       // threshold
  Grid<float> esdf_m;           // ESDT
  EndpointResult endpoint{};    // end-point
  Index3 start{};               // A* start (vehicle voxel) and goal (projected end-point)
  Index3 goal{};
  std::unique_ptr<Index3[]> path_storage;
  PathView path{};              // into path_storage
  AstarResult astar{};

  // Per frame stage (index = pipeline position, memory/stage_table.h): CLOCK_MONOTONIC
  // start/end and the stage's status enum.
  std::array<int64_t, kFrameStageCount> stage_start_ns{};
  std::array<int64_t, kFrameStageCount> stage_end_ns{};
  std::array<uint8_t, kFrameStageCount> stage_status{};

  FrameSlot() = default;
  // Start-up only: allocates the grids for `max_shape` and `path_capacity` path voxels.
  FrameSlot(GridShape max_shape, uint32_t path_capacity)
      : occupancy(max_shape), occupied(max_shape), esdf_m(max_shape),
        path_storage(new Index3[path_capacity]()), path{path_storage.get(), path_capacity, 0} {}
  FrameSlot(FrameSlot&&) noexcept = default;
  FrameSlot& operator=(FrameSlot&&) noexcept = default;

  bool bad() const noexcept { return (flags & kFrameBad) != 0; }
  // Clears every per-frame field before the frame is filled again (grids keep their
  // storage; the stages overwrite them).
  void reset(uint64_t sequence, uint64_t release_count, int64_t scheduled_ns, int64_t actual_ns) noexcept {
    seq = sequence;
    frame_number = release_count;
    scheduled_release_ns = scheduled_ns;
    actual_release_ns = actual_ns;
    sample_stamp_ns = 0;  // set by the source; 0 when it gave no sample
    flags = 0;
    bad_reason = BadReason::kNone;
    goal_override = false;
    mapping = MappingResult{};
    endpoint = EndpointResult{};
    astar = AstarResult{};
    path.count = 0;
    stage_start_ns.fill(0);
    stage_end_ns.fill(0);
    stage_status.fill(0);
  }
  void mark_bad(BadReason why) noexcept {
    if (!bad()) bad_reason = why;
    flags = static_cast<uint8_t>(flags | kFrameBad);
  }

  // Sets the frame shape of all three grids (frame.shape too). False, changing
  // nothing, when it does not fit the capacity on every axis.
  bool set_shape(GridShape shape) noexcept {
    if (shape.empty() || !shape.fits_in(occupancy.capacity())) return false;
    occupancy.reshape(shape);
    occupied.reshape(shape);
    esdf_m.reshape(shape);
    frame.shape = shape;
    return true;
  }
};

}  // namespace adit
