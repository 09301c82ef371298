#pragma once
// FrameSource: the one seam through which a frame's inputs enter the pipeline: a
// time-stamped pose and scan, nothing else (no map, no world). The built-in simulator
// (`--source sim`) is one; a DDS reader of a real vehicle's odometry and scans is another.
// The mapping stage builds the map from these samples alone.
#include <cstdint>

#include "memory/laser_scan.h"
#include "memory/pose.h"

namespace adit {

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
};

}  // namespace adit
