#pragma once
// PlanSink: where the pipeline's results go: the vehicle (the simulator's, or a DDS writer
// of setpoints). Plans come from the A* thread, the explorer's decisions from the
// explorer's thread; both are noexcept, allocation-free and lock-free (hand them over
// through a latest-value buffer, memory/latest_value.h).
#include "runtime/explore_step.h"
#include "runtime/frame_slot.h"

namespace adit {

class PlanSink {
 public:
  virtual ~PlanSink() = default;
  // A* thread, once per frame after A* (bad frames too: slot.bad()), in frame order. The
  // slot is read-only and must not be kept.
  virtual void on_plan(const FrameSlot& slot) noexcept = 0;
  // Explorer thread (or the serial loop), after each explorer step.
  virtual void on_explore(const ExploreOutcome& /*outcome*/) noexcept {}
};

}  // namespace adit
