#include "stages/endpoint.h"

#include <cmath>
#include <string>

namespace adit {
namespace {

bool finite(double v) noexcept { return std::isfinite(v); }

}  // namespace

Expected<EndpointStage> EndpointStage::create(const EndpointConfig& config) {
  if (config.samples < 1 || config.samples > kMaxScanBeams) {
    return make_error("endpoint.samples = " + std::to_string(config.samples) + ": must be in 1.." +
                      std::to_string(kMaxScanBeams));
  }
  if (!finite(config.horizon_m) || config.horizon_m < 1.0) {
    // l - 1 is the candidate threshold; below 1 m it would admit zero or negative ranges.
    return make_error("endpoint.horizon_m = " + std::to_string(config.horizon_m) +
                      ": must be finite and >= 1");
  }
  if (!finite(config.max_range_m) || config.max_range_m < config.horizon_m) {
    return make_error("endpoint.max_range_m = " + std::to_string(config.max_range_m) +
                      ": must be finite and >= horizon_m (" + std::to_string(config.horizon_m) + ")");
  }
  if (!finite(config.lpf_time_constant_s) || config.lpf_time_constant_s < 0.0) {
    return make_error("endpoint.lpf_time_constant_s = " +
                      std::to_string(config.lpf_time_constant_s) + ": must be finite and >= 0");
  }
  return EndpointStage(config);
}

EndpointResult EndpointStage::step(const LaserScan& scan, const Pose& pose, double dt_s) noexcept {
  EndpointResult result;
  const uint32_t samples = config_.samples;
  if (!finite(pose.position_m.x()) || !finite(pose.position_m.y()) ||
      !finite(pose.position_m.z()) || !finite(pose.yaw_rad)) {
    has_filtered_ = false;
    result.status = EndpointStatus::kBadPose;
    return result;
  }
  if (scan.count < samples || scan.count > kMaxScanBeams || !finite(scan.angle_min_rad) ||
      !finite(scan.angle_increment_rad)) {
    has_filtered_ = false;
    result.status = EndpointStatus::kBadScan;
    return result;
  }

  // Eq. 1 per sample, scanning from the highest k down: the first candidate found is the
  // answer (Algorithm 1 takes the maximum index of the candidate set).
  const uint32_t stride = scan.count / samples;
  const double l = config_.horizon_m;
  const double l_minus_1 = l - 1.0;
  const double l_max = config_.max_range_m;
  for (uint32_t k = samples; k-- > 0;) {
    const uint32_t beam = k * stride;
    const double r = static_cast<double>(scan.ranges_m[beam]);
    // NaN fails every comparison; "!(r > 0)" rejects NaN, zero, negatives and -inf.
    if (!(r > 0.0)) continue;
    double s = r;
    if (std::isinf(r)) {
      s = l;
    } else if (r >= l_minus_1 && r <= l_max) {
      s = l_minus_1;
    }
    // The last branch of Eq. 1 keeps a finite r > l_max as is: such a beam is a candidate
    // and its end-point lies beyond the horizon (the planner projects it onto the frame).
    if (!(s >= l_minus_1)) continue;
    const double angle = pose.yaw_rad + scan.angle_min_rad +
                         static_cast<double>(beam) * scan.angle_increment_rad;
    result.status = EndpointStatus::kOk;
    result.sample_index = static_cast<int32_t>(k);
    result.beam_index = static_cast<int32_t>(beam);
    result.selected_range_m = s;
    result.raw_m = Eigen::Vector2d(pose.position_m.x() + s * std::cos(angle),
                                   pose.position_m.y() + s * std::sin(angle));
    break;
  }
  if (result.status != EndpointStatus::kOk) {
    has_filtered_ = false;
    result.status = EndpointStatus::kNoCandidate;
    return result;
  }

  // First-order low-pass, y += alpha (x - y) with alpha = dt / (tau + dt): the discrete
  // form of tau dy/dt = x - y. A non-finite or negative dt cannot be integrated, so the
  // filter restarts from the raw point, like after a reset.
  const double tau = config_.lpf_time_constant_s;
  if (tau == 0.0 || !has_filtered_ || !finite(dt_s) || dt_s < 0.0) {
    filtered_m_ = result.raw_m;
    has_filtered_ = tau != 0.0;
  } else {
    const double alpha = dt_s / (tau + dt_s);
    filtered_m_ += alpha * (result.raw_m - filtered_m_);
  }
  result.filtered_m = filtered_m_;
  return result;
}

}  // namespace adit
