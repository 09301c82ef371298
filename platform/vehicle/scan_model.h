#pragma once
// ScanModel: the paper's scanner (1440 beams over 240 degrees, beam i at
// -120 deg + i * 1/6 deg in the vehicle frame, CCW positive), and the mapping of any ROS
// LaserScan geometry onto it (a Hokuyo UST-20LX gives 1081 beams over 270 deg; a 360-deg
// scanner gives wrap-around beams). Each model beam takes the input beam nearest in angle
// (angles compared modulo 2 pi); a model beam no input beam covers (farther than half an
// input increment outside [angle_min, angle_min + (n - 1) increment]) is invalid (NaN).
// Ranges follow REP 117: +inf is "no return within range_max" (kept +inf), -inf "closer
// than range_min" (a hit at range_min, or at 1 cm when range_min is 0), NaN and finite
// values outside [range_min, range_max] are invalid (NaN). A laser yaw offset (the laser
// frame's yaw in the vehicle's frame, rad) turns the input angles into the vehicle's.
// Thread-safety: pure functions. No allocation.
#include <cstdint>

#include "memory/laser_scan.h"

namespace adit::vehicle {

inline constexpr uint32_t kModelBeams = 1440;
inline constexpr double kModelFovRad = 240.0 * 3.14159265358979323846 / 180.0;
inline constexpr double kModelAngleMinRad = -0.5 * kModelFovRad;
inline constexpr double kModelIncrementRad = kModelFovRad / kModelBeams;

// The geometry of an input scan, as sensor_msgs/LaserScan gives it.
struct ScanGeometry {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;  // > 0 (checked by check_scan, input_check.h)
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  uint32_t count = 0;                // ranges in the input
};

// Fills `out` with the model scan (count kModelBeams, the model's angles). `ranges` has
// geometry.count values. The geometry must have passed check_scan().
void resample_to_model(const ScanGeometry& geometry, const float* ranges, double laser_yaw_rad,
                       LaserScan& out) noexcept;

// Beams of `out` that carry a finite range or +inf (the rest are invalid).
uint32_t valid_beams(const LaserScan& scan) noexcept;

}  // namespace adit::vehicle
