#pragma once
// Frame sources of `adit run` besides the closed loop: the scripted centreline flight
// (ScriptedVehicle, run by SimThreadSource) and CorruptingSource, for tests, soak runs and
// profiling.
#include <cstdint>

#include "runtime/frame_source.h"
#include "tools/adit/sim_vehicle.h"
#include "tools/sim/scripted_source.h"

namespace adit::cli {

struct FrameCorruption {
  uint32_t bad_scan_every = 0;  // 0 = never
  uint32_t bad_map_every = 0;   // 0 = never

  bool any() const noexcept { return bad_scan_every != 0 || bad_map_every != 0; }
  // Frames in [0, frames) that get corrupted (a frame hit by both counts once).
  uint64_t expected_bad(uint64_t frames) const noexcept;
};

// The scripted centreline flight as a SimVehicle (driven by SimThreadSource): the pose and
// scan at t, the route replayed from its start when it ends. It never finishes.
class ScriptedVehicle final : public SimVehicle {
 public:
  explicit ScriptedVehicle(sim::ScriptedSource& source) : source_(source) {}
  void advance_to(double /*t_s*/) noexcept override {}
  bool sense(double t_s, LaserScan& scan, Pose& pose) noexcept override;
  bool finished() const noexcept override { return false; }

 private:
  sim::ScriptedSource& source_;
};

// Wraps any source and corrupts samples on a schedule (counted over the frames the
// pipeline takes): every bad_scan_every-th gets a scan with too few beams (the end-point
// stage rejects it), every bad_map_every-th a non-finite pose (the mapping stage refuses to
// integrate it). The executor counts both as bad frames.
class CorruptingSource final : public FrameSource {
 public:
  CorruptingSource(FrameSource& inner, FrameCorruption corruption) : inner_(inner), corruption_(corruption) {}
  bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept override;

 private:
  FrameSource& inner_;
  FrameCorruption corruption_;
  uint64_t taken_ = 0;
};

}  // namespace adit::cli
