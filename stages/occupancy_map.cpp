#include "stages/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace adit {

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

bool in_range(int32_t i) noexcept { return i > -OccupancyMap::kMaxCell && i < OccupancyMap::kMaxCell; }

// Floor division by the block size (arithmetic shift, defined for negatives from C++20 and
// what GCC and Clang do before).
int32_t block_of(int32_t i) noexcept { return i >> OccupancyMap::kBlockShift; }
int32_t local_of(int32_t i) noexcept { return i & (OccupancyMap::kBlockCells - 1); }

uint64_t hash_key(uint64_t key) noexcept {
  // splitmix64's finaliser: block coordinates are small and clustered.
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ULL;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebULL;
  return key ^ (key >> 31);
}
}  // namespace

Expected<OccupancyMap> OccupancyMap::create(const OccupancyMapConfig& c) {
  auto bad = [](const char* field, double v, const char* want) {
    return make_error(std::string("occupancy map: ") + field + " = " + std::to_string(v) +
                      " is out of range (" + want + ")");
  };
  if (!c.origin_m.allFinite()) return make_error("occupancy map: origin_m is not finite");
  if (c.pool_blocks < 1 || c.pool_blocks > (1U << 20))
    return bad("pool_blocks", c.pool_blocks, "1..1048576");
  if (!(c.resolution_m >= 0.005 && c.resolution_m <= 10.0))
    return bad("resolution_m", c.resolution_m, "0.005..10");
  if (!(c.hit_probability > 0.5 && c.hit_probability < 1.0))
    return bad("hit_probability", c.hit_probability, "(0.5, 1)");
  if (!(c.miss_probability > 0.0 && c.miss_probability < 0.5))
    return bad("miss_probability", c.miss_probability, "(0, 0.5)");
  if (!(c.min_probability > 0.0 && c.min_probability < 0.5))
    return bad("min_probability", c.min_probability, "(0, 0.5)");
  if (!(c.max_probability > 0.5 && c.max_probability < 1.0))
    return bad("max_probability", c.max_probability, "(0.5, 1)");
  if (!(c.max_range_m > 0.0 && c.max_range_m <= 1000.0))
    return bad("max_range_m", c.max_range_m, "(0, 1000]");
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

  OccupancyMap m(c);
  m.hit_logodds_ = static_cast<float>(logit(c.hit_probability));
  m.miss_logodds_ = static_cast<float>(logit(c.miss_probability));
  m.min_logodds_ = static_cast<float>(logit(c.min_probability));
  m.max_logodds_ = static_cast<float>(logit(c.max_probability));
  const std::size_t cells = static_cast<std::size_t>(c.pool_blocks) * kCellsPerBlock;
  m.logodds_.reset(new std::atomic<float>[cells]);
  for (std::size_t i = 0; i < cells; ++i) {
    m.logodds_[i].store(std::numeric_limits<float>::quiet_NaN(), std::memory_order_relaxed);
  }
  m.stamp_.reset(new uint16_t[cells]());
  m.block_x_.reset(new int32_t[c.pool_blocks]());
  m.block_y_.reset(new int32_t[c.pool_blocks]());
  uint64_t table = 1;
  while (table < 2ULL * c.pool_blocks) table <<= 1;
  m.table_mask_ = table - 1;
  m.table_keys_.reset(new std::atomic<uint64_t>[table]);
  m.table_blocks_.reset(new std::atomic<int32_t>[table]);
  for (uint64_t i = 0; i < table; ++i) {
    m.table_keys_[i].store(kEmptyKey, std::memory_order_relaxed);
    m.table_blocks_[i].store(-1, std::memory_order_relaxed);
  }
  m.pool_ = std::make_unique<PoolCounters>();
  m.n_ = static_cast<int32_t>(std::round(q));
  m.filler_ = detail::ColumnFiller(m.n_);
  m.pending_.walk.reset(new BeamWalk[kMaxScanBeams]);
  m.pending_.hit_x.reset(new int32_t[kMaxScanBeams]);
  m.pending_.hit_y.reset(new int32_t[kMaxScanBeams]);
  m.pending_.hit_range_m.reset(new float[kMaxScanBeams]);
  m.value_thresholds_.reset(new double[100]);
  for (int v = 1; v <= 100; ++v) m.value_thresholds_[static_cast<std::size_t>(v - 1)] = logit((v - 0.5) / 100.0);
  // Frame voxel i covers [i res, (i + 1) res) from the frame origin, which lies on a map
  // cell corner: the cells whose centres fall inside it (at least the one under its centre).
  const auto n = static_cast<std::size_t>(m.n_);
  m.footprint_lo_.reset(new int32_t[n]);
  m.footprint_hi_.reset(new int32_t[n]);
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

int32_t OccupancyMap::cell_x(double x_m) const noexcept {
  return to_cell((x_m - config_.origin_m.x()) / config_.resolution_m);
}
int32_t OccupancyMap::cell_y(double y_m) const noexcept {
  return to_cell((y_m - config_.origin_m.y()) / config_.resolution_m);
}
Eigen::Vector2d OccupancyMap::cell_center(int32_t ix, int32_t iy) const noexcept {
  return config_.origin_m + Eigen::Vector2d(ix + 0.5, iy + 0.5) * config_.resolution_m;
}

int32_t OccupancyMap::find_block(int32_t bx, int32_t by) const noexcept {
  const uint64_t key = key_of(bx, by);
  for (uint64_t h = hash_key(key) & table_mask_;; h = (h + 1) & table_mask_) {
    const uint64_t k = table_keys_[h].load(std::memory_order_acquire);
    if (k == key) return table_blocks_[h].load(std::memory_order_relaxed);
    if (k == kEmptyKey) return -1;  // the table is never full (twice the pool), so this ends
  }
}

int32_t OccupancyMap::find_or_take_block(int32_t bx, int32_t by) noexcept {
  if (cache_block_ >= 0 && bx == cache_bx_ && by == cache_by_) return cache_block_;
  const uint64_t key = key_of(bx, by);
  uint64_t h = hash_key(key) & table_mask_;
  for (;; h = (h + 1) & table_mask_) {
    const uint64_t k = table_keys_[h].load(std::memory_order_relaxed);
    if (k == key) {
      cache_bx_ = bx;
      cache_by_ = by;
      cache_block_ = table_blocks_[h].load(std::memory_order_relaxed);
      return cache_block_;
    }
    if (k == kEmptyKey) break;
  }
  const uint32_t used = pool_->used.load(std::memory_order_relaxed);
  if (used >= config_.pool_blocks) {
    pool_->refused.store(pool_->refused.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return -1;
  }
  // The block's cells are NaN since create(); publish its index, then its key (release:
  // a reader that sees the key sees the index and the cells).
  const auto block = static_cast<int32_t>(used);
  block_x_[used] = bx;
  block_y_[used] = by;
  pool_->used.store(used + 1, std::memory_order_release);  // block_x_/y_ of it written
  table_blocks_[h].store(block, std::memory_order_relaxed);
  table_keys_[h].store(key, std::memory_order_release);
  cache_bx_ = bx;
  cache_by_ = by;
  cache_block_ = block;
  return block;
}

OccupancyMap::BlockRect OccupancyMap::blocks_around(double x_m, double y_m, double half_m) const noexcept {
  BlockRect rect;
  rect.bx0 = block_of(cell_x(x_m - half_m));
  rect.bx1 = block_of(cell_x(x_m + half_m));
  rect.by0 = block_of(cell_y(y_m - half_m));
  rect.by1 = block_of(cell_y(y_m + half_m));
  return rect;
}

void OccupancyMap::take_blocks_around(double x_m, double y_m) noexcept {
  // Rings of blocks around the vehicle's, nearest first (Chebyshev), out to the frame's
  // half size plus a cell: with a nearly full pool the vehicle's own block goes first.
  const BlockRect rect = blocks_around(x_m, y_m, 0.5 * config_.frame_size_m + config_.resolution_m);
  const int32_t cx = block_of(cell_x(x_m));
  const int32_t cy = block_of(cell_y(y_m));
  const int32_t reach = std::max({cx - rect.bx0, rect.bx1 - cx, cy - rect.by0, rect.by1 - cy});
  for (int32_t r = 0; r <= reach; ++r) {
    for (int32_t dy = -r; dy <= r; ++dy) {
      for (int32_t dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) == r) (void)find_or_take_block(cx + dx, cy + dy);
      }
    }
  }
}

int64_t OccupancyMap::writable_cell(int32_t ix, int32_t iy) noexcept {
  if (!in_range(ix) || !in_range(iy)) return -1;
  const int32_t b = find_or_take_block(block_of(ix), block_of(iy));
  if (b < 0) return -1;
  return static_cast<int64_t>(b) * static_cast<int64_t>(kCellsPerBlock) +
         local_of(iy) * kBlockCells + local_of(ix);
}

float OccupancyMap::logodds(int32_t ix, int32_t iy) const noexcept {
  if (!in_range(ix) || !in_range(iy)) return std::numeric_limits<float>::quiet_NaN();
  const int32_t b = find_block(block_of(ix), block_of(iy));
  if (b < 0) return std::numeric_limits<float>::quiet_NaN();
  const auto i = static_cast<std::size_t>(b) * kCellsPerBlock +
                 static_cast<std::size_t>(local_of(iy) * kBlockCells + local_of(ix));
  return logodds_[i].load(std::memory_order_relaxed);
}

void OccupancyMap::update_cell(std::size_t i, float delta) noexcept {
  if (stamp_[i] == scan_stamp_) return;
  stamp_[i] = scan_stamp_;
  const float old = logodds_[i].load(std::memory_order_relaxed);
  const float l = std::isnan(old) ? 0.0F : old;
  logodds_[i].store(std::clamp(l + delta, min_logodds_, max_logodds_), std::memory_order_relaxed);
}

void OccupancyMap::update(int32_t ix, int32_t iy, float delta, IntegrateResult& result) noexcept {
  const int64_t c = writable_cell(ix, iy);
  if (c < 0) {
    ++result.cells_dropped;
    return;
  }
  update_cell(static_cast<std::size_t>(c), delta);
}

OccupancyMap::BeamWalk OccupancyMap::start_walk(double x, double y, double dx, double dy,
                                                double length) const noexcept {
  const double res = config_.resolution_m;
  BeamWalk w;
  w.ix = cell_x(x);
  w.iy = cell_y(y);
  const double gx = (x - config_.origin_m.x()) / res;
  const double gy = (y - config_.origin_m.y()) / res;
  w.step_x = dx > 0.0 ? 1 : -1;
  w.step_y = dy > 0.0 ? 1 : -1;
  w.t_delta_x = dx != 0.0 ? res / std::abs(dx) : kInf;
  w.t_delta_y = dy != 0.0 ? res / std::abs(dy) : kInf;
  w.t_max_x = dx != 0.0 ? ((dx > 0.0 ? w.ix + 1.0 - gx : gx - w.ix) * res) / std::abs(dx) : kInf;
  w.t_max_y = dy != 0.0 ? ((dy > 0.0 ? w.iy + 1.0 - gy : gy - w.iy) * res) / std::abs(dy) : kInf;
  w.t_enter = 0.0;
  w.length = length;
  return w;
}

bool OccupancyMap::walk(BeamWalk& w, const BlockRect* near, IntegrateResult& result) noexcept {
  // The block under the ray is looked up once per block crossed, not once per cell.
  int32_t block_x = 0;
  int32_t block_y = 0;
  int64_t base = -2;  // -2: none looked up yet; -1: no block to be had there
  while (w.t_enter < w.length) {
    const int32_t bx = block_of(w.ix);
    const int32_t by = block_of(w.iy);
    if (base == -2 || bx != block_x || by != block_y) {
      if (near != nullptr && !near->contains(bx, by)) return true;
      block_x = bx;
      block_y = by;
      const int32_t b = in_range(w.ix) && in_range(w.iy) ? find_or_take_block(bx, by) : -1;
      base = b < 0 ? -1 : static_cast<int64_t>(b) * static_cast<int64_t>(kCellsPerBlock);
    }
    if (base < 0) {
      ++result.cells_dropped;
      result.nearest_dropped_m = std::min(result.nearest_dropped_m, w.t_enter);
    } else {
      update_cell(static_cast<std::size_t>(base + local_of(w.iy) * kBlockCells + local_of(w.ix)),
                  miss_logodds_);
    }
    if (w.t_max_x < w.t_max_y) {
      w.t_enter = w.t_max_x;
      w.t_max_x += w.t_delta_x;
      w.ix += w.step_x;
    } else {
      w.t_enter = w.t_max_y;
      w.t_max_y += w.t_delta_y;
      w.iy += w.step_y;
    }
  }
  return false;
}

IntegrateResult OccupancyMap::integrate(const LaserScan& scan, const Pose& pose) noexcept {
  return integrate_within(scan, pose, false);
}

IntegrateResult OccupancyMap::integrate_near(const LaserScan& scan, const Pose& pose) noexcept {
  return integrate_within(scan, pose, true);
}

IntegrateResult OccupancyMap::integrate_within(const LaserScan& scan, const Pose& pose,
                                               bool split) noexcept {
  IntegrateResult result;
  result.nearest_dropped_m = kInf;
  if (has_pending_rest()) {  // the previous scan's far cells first: the map never skips a part
    const IntegrateResult rest = integrate_rest();
    result.cells_dropped += rest.cells_dropped;
  }
  const double x = pose.position_m.x();
  const double y = pose.position_m.y();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(pose.yaw_rad) ||
      !std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) ||
      std::abs(x) > 1e6 || std::abs(y) > 1e6) {
    result.bad_pose = true;
    return result;
  }
  if (++scan_stamp_ == 0) {  // wrapped: forget old stamps so none collides
    const std::size_t cells = static_cast<std::size_t>(blocks_used()) * kCellsPerBlock;
    std::fill(stamp_.get(), stamp_.get() + cells, uint16_t{0});
    scan_stamp_ = 1;
  }
  take_blocks_around(x, y);
  // The near blocks: those under the frame cut() takes around (x, y), whatever its snapping
  // (half its size plus a frame voxel and a map cell), so the cut reads only final cells.
  const BlockRect near = blocks_around(
      x, y, 0.5 * config_.frame_size_m + config_.frame_resolution_m + config_.resolution_m);
  const BlockRect* bound = split ? &near : nullptr;
  pending_.walks = 0;
  pending_.hits = 0;
  const uint32_t count = std::min(scan.count, kMaxScanBeams);
  // Hits first, so that the misses of other beams of this scan do not clear them.
  for (uint32_t i = 0; i < count; ++i) {
    const double r = static_cast<double>(scan.ranges_m[i]);
    if (!(r > 0.0) || !(r <= config_.max_range_m)) continue;
    const double a = pose.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double e = r + kEndpointNudgeM;
    const int32_t hx = cell_x(x + e * std::cos(a));
    const int32_t hy = cell_y(y + e * std::sin(a));
    if (bound != nullptr && !bound->contains(block_of(hx), block_of(hy))) {
      pending_.hit_x[pending_.hits] = hx;
      pending_.hit_y[pending_.hits] = hy;
      pending_.hit_range_m[pending_.hits] = static_cast<float>(r);
      ++pending_.hits;
      continue;
    }
    const uint32_t dropped = result.cells_dropped;
    update(hx, hy, hit_logodds_, result);
    if (result.cells_dropped != dropped) result.nearest_dropped_m = std::min(result.nearest_dropped_m, r);
  }
  for (uint32_t i = 0; i < count; ++i) {
    const double r = static_cast<double>(scan.ranges_m[i]);
    if (!(r > 0.0)) {  // NaN or non-positive
      ++result.beams_invalid;
      continue;
    }
    const double length = r <= config_.max_range_m ? r : config_.no_return_free_m;
    const double a = pose.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
    BeamWalk w = start_walk(x, y, std::cos(a), std::sin(a), length);
    if (walk(w, bound, result)) pending_.walk[pending_.walks++] = w;
    ++result.beams_used;
  }
  return result;
}

IntegrateResult OccupancyMap::integrate_rest() noexcept {
  IntegrateResult result;
  result.nearest_dropped_m = kInf;
  if (!has_pending_rest()) return result;
  // The same scan: its stamp still marks the cells the near part updated (none of these).
  for (uint32_t i = 0; i < pending_.hits; ++i) {
    const uint32_t dropped = result.cells_dropped;
    update(pending_.hit_x[i], pending_.hit_y[i], hit_logodds_, result);
    if (result.cells_dropped != dropped) {
      result.nearest_dropped_m = std::min(result.nearest_dropped_m, static_cast<double>(pending_.hit_range_m[i]));
    }
  }
  for (uint32_t i = 0; i < pending_.walks; ++i) (void)walk(pending_.walk[i], nullptr, result);
  pending_.walks = 0;
  pending_.hits = 0;
  return result;
}

uint8_t OccupancyMap::value_of_logodds(float l) const noexcept {
  if (std::isnan(l)) return kMapUnknown;
  const double* t = value_thresholds_.get();
  return static_cast<uint8_t>(std::upper_bound(t, t + 100, static_cast<double>(l)) - t);
}

double OccupancyMap::probability(int32_t ix, int32_t iy) const noexcept {
  const float l = logodds(ix, iy);
  if (std::isnan(l)) return -1.0;
  return 1.0 / (1.0 + std::exp(-static_cast<double>(l)));
}

uint8_t OccupancyMap::value(int32_t ix, int32_t iy) const noexcept {
  return value_of_logodds(logodds(ix, iy));
}

bool OccupancyMap::known_bounds(int32_t& lo_x, int32_t& lo_y, int32_t& hi_x, int32_t& hi_y) const noexcept {
  // Acquire: the coordinates of every block counted are written before the count.
  const uint32_t used = pool_->used.load(std::memory_order_acquire);
  if (used == 0) return false;
  int32_t bx0 = block_x_[0], bx1 = block_x_[0], by0 = block_y_[0], by1 = block_y_[0];
  for (uint32_t b = 1; b < used; ++b) {
    bx0 = std::min(bx0, block_x_[b]);
    bx1 = std::max(bx1, block_x_[b]);
    by0 = std::min(by0, block_y_[b]);
    by1 = std::max(by1, block_y_[b]);
  }
  lo_x = bx0 * kBlockCells;
  lo_y = by0 * kBlockCells;
  hi_x = bx1 * kBlockCells + kBlockCells - 1;
  hi_y = by1 * kBlockCells + kBlockCells - 1;
  return true;
}

bool OccupancyMap::export_grid(int32_t lo_x, int32_t lo_y, GridView<uint8_t> out) const noexcept {
  if (out.data == nullptr || out.shape.nz != 1 || out.shape.empty()) return false;
  for (int32_t y = 0; y < out.shape.ny; ++y) {
    for (int32_t x = 0; x < out.shape.nx; ++x) {
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(out.shape.nx) + static_cast<std::size_t>(x)] =
          value(lo_x + x, lo_y + y);
    }
  }
  return true;
}

std::size_t OccupancyMap::known_cells() const noexcept {
  const std::size_t cells = static_cast<std::size_t>(blocks_used()) * kCellsPerBlock;
  std::size_t known = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    if (!std::isnan(logodds_[i].load(std::memory_order_relaxed))) ++known;
  }
  return known;
}

bool OccupancyMap::cut(const Eigen::Vector3d& position_m, GridView<uint8_t> out,
                       VoxelFrame& frame) noexcept {
  if (out.shape != frame_shape() || out.data == nullptr || !position_m.allFinite() ||
      position_m.head<2>().cwiseAbs().maxCoeff() > 1e6) {
    return false;
  }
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
  const int32_t cx0 = cell_x(frame.origin_m.x() + 0.5 * config_.resolution_m);
  const int32_t cy0 = cell_y(frame.origin_m.y() + 0.5 * config_.resolution_m);
  // Neighbouring columns read the same block: it is looked up once per block change, not
  // once per cell (the frame's 10^4 cells cost 10^4 hash probes otherwise).
  int32_t cached_bx = 0;
  int32_t cached_by = 0;
  int32_t cached_block = -2;  // -2: none looked up yet; -1: no block there
  const auto cell_logodds = [&](int32_t ix, int32_t iy) noexcept {
    if (!in_range(ix) || !in_range(iy)) return std::numeric_limits<float>::quiet_NaN();
    const int32_t bx = block_of(ix);
    const int32_t by = block_of(iy);
    if (cached_block == -2 || bx != cached_bx || by != cached_by) {
      cached_bx = bx;
      cached_by = by;
      cached_block = find_block(bx, by);
    }
    if (cached_block < 0) return std::numeric_limits<float>::quiet_NaN();
    const auto c = static_cast<std::size_t>(cached_block) * kCellsPerBlock +
                   static_cast<std::size_t>(local_of(iy) * kBlockCells + local_of(ix));
    return logodds_[c].load(std::memory_order_relaxed);
  };
  for (int32_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    for (int32_t i = 0; i < n_; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      int32_t best = -1;  // highest known value, -1 = all unknown
      for (int32_t iy = cy0 + footprint_lo_[jj]; iy <= cy0 + footprint_hi_[jj]; ++iy) {
        for (int32_t ix = cx0 + footprint_lo_[ii]; ix <= cx0 + footprint_hi_[ii]; ++ix) {
          const uint8_t v = value_of_logodds(cell_logodds(ix, iy));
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

}  // namespace adit
