#include "tools/sim/occupancy_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace adit::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// The end point is pushed this far past the measured range so that a range ending exactly
// on a cell boundary (exact ray casting) lands in the cell that reflected it.
constexpr double kEndpointNudgeM = 1e-4;

double logit(double p) { return std::log(p / (1.0 - p)); }

int32_t to_cell(double q) noexcept {
  if (!(q > -1.0e9)) return -1000000000;
  if (q > 1.0e9) return 1000000000;
  return static_cast<int32_t>(std::floor(q));
}
}  // namespace

Expected<OccupancyMapper> OccupancyMapper::create(const OccupancyMapConfig& c) {
  auto bad = [](const char* field, double v, const char* want) {
    return make_error(std::string("occupancy map: ") + field + " = " + std::to_string(v) +
                      " is out of range (" + want + ")");
  };
  if (!c.origin_m.allFinite()) return make_error("occupancy map: origin_m is not finite");
  if (c.nx <= 0 || c.ny <= 0 || int64_t{c.nx} * int64_t{c.ny} > (int64_t{1} << 30))
    return make_error("occupancy map: shape " + std::to_string(c.nx) + " x " +
                      std::to_string(c.ny) + " is empty or larger than 2^30 cells");
  if (!(c.resolution_m > 0.0 && std::isfinite(c.resolution_m)))
    return bad("resolution_m", c.resolution_m, "> 0");
  if (!(c.hit_probability > 0.5 && c.hit_probability < 1.0))
    return bad("hit_probability", c.hit_probability, "(0.5, 1)");
  if (!(c.miss_probability > 0.0 && c.miss_probability < 0.5))
    return bad("miss_probability", c.miss_probability, "(0, 0.5)");
  if (!(c.min_probability > 0.0 && c.min_probability < 0.5))
    return bad("min_probability", c.min_probability, "(0, 0.5)");
  if (!(c.max_probability > 0.5 && c.max_probability < 1.0))
    return bad("max_probability", c.max_probability, "(0.5, 1)");
  if (!(c.max_range_m > 0.0 && std::isfinite(c.max_range_m)))
    return bad("max_range_m", c.max_range_m, "> 0");
  if (!(c.no_return_free_m >= 0.0 && c.no_return_free_m <= c.max_range_m))
    return bad("no_return_free_m", c.no_return_free_m, "0..max_range_m");
  if (!(c.frame_resolution_m > 0.0 && std::isfinite(c.frame_resolution_m)))
    return bad("frame_resolution_m", c.frame_resolution_m, "> 0");
  const double q = c.frame_size_m / c.frame_resolution_m;
  if (!(std::isfinite(q) && std::abs(q - std::round(q)) < 1e-6 && q >= 1.0 && q <= 512.0))
    return bad("frame_size_m", c.frame_size_m, "a whole number 1..512 of frame_resolution_m");
  if (!(std::isfinite(c.band_floor_m) && std::isfinite(c.band_ceiling_m) &&
        c.band_floor_m < c.band_ceiling_m))
    return bad("band_ceiling_m", c.band_ceiling_m, "finite and > band_floor_m");

  OccupancyMapper m(c);
  m.hit_logodds_ = static_cast<float>(logit(c.hit_probability));
  m.miss_logodds_ = static_cast<float>(logit(c.miss_probability));
  m.min_logodds_ = static_cast<float>(logit(c.min_probability));
  m.max_logodds_ = static_cast<float>(logit(c.max_probability));
  const std::size_t cells = static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny);
  m.logodds_.assign(cells, std::numeric_limits<float>::quiet_NaN());
  m.stamp_.assign(cells, 0);
  m.n_ = static_cast<int32_t>(std::round(q));
  m.filler_ = detail::ColumnFiller(m.n_);
  m.value_thresholds_.resize(100);
  for (int v = 1; v <= 100; ++v) m.value_thresholds_[static_cast<std::size_t>(v - 1)] = logit((v - 0.5) / 100.0);
  // Frame voxel i covers [i res, (i + 1) res) from the frame origin, which lies on a map
  // cell corner: the cells whose centres fall inside it (at least the one under its centre).
  const auto n = static_cast<std::size_t>(m.n_);
  m.footprint_lo_.resize(n);
  m.footprint_hi_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x0 = static_cast<double>(i) * c.frame_resolution_m / c.resolution_m;
    const double x1 = static_cast<double>(i + 1) * c.frame_resolution_m / c.resolution_m;
    auto lo = static_cast<int32_t>(std::ceil(x0 - 0.5 - 1e-9));
    auto hi = static_cast<int32_t>(std::ceil(x1 - 0.5 - 1e-9)) - 1;
    if (hi < lo) lo = hi = static_cast<int32_t>(std::floor(0.5 * (x0 + x1)));
    m.footprint_lo_[i] = lo;
    m.footprint_hi_[i] = hi;
  }
  return m;
}

int32_t OccupancyMapper::cell_x(double x_m) const noexcept {
  return to_cell((x_m - config_.origin_m.x()) / config_.resolution_m);
}
int32_t OccupancyMapper::cell_y(double y_m) const noexcept {
  return to_cell((y_m - config_.origin_m.y()) / config_.resolution_m);
}

void OccupancyMapper::update(std::size_t i, float delta) noexcept {
  if (stamp_[i] == scan_stamp_) return;
  stamp_[i] = scan_stamp_;
  const float l = std::isnan(logodds_[i]) ? 0.0F : logodds_[i];
  logodds_[i] = std::clamp(l + delta, min_logodds_, max_logodds_);
}

void OccupancyMapper::clear_along(double x, double y, double dx, double dy,
                                  double length) noexcept {
  const double res = config_.resolution_m;
  int32_t ix = cell_x(x);
  int32_t iy = cell_y(y);
  const double gx = (x - config_.origin_m.x()) / res;
  const double gy = (y - config_.origin_m.y()) / res;
  const int32_t step_x = dx > 0.0 ? 1 : -1;
  const int32_t step_y = dy > 0.0 ? 1 : -1;
  const double t_delta_x = dx != 0.0 ? res / std::abs(dx) : kInf;
  const double t_delta_y = dy != 0.0 ? res / std::abs(dy) : kInf;
  double t_max_x = dx != 0.0 ? ((dx > 0.0 ? ix + 1.0 - gx : gx - ix) * res) / std::abs(dx) : kInf;
  double t_max_y = dy != 0.0 ? ((dy > 0.0 ? iy + 1.0 - gy : gy - iy) * res) / std::abs(dy) : kInf;
  double t_enter = 0.0;
  while (t_enter < length) {
    if (contains(ix, iy)) update(linear(ix, iy), miss_logodds_);
    if (t_max_x < t_max_y) {
      t_enter = t_max_x;
      t_max_x += t_delta_x;
      ix += step_x;
    } else {
      t_enter = t_max_y;
      t_max_y += t_delta_y;
      iy += step_y;
    }
  }
}

IntegrateResult OccupancyMapper::integrate(const LaserScan& scan, const Pose& pose) noexcept {
  IntegrateResult result;
  const double x = pose.position_m.x();
  const double y = pose.position_m.y();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(pose.yaw_rad) ||
      !std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad)) {
    result.bad_pose = true;
    return result;
  }
  if (++scan_stamp_ == 0) {  // wrapped: forget old stamps so none collides
    std::fill(stamp_.begin(), stamp_.end(), uint16_t{0});
    scan_stamp_ = 1;
  }
  const uint32_t count = std::min(scan.count, kMaxScanBeams);
  // Hits first, so that the misses of other beams of this scan do not clear them.
  for (uint32_t i = 0; i < count; ++i) {
    const double r = static_cast<double>(scan.ranges_m[i]);
    if (!(r > 0.0) || !(r <= config_.max_range_m)) continue;
    const double a = pose.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double e = r + kEndpointNudgeM;
    const int32_t hx = cell_x(x + e * std::cos(a));
    const int32_t hy = cell_y(y + e * std::sin(a));
    if (contains(hx, hy)) update(linear(hx, hy), hit_logodds_);
  }
  for (uint32_t i = 0; i < count; ++i) {
    const double r = static_cast<double>(scan.ranges_m[i]);
    if (!(r > 0.0)) {  // NaN or non-positive
      ++result.beams_invalid;
      continue;
    }
    const double length = r <= config_.max_range_m ? r : config_.no_return_free_m;
    const double a = pose.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
    clear_along(x, y, std::cos(a), std::sin(a), length);
    ++result.beams_used;
  }
  return result;
}

double OccupancyMapper::probability(int32_t ix, int32_t iy) const noexcept {
  if (!contains(ix, iy)) return -1.0;
  const float l = logodds_[linear(ix, iy)];
  if (std::isnan(l)) return -1.0;
  return 1.0 / (1.0 + std::exp(-static_cast<double>(l)));
}

uint8_t OccupancyMapper::value(int32_t ix, int32_t iy) const noexcept {
  if (!contains(ix, iy)) return kMapUnknown;
  const float l = logodds_[linear(ix, iy)];
  if (std::isnan(l)) return kMapUnknown;
  const auto above = std::upper_bound(value_thresholds_.begin(), value_thresholds_.end(),
                                      static_cast<double>(l));
  return static_cast<uint8_t>(above - value_thresholds_.begin());
}

bool OccupancyMapper::export_grid(GridView<uint8_t> out) const noexcept {
  if (out.shape != map_shape() || out.data == nullptr) return false;
  for (int32_t iy = 0; iy < config_.ny; ++iy)
    for (int32_t ix = 0; ix < config_.nx; ++ix) out[linear(ix, iy)] = value(ix, iy);
  return true;
}

std::size_t OccupancyMapper::known_cells() const noexcept {
  return static_cast<std::size_t>(std::count_if(
      logodds_.begin(), logodds_.end(), [](float l) { return !std::isnan(l); }));
}

bool OccupancyMapper::cut(const Eigen::Vector3d& position_m, GridView<uint8_t> out,
                          VoxelFrame& frame) noexcept {
  if (out.shape != frame_shape() || out.data == nullptr || !position_m.allFinite()) return false;
  const double res = config_.frame_resolution_m;
  const double half = 0.5 * config_.frame_size_m;
  const Eigen::Vector2d mo = config_.origin_m;
  frame.resolution_m = res;
  frame.shape = frame_shape();
  frame.origin_m.x() = mo.x() + std::round((position_m.x() - half - mo.x()) / res) * res;
  frame.origin_m.y() = mo.y() + std::round((position_m.y() - half - mo.y()) / res) * res;
  frame.origin_m.z() = std::round((position_m.z() - half) / res) * res;
  // Layers whose centre lies in [band_floor, band_ceiling), the same for every column.
  int16_t lo = static_cast<int16_t>(n_);
  int16_t hi = 0;
  for (int32_t k = 0; k < n_; ++k) {
    const double zc = frame.origin_m.z() + res * (k + 0.5);
    if (zc >= config_.band_floor_m && zc < config_.band_ceiling_m) {
      lo = std::min(lo, static_cast<int16_t>(k));
      hi = static_cast<int16_t>(k + 1);
    }
  }
  // The frame's first map cell (the origin is on a cell corner; +0.5 guards rounding).
  const int32_t cx0 = cell_x(frame.origin_m.x() + 0.5 * config_.resolution_m) ;
  const int32_t cy0 = cell_y(frame.origin_m.y() + 0.5 * config_.resolution_m);
  for (int32_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    for (int32_t i = 0; i < n_; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      int32_t best = -1;  // highest known value, -1 = all unknown
      for (int32_t iy = cy0 + footprint_lo_[jj]; iy <= cy0 + footprint_hi_[jj]; ++iy) {
        for (int32_t ix = cx0 + footprint_lo_[ii]; ix <= cx0 + footprint_hi_[ii]; ++ix) {
          const uint8_t v = value(ix, iy);
          if (v != kMapUnknown) best = std::max(best, static_cast<int32_t>(v));
        }
      }
      const auto c = static_cast<std::size_t>(j * n_ + i);
      filler_.lo()[c] = lo;
      filler_.hi()[c] = hi;
      filler_.inside()[c] = best < 0 ? kMapUnknown : static_cast<uint8_t>(best);
    }
  }
  filler_.fill(100, out.data);
  return true;
}

}  // namespace adit::sim
