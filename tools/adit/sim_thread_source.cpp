#include "tools/adit/sim_thread_source.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "platform/rt/clock.h"

namespace adit::cli {

SimThreadSource::SimThreadSource(SimVehicle& vehicle, SimThreadConfig config)
    : vehicle_(vehicle), config_(std::move(config)) {}

SimThreadSource::~SimThreadSource() { stop(); }

Status SimThreadSource::start() {
  if (started_) return make_error("sim source: started twice");
  if (!(config_.physics_period_s > 0.0 && config_.scan_period_s >= config_.physics_period_s)) {
    return make_error("sim source: physics_period_s must be > 0 and <= scan_period_s");
  }
  started_ = true;
  return thread_.start(config_.thread, [this] { loop(); });
}

void SimThreadSource::stop() {
  if (!started_) return;
  stop_.store(true, std::memory_order_relaxed);
  thread_.join();
  started_ = false;
}

void SimThreadSource::loop() noexcept {
  const auto physics_ns = static_cast<int64_t>(std::llround(config_.physics_period_s * 1e9));
  const auto ticks_per_scan =
      std::max<int64_t>(1, std::llround(config_.scan_period_s / config_.physics_period_s));
  const int64_t t0 = rt::now_ns();
  for (int64_t k = 0; !stop_.load(std::memory_order_relaxed); ++k) {
    rt::sleep_until_ns(t0 + k * physics_ns);
    const double t_s = static_cast<double>(k) * config_.physics_period_s;
    vehicle_.advance_to(t_s);
    if (k % ticks_per_scan == 0) {
      Sample& s = samples_.back();
      if (vehicle_.sense(t_s, s.scan, s.pose)) {
        s.stamp_ns = rt::now_ns();
        samples_.publish();
      }
    }
    if (vehicle_.finished()) finished_.store(true, std::memory_order_release);
  }
}

bool SimThreadSource::take_latest(int64_t /*release_ns*/, int64_t& stamp_ns, Pose& pose,
                                  LaserScan& scan) noexcept {
  samples_.take();
  if (!samples_.has_value()) return false;
  const Sample& s = samples_.front();
  stamp_ns = s.stamp_ns;
  pose = s.pose;
  scan.angle_min_rad = s.scan.angle_min_rad;
  scan.angle_increment_rad = s.scan.angle_increment_rad;
  scan.count = std::min(s.scan.count, kMaxScanBeams);
  std::copy_n(s.scan.ranges_m.begin(), scan.count, scan.ranges_m.begin());
  return true;
}

}  // namespace adit::cli
