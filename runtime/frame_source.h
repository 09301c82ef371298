#pragma once
// FrameSource: the one seam through which a frame's inputs enter the pipeline: a
// time-stamped pose and scan, nothing else (no map, no world). The built-in simulator
// (`--source sim`) is one; a DDS reader of a real vehicle's odometry and scans is another.
// The mapping stage builds the map from these samples alone.
#include <cstdint>

#include "memory/laser_scan.h"
#include "memory/pose.h"

namespace adit {

// A scan and the pose it was taken at, for the map alone (MapBacklog).
struct MapSample {
  int64_t stamp_ns = 0;
  Pose pose{};
  LaserScan scan{};
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // Called on the release thread once per released frame: copies the newest sample into
  // the slot's fields. stamp_ns: when pose and scan were taken (the source's clock, e.g.
  // CLOCK_MONOTONIC or simulated time; only differences are used). release_ns: the
  // scheduled release (CLOCK_MONOTONIC). Returns false when there is no usable sample (none
  // yet, or a stale one): the frame is bad, counted and skipped.
  // Must be noexcept, allocation-free, lock-free and quick (a copy): it runs on the
  // highest-priority thread.
  virtual bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose,
                           LaserScan& scan) noexcept = 0;

  // Every scan goes into the map, not only the newest: a scanner faster than the frame rate
  // (40 Hz against 10 Hz) gives scans that no frame takes. Called on the map stage's thread
  // before it integrates its frame's own scan (stamp frame_stamp_ns): copies into `out` the
  // oldest queued scan stamped before frame_stamp_ns and returns true, or returns false when
  // there is none (the frame's own scan is dropped from the queue then, and later ones
  // stay for the next frame). Same rules as take_latest(). The default has no backlog.
  virtual bool take_unmapped(int64_t /*frame_stamp_ns*/, MapSample& /*out*/) noexcept { return false; }
};

}  // namespace adit
