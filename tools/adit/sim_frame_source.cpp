#include "tools/adit/sim_frame_source.h"

#include <cmath>

namespace adit::cli {
namespace {
bool hits(uint32_t every, uint64_t frame) noexcept { return every != 0 && (frame + 1) % every == 0; }
}  // namespace

uint64_t FrameCorruption::expected_bad(uint64_t frames) const noexcept {
  uint64_t n = 0;
  for (uint64_t f = 0; f < frames; ++f) {
    if (hits(bad_scan_every, f) || hits(bad_map_every, f)) ++n;
  }
  return n;
}

bool ScriptedVehicle::sense(double t_s, LaserScan& scan, Pose& pose) noexcept {
  const double duration = source_.duration_s();
  const double t = duration > 0.0 ? std::fmod(t_s, duration) : t_s;
  return source_.sample(t, scan, pose);
}

bool CorruptingSource::take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose,
                                   LaserScan& scan) noexcept {
  if (!inner_.take_latest(release_ns, stamp_ns, pose, scan)) return false;
  const uint64_t frame = taken_++;
  if (hits(corruption_.bad_scan_every, frame)) scan.count = 7;  // fewer beams than samples
  if (hits(corruption_.bad_map_every, frame)) pose.position_m.x() = std::nan("");
  return true;
}

}  // namespace adit::cli
