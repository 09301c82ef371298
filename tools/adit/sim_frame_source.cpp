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

bool SimFrameSource::fill(FrameSlot& slot, int64_t /*release_ns*/, uint64_t frame) noexcept {
  if (!slot.set_shape(source_.frame_shape())) return false;
  const double duration = source_.duration_s();
  double t = static_cast<double>(frame) * period_s_;
  if (duration > 0.0) t = std::fmod(t, duration);
  return source_.next(t, slot.occupancy.view(), slot.frame, slot.scan, slot.pose);
}

bool CorruptingSource::fill(FrameSlot& slot, int64_t release_ns, uint64_t frame) noexcept {
  if (!inner_.fill(slot, release_ns, frame)) return false;
  if (hits(corruption_.bad_scan_every, frame)) slot.scan.count = 7;    // fewer beams than samples
  if (hits(corruption_.bad_map_every, frame)) slot.occupancy[0] = 150;  // not 0-100 nor 255
  return true;
}

}  // namespace adit::cli
