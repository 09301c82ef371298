#include "tools/sim/scanner.h"

#include <cmath>
#include <limits>
#include <string>

namespace adit::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

inline bool rock_at(const World& w, int32_t ix, int32_t iy, double z) noexcept {
  if (!w.cell_free(ix, iy)) return true;
  const Band& b = w.band_of(ix, iy);
  return z < static_cast<double>(b.floor_m) || z >= static_cast<double>(b.ceiling_m);
}
}  // namespace

Expected<Scanner> Scanner::create(const ScannerConfig& config) {
  auto bad = [](const char* field, double v, const char* want) {
    return make_error(std::string("scanner: ") + field + " = " + std::to_string(v) +
                      " is out of range (" + want + ")");
  };
  if (config.beams < 1 || config.beams > kMaxScanBeams)
    return bad("beams", config.beams, "1..4096");
  if (!(config.fov_deg > 0.0 && config.fov_deg <= 360.0))
    return bad("fov_deg", config.fov_deg, "(0, 360]");
  if (!(config.max_range_m > 0.0 && std::isfinite(config.max_range_m)))
    return bad("max_range_m", config.max_range_m, "> 0");
  if (!(config.range_noise_stddev_m >= 0.0 && std::isfinite(config.range_noise_stddev_m)))
    return bad("range_noise_stddev_m", config.range_noise_stddev_m, ">= 0");
  Scanner s(config);
  const double fov = config.fov_deg * kPi / 180.0;
  s.angle_min_rad_ = -0.5 * fov;
  s.angle_increment_rad_ = fov / config.beams;
  s.cos_.resize(config.beams);
  s.sin_.resize(config.beams);
  for (uint32_t i = 0; i < config.beams; ++i) {
    const double a = s.angle_min_rad_ + i * s.angle_increment_rad_;
    s.cos_[i] = std::cos(a);
    s.sin_[i] = std::sin(a);
  }
  return s;
}

double Scanner::cast_ray(const World& w, double x_m, double y_m, double z_m, double dx,
                         double dy, double max_range_m) noexcept {
  const double res = w.resolution_m();
  int32_t ix = w.cell_x(x_m);
  int32_t iy = w.cell_y(y_m);
  if (rock_at(w, ix, iy, z_m)) return 0.0;
  // Position inside the grid in cell units, then the classic DDA parameters in metres.
  const double gx = (x_m - w.origin_m().x()) / res;
  const double gy = (y_m - w.origin_m().y()) / res;
  const int32_t step_x = dx > 0.0 ? 1 : -1;
  const int32_t step_y = dy > 0.0 ? 1 : -1;
  const double t_delta_x = dx != 0.0 ? res / std::abs(dx) : kInf;
  const double t_delta_y = dy != 0.0 ? res / std::abs(dy) : kInf;
  double t_max_x = dx != 0.0 ? ((dx > 0.0 ? ix + 1.0 - gx : gx - ix) * res) / std::abs(dx) : kInf;
  double t_max_y = dy != 0.0 ? ((dy > 0.0 ? iy + 1.0 - gy : gy - iy) * res) / std::abs(dy) : kInf;
  for (;;) {
    double t_enter;
    if (t_max_x < t_max_y) {
      t_enter = t_max_x;
      t_max_x += t_delta_x;
      ix += step_x;
    } else {
      t_enter = t_max_y;
      t_max_y += t_delta_y;
      iy += step_y;
    }
    if (t_enter > max_range_m) return kInf;
    if (rock_at(w, ix, iy, z_m)) return t_enter;
  }
}

void Scanner::scan(const World& world, const Pose& pose, LaserScan& out) noexcept {
  out.angle_min_rad = angle_min_rad_;
  out.angle_increment_rad = angle_increment_rad_;
  out.count = config_.beams;
  const double c = std::cos(pose.yaw_rad);
  const double s = std::sin(pose.yaw_rad);
  const double x = pose.position_m.x();
  const double y = pose.position_m.y();
  const double z = pose.position_m.z();
  const double sigma = config_.range_noise_stddev_m;
  for (uint32_t i = 0; i < config_.beams; ++i) {
    const double dx = c * cos_[i] - s * sin_[i];
    const double dy = s * cos_[i] + c * sin_[i];
    double r = cast_ray(world, x, y, z, dx, dy, config_.max_range_m);
    if (sigma > 0.0 && std::isfinite(r) && r > 0.0) {
      r = std::max(r + sigma * noise_(rng_), 1e-3);
    }
    out.ranges_m[i] = static_cast<float>(r);
  }
}

}  // namespace adit::sim
