#pragma once
// Scanner: the simulated 2D rotating laser scanner. Beam i points at
// angle_min + i * increment in the body frame (ROS convention, CCW positive), with
// angle_min = -fov/2 and increment = fov / beams. Each beam is cast from the vehicle's
// (x, y) at the vehicle's height z against the ground truth by exact grid traversal
// (Amanatides-Woo): the range is the distance to the boundary of the first cell that is
// rock at height z (or outside the world). No hit within max_range_m -> +inf.
// Optional Gaussian noise (seeded) is added to finite ranges.
#include <cstdint>
#include <random>
#include <vector>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct ScannerConfig {
  uint32_t beams = 1440;                // 1..kMaxScanBeams
  double fov_deg = 240.0;               // (0, 360]
  double max_range_m = 20.0;            // > 0
  double range_noise_stddev_m = 0.0;    // >= 0; 0 = exact ranges
  uint64_t noise_seed = 1;
};

class Scanner {
 public:
  // Validates the fields above (naming field and value) and precomputes the beam table.
  static Expected<Scanner> create(const ScannerConfig& config);

  // Fills `out` (angles, count, ranges). No allocation. Not const: it advances the noise
  // generator. Thread-safety: one thread per Scanner.
  void scan(const World& world, const Pose& pose, LaserScan& out) noexcept;

  // One exact ray from (x, y) at height z along the unit direction (dx, dy): distance in
  // metres to the first rock cell's boundary, 0 when (x, y, z) is itself in rock, +inf
  // beyond max_range_m.
  static double cast_ray(const World& world, double x_m, double y_m, double z_m, double dx,
                         double dy, double max_range_m) noexcept;

  const ScannerConfig& config() const noexcept { return config_; }
  double angle_min_rad() const noexcept { return angle_min_rad_; }
  double angle_increment_rad() const noexcept { return angle_increment_rad_; }

 private:
  explicit Scanner(const ScannerConfig& config) : config_(config), rng_(config.noise_seed) {}
  ScannerConfig config_;
  double angle_min_rad_ = 0.0;
  double angle_increment_rad_ = 0.0;
  std::vector<double> cos_;  // per beam, body frame
  std::vector<double> sin_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace adit::sim
