#pragma once
// Frame sources of `adit run` besides the closed loop:
//   SimFrameSource: the simulator's ScriptedSource (tools/sim): frame n is the world at
//     t = n * period, the route replayed from its start when it ends.
//   CorruptingSource: wraps any source and corrupts frames on a schedule, for tests, soak
//     runs and profiling: every `bad_scan_every`-th frame gets a scan with too few beams
//     (the end-point stage rejects it), every `bad_map_every`-th frame an occupancy value of
//     150 (the threshold stage rejects it). The executor counts both as bad frames.
#include <cstdint>

#include "runtime/frame_source.h"
#include "tools/sim/scripted_source.h"

namespace adit::cli {

struct FrameCorruption {
  uint32_t bad_scan_every = 0;  // 0 = never
  uint32_t bad_map_every = 0;   // 0 = never

  bool any() const noexcept { return bad_scan_every != 0 || bad_map_every != 0; }
  // Frames in [0, frames) that get corrupted (a frame hit by both counts once).
  uint64_t expected_bad(uint64_t frames) const noexcept;
};

class SimFrameSource final : public FrameSource {
 public:
  SimFrameSource(sim::ScriptedSource& source, double period_s) : source_(source), period_s_(period_s) {}
  bool fill(FrameSlot& slot, int64_t release_ns, uint64_t frame) noexcept override;

 private:
  sim::ScriptedSource& source_;
  double period_s_;
};

class CorruptingSource final : public FrameSource {
 public:
  CorruptingSource(FrameSource& inner, FrameCorruption corruption) : inner_(inner), corruption_(corruption) {}
  bool fill(FrameSlot& slot, int64_t release_ns, uint64_t frame) noexcept override;
  void on_plan(const FrameSlot& slot) noexcept override { inner_.on_plan(slot); }

 private:
  FrameSource& inner_;
  FrameCorruption corruption_;
};

}  // namespace adit::cli
