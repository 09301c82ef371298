#include "platform/vehicle/scan_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::vehicle {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// a in [0, 2 pi).
double wrap_positive(double a) noexcept {
  double w = std::fmod(a, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  return w;
}

float rep117_range(float r, double range_min_m, double range_max_m) noexcept {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  if (std::isnan(r)) return kNaN;
  if (std::isinf(r)) {
    if (r > 0.0f) return r;  // no return within range_max
    return static_cast<float>(range_min_m > 0.01 ? range_min_m : 0.01);  // too close: a hit
  }
  if (static_cast<double>(r) < range_min_m || static_cast<double>(r) > range_max_m) return kNaN;
  return r;
}

}  // namespace

void resample_to_model(const ScanGeometry& g, const float* ranges, double laser_yaw_rad,
                       LaserScan& out) noexcept {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  out.angle_min_rad = kModelAngleMinRad;
  out.angle_increment_rad = kModelIncrementRad;
  out.count = kModelBeams;
  const double span = g.angle_increment_rad * static_cast<double>(g.count - 1);
  const double half = 0.5 * g.angle_increment_rad + 1e-9;  // a boundary beam counts as covered
  for (uint32_t j = 0; j < kModelBeams; ++j) {
    // The model beam's angle in the laser's frame, measured from angle_min, in [0, 2 pi).
    const double model = kModelAngleMinRad + static_cast<double>(j) * kModelIncrementRad;
    const double from_min = wrap_positive(model - laser_yaw_rad - g.angle_min_rad);
    double index = -1.0;
    if (from_min <= span + half) {
      index = std::min(std::floor(from_min / g.angle_increment_rad + 0.5), static_cast<double>(g.count - 1));
    } else if (kTwoPi - from_min <= half) {
      index = 0.0;  // just before angle_min, within half an increment
    }
    if (index < 0.0 || index >= static_cast<double>(g.count)) {
      out.ranges_m[j] = kNaN;
      continue;
    }
    out.ranges_m[j] = rep117_range(ranges[static_cast<uint32_t>(index)], g.range_min_m, g.range_max_m);
  }
}

uint32_t valid_beams(const LaserScan& scan) noexcept {
  uint32_t n = 0;
  for (uint32_t i = 0; i < scan.count && i < kMaxScanBeams; ++i) {
    const float r = scan.ranges_m[i];
    if ((std::isfinite(r) && r > 0.0f) || (std::isinf(r) && r > 0.0f)) ++n;
  }
  return n;
}

}  // namespace adit::vehicle
