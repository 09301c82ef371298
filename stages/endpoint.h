#pragma once
// End-point selection (paper Eq. 1-2, Algorithm 1 FindEndPoint) and its low-pass filter.
//
// K samples at raw beam indices 0, s, 2s, ... with stride s = N / K. For sample k with range r:
//   S_k = l        if r is +inf (no return)
//   S_k = l - 1    if l - 1 <= r <= l_max
//   S_k = r        otherwise (a finite r > l_max keeps its value, as written in the paper)
// Candidates: S_k >= l - 1. The end-point is the candidate with the largest k, at
// (x, y) + S_k (cos(yaw + a_k), sin(yaw + a_k)), a_k the beam's own angle from the scan.
// NaN or non-positive ranges are invalid beams, never candidates.
#include <cstdint>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"

namespace adit {

struct EndpointConfig {
  uint32_t samples = 48;               // K
  double horizon_m = 5.0;              // l, the planning range
  double max_range_m = 15.0;           // l_max
  double lpf_time_constant_s = 0.2;    // first-order low-pass on the end-point; 0 = off
};

enum class EndpointStatus : uint8_t {
  kOk,
  kNoCandidate,   // dead end: no sample reaches l - 1
  kBadScan,       // fewer beams than samples, count > capacity, or non-finite angles
  kBadPose,       // non-finite pose
};

struct EndpointResult {
  EndpointStatus status = EndpointStatus::kNoCandidate;
  int32_t sample_index = -1;                          // k of the chosen sample
  int32_t beam_index = -1;                            // raw beam index k * stride
  double selected_range_m = 0.0;                      // S_k
  Eigen::Vector2d raw_m = Eigen::Vector2d::Zero();     // world point before the filter
  Eigen::Vector2d filtered_m = Eigen::Vector2d::Zero(); // after the low-pass filter
};

class EndpointStage {
 public:
  // Validates: samples >= 1, 1 <= horizon_m <= max_range_m, time constant >= 0, all finite.
  static Expected<EndpointStage> create(const EndpointConfig& config);

  // dt_s: time since the previous step (for the filter). The filter state resets on the
  // first step, after reset(), and when the previous step had no end-point (any status
  // other than kOk). A reset step outputs filtered_m = raw_m; so does a step with a
  // non-finite or negative dt_s, which restarts the filter from the raw point.
  // Filter: filtered += alpha (raw - filtered), alpha = dt / (tau + dt); tau = 0: raw.
  // kBadScan: count < samples, count > kMaxScanBeams, non-finite angle_min/increment.
  // kBadPose: any non-finite position component or yaw.
  // Thread-safety: not reentrant (filter state). No allocation.
  EndpointResult step(const LaserScan& scan, const Pose& pose, double dt_s) noexcept;

  void reset() noexcept { has_filtered_ = false; }
  const EndpointConfig& config() const noexcept { return config_; }

 private:
  explicit EndpointStage(const EndpointConfig& config) : config_(config) {}
  EndpointConfig config_;
  bool has_filtered_ = false;
  Eigen::Vector2d filtered_m_ = Eigen::Vector2d::Zero();
};

}  // namespace adit
