#pragma once
// SimThreadSource: a simulated vehicle as the real-time pipeline's FrameSource. The vehicle
// runs on its own thread (adit-sim, normal priority on the non-RT core), as a real vehicle
// runs beside the planner: physics every physics_period_s on an absolute schedule, and a
// time-stamped pose and scan (CLOCK_MONOTONIC) every scan_period_s into a latest-value
// buffer. The release thread's take_latest() only copies the newest sample out. So
// the simulator's cost never lands on the release thread or the frame stages.
// Thread-safety: start()/stop() from the controlling thread; take_latest() from the release
// thread; finished() from any thread.
#include <atomic>
#include <cstdint>
#include <memory>

#include "memory/expected.h"
#include "memory/latest_value.h"
#include "platform/rt/rt_thread.h"
#include "runtime/frame_source.h"
#include "tools/adit/sim_vehicle.h"

namespace adit::cli {

struct SimThreadConfig {
  double physics_period_s = 0.01;
  double scan_period_s = 0.1;   // 10 Hz, as the release
  rt::ThreadConfig thread{"adit-sim", 0, rt::SchedPolicy::kOther, 0};
};

class SimThreadSource final : public FrameSource {
 public:
  SimThreadSource(SimVehicle& vehicle, SimThreadConfig config);
  ~SimThreadSource() override;  // stop()
  SimThreadSource(const SimThreadSource&) = delete;
  SimThreadSource& operator=(const SimThreadSource&) = delete;

  // Starts the vehicle thread; it publishes its first sample at once.
  Status start();
  void stop();

  bool take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept override;
  // The vehicle has nothing more to fly (set by the vehicle thread).
  bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }
  // Samples published so far.
  uint64_t samples() const noexcept { return samples_.published(); }

 private:
  struct Sample {
    int64_t stamp_ns = 0;
    Pose pose{};
    LaserScan scan{};
  };
  void loop() noexcept;

  SimVehicle& vehicle_;
  SimThreadConfig config_;
  LatestValue<Sample> samples_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  bool started_ = false;
  rt::RtThread thread_;
};

}  // namespace adit::cli
