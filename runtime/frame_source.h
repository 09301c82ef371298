#pragma once
// FrameSource: where the release thread gets each frame's inputs (the simulator in
// `adit run`, a test source in tests, a real map later).
#include <cstdint>

#include "runtime/frame_slot.h"

namespace adit {

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // Called on the release thread once per released frame, in order. Writes slot.pose,
  // slot.frame (origin, resolution, shape), the occupancy grid (call
  // slot.set_shape(frame.shape) before writing it) and slot.scan. Everything else in the
  // slot belongs to the executor.
  // release_ns: scheduled release time (CLOCK_MONOTONIC); frame: 0-based release count
  // (it counts dropped frames too, so frame * period is the time since start).
  // Returns false for a bad frame (counted and skipped by the executor).
  // Must be noexcept, allocation-free and lock-free: it runs on a real-time thread.
  virtual bool fill(FrameSlot& slot, int64_t release_ns, uint64_t frame) noexcept = 0;

  // Called on the A* thread once a good frame has been planned (slot.astar, slot.path and
  // slot.endpoint are final), in frame order: the closed loop hands the plan to the
  // vehicle here. Same rules as fill(): noexcept, allocation-free, lock-free. The slot is
  // read-only and must not be kept. Default: nothing.
  virtual void on_plan(const FrameSlot& /*slot*/) noexcept {}
};

}  // namespace adit
