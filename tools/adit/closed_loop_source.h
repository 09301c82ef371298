#pragma once
// ClosedLoopSource: the executor's FrameSource for the real-time closed loop of `adit run`.
// Frame n is the simulated world at t = n * period (simulated time runs with the release
// clock, dropped frames included); the plan of each frame goes back to the vehicle from
// the A* thread through the driver's lock-free triple buffer. finished() may be polled
// from any thread (an atomic the release thread sets).
#include <atomic>

#include "runtime/frame_source.h"
#include "tools/adit/closed_loop.h"

namespace adit::cli {

class ClosedLoopSource final : public FrameSource {
 public:
  ClosedLoopSource(ClosedLoopDriver& driver, double period_s) : driver_(driver), period_s_(period_s) {}

  bool fill(FrameSlot& slot, int64_t /*release_ns*/, uint64_t frame) noexcept override {
    const bool ok = driver_.fill(slot, static_cast<double>(frame) * period_s_);
    if (driver_.finished()) finished_.store(true, std::memory_order_release);
    return ok;
  }
  void on_plan(const FrameSlot& slot) noexcept override { driver_.accept_plan(slot); }
  bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }

 private:
  ClosedLoopDriver& driver_;
  double period_s_;
  std::atomic<bool> finished_{false};
};

}  // namespace adit::cli
