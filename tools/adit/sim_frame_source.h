#pragma once
// SimFrameSource: the executor's FrameSource on top of the simulator's ScriptedSource
// (tools/sim): frame n is the world at t = n * period, the route replayed from its start
// when it ends. For tests, soak runs and profiling it can corrupt frames on a schedule:
// every `bad_scan_every`-th frame gets a scan with too few beams (the end-point stage
// rejects it), every `bad_map_every`-th frame an occupancy value of 150 (the threshold
// stage rejects it). Both are counted by the executor as bad frames.
#include <cstdint>

#include "runtime/frame_source.h"
#include "tools/sim/scripted_source.h"

namespace adit::cli {

struct FrameCorruption {
  uint32_t bad_scan_every = 0;  // 0 = never
  uint32_t bad_map_every = 0;   // 0 = never

  // Frames in [0, frames) that get corrupted (a frame hit by both counts once).
  uint64_t expected_bad(uint64_t frames) const noexcept;
};

class SimFrameSource final : public FrameSource {
 public:
  SimFrameSource(sim::ScriptedSource& source, double period_s, FrameCorruption corruption)
      : source_(source), period_s_(period_s), corruption_(corruption) {}

  bool fill(FrameSlot& slot, int64_t release_ns, uint64_t frame) noexcept override;

 private:
  sim::ScriptedSource& source_;
  double period_s_;
  FrameCorruption corruption_;
};

}  // namespace adit::cli
