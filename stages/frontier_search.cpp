#include "stages/frontier_search.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace adit {
namespace {

constexpr uint8_t kStateMask = 0x03;
constexpr uint8_t kStateKnown = 0x04;
constexpr uint8_t kTravKnown = 0x08;
constexpr uint8_t kTrav = 0x10;
constexpr uint8_t kVisited = 0x20;
// Start cells this close (Chebyshev, cells) may be merely free: the vehicle may hover
// nearer a wall than the clearance the search keeps elsewhere.
constexpr int32_t kStartSlackCells = 2;
// Longest straight segment of the shortened path, in cells (line-of-sight tests cost
// their length).
constexpr int32_t kMaxSegmentCells = 40;
constexpr double kGoalRadiusM = 1.0;

Error field_error(const char* field, double value, const char* rule) {
  return make_error(std::string("frontier search: ") + field + " = " + std::to_string(value) +
                    ": " + rule);
}

}  // namespace

Expected<FrontierSearch> FrontierSearch::create(const FrontierSearchConfig& c) {
  if (!c.map_origin_m.allFinite()) return make_error("frontier search: map_origin_m is not finite");
  if (!(std::isfinite(c.map_size_x_m) && c.map_size_x_m > 0.0))
    return field_error("map_size_x_m", c.map_size_x_m, "must be finite and > 0");
  if (!(std::isfinite(c.map_size_y_m) && c.map_size_y_m > 0.0))
    return field_error("map_size_y_m", c.map_size_y_m, "must be finite and > 0");
  if (!(std::isfinite(c.map_resolution_m) && c.map_resolution_m > 0.0))
    return field_error("map_resolution_m", c.map_resolution_m, "must be finite and > 0");
  const double q = c.cell_m / c.map_resolution_m;
  if (!(std::isfinite(q) && q >= 1.0 && q <= 16.0 && std::abs(q - std::round(q)) < 1e-6))
    return field_error("cell_m", c.cell_m, "must be 1..16 map cells, a whole number of them");
  const double cells = std::ceil(c.map_size_x_m / c.cell_m) * std::ceil(c.map_size_y_m / c.cell_m);
  if (cells > double{1 << 26})
    return field_error("map_size_x_m", c.map_size_x_m, "with map_size_y_m: more than 2^26 coarse cells");
  if (c.occupied_value < 1 || c.occupied_value > 100)
    return field_error("occupied_value", c.occupied_value, "must be in 1..100");
  if (c.clearance_cells > 8) return field_error("clearance_cells", c.clearance_cells, "must be <= 8");
  if (c.window_cells < 1 || c.window_cells > 16)
    return field_error("window_cells", c.window_cells, "must be in 1..16");
  const uint32_t window_area = (2 * c.window_cells + 1) * (2 * c.window_cells + 1);
  if (c.min_frontier_cells < 1 || c.min_frontier_cells > window_area)
    return field_error("min_frontier_cells", c.min_frontier_cells,
                       "must be in 1..(2 window_cells + 1)^2");
  if (!(std::isfinite(c.given_up_radius_m) && c.given_up_radius_m >= 0.0))
    return field_error("given_up_radius_m", c.given_up_radius_m, "must be finite and >= 0");
  if (c.max_path_points < 2) return field_error("max_path_points", c.max_path_points, "must be >= 2");
  FrontierSearch f(c);
  f.sub_ = static_cast<int32_t>(std::lround(q));
  f.nx_ = static_cast<int32_t>(std::ceil(c.map_size_x_m / c.cell_m));
  f.ny_ = static_cast<int32_t>(std::ceil(c.map_size_y_m / c.cell_m));
  if (c.max_cells > (1U << 26)) return field_error("max_cells", c.max_cells, "must be <= 2^26");
  const auto n = std::max(static_cast<std::size_t>(f.nx_) * static_cast<std::size_t>(f.ny_),
                          static_cast<std::size_t>(c.max_cells));
  f.flags_.assign(n, 0);
  f.stamp_.assign(n, 0);
  f.parent_.assign(n, -1);
  f.queue_.assign(n, 0);
  f.path_.assign(c.max_path_points, Eigen::Vector2d::Zero());
  f.given_up_.assign(std::max<uint32_t>(c.max_given_up, 1), Eigen::Vector2d::Zero());
  return f;
}

bool FrontierSearch::set_area(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                              const Eigen::Vector2d& keep_m) noexcept {
  if (!lo_m.allFinite() || !hi_m.allFinite() || !keep_m.allFinite()) return false;
  const double cell = config_.cell_m;
  Eigen::Vector2d lo = lo_m.cwiseMin(keep_m);
  Eigen::Vector2d hi = hi_m.cwiseMax(keep_m);
  double nx = std::ceil((hi.x() - lo.x()) / cell) + 1.0;
  double ny = std::ceil((hi.y() - lo.y()) / cell) + 1.0;
  const auto capacity = static_cast<double>(capacity_cells());
  bool whole = true;
  if (nx * ny > capacity) {
    // A window around keep_m: shrink the longer side first, keep the shorter if it fits.
    whole = false;
    const double side = std::floor(std::sqrt(capacity));
    if (ny <= side) {
      nx = std::floor(capacity / ny);
    } else if (nx <= side) {
      ny = std::floor(capacity / nx);
    } else {
      nx = side;
      ny = side;
    }
    lo.x() = std::max(lo.x(), std::min(keep_m.x() - 0.5 * nx * cell, hi.x() - nx * cell));
    lo.y() = std::max(lo.y(), std::min(keep_m.y() - 0.5 * ny * cell, hi.y() - ny * cell));
  }
  // The corner on whole coarse cells of the lattice, so that every search, whatever the
  // area, sees the same coarse cells (a grid shifted by a map cell between two searches
  // judged walls and clearances differently, and the route flipped between them).
  const Eigen::Vector2d corner = lo - config_.map_lattice_m;
  config_.map_origin_m = config_.map_lattice_m + Eigen::Vector2d(std::floor(corner.x() / cell) * cell,
                                                                 std::floor(corner.y() / cell) * cell);
  nx_ = static_cast<int32_t>(nx);
  ny_ = static_cast<int32_t>(ny);
  config_.map_size_x_m = nx * cell;
  config_.map_size_y_m = ny * cell;
  return whole;
}

Eigen::Vector2d FrontierSearch::centre_of(int32_t cx, int32_t cy) const noexcept {
  return config_.map_origin_m + config_.cell_m * Eigen::Vector2d(cx + 0.5, cy + 0.5);
}

uint8_t FrontierSearch::read_state(int32_t cx, int32_t cy) const noexcept {
  const double r = config_.map_resolution_m;
  const double x0 = config_.map_origin_m.x() + (cx * sub_ + 0.5) * r;
  const double y0 = config_.map_origin_m.y() + (cy * sub_ + 0.5) * r;
  bool known = false;
  for (int32_t b = 0; b < sub_; ++b) {
    for (int32_t a = 0; a < sub_; ++a) {
      const uint8_t v = value_at_(map_, x0 + a * r, y0 + b * r);
      if (v == 255) continue;
      known = true;
      if (v >= config_.occupied_value) return kOccupied;
    }
  }
  return known ? kFree : kUnknown;
}

uint8_t FrontierSearch::state(int32_t cx, int32_t cy) noexcept {
  // Outside the searched area the map itself (not cached): the border of an area cut to a
  // window is no frontier where the map goes on known beyond it. Read as unknown, the free
  // cells along it were frontiers that moved with the window, and the vehicle chased them:
  // subt seed 5 with the search on the planner's cells (8 M cells of 0.1 m for 500 m x
  // 180 m known, so a window round the vehicle) flew to and fro between the window's two
  // ends, 240 m away, for its last 160 s, not home at 900 s; with the map read there, home
  // at 706.3 s.
  if (!contains(cx, cy)) return read_state(cx, cy);
  const std::size_t i = linear(cx, cy);
  if (stamp_[i] != search_stamp_) {
    stamp_[i] = search_stamp_;
    flags_[i] = 0;
  }
  if ((flags_[i] & kStateKnown) == 0) {
    flags_[i] = static_cast<uint8_t>((flags_[i] & ~kStateMask) | read_state(cx, cy) | kStateKnown);
  }
  return flags_[i] & kStateMask;
}

bool FrontierSearch::traversable(int32_t cx, int32_t cy) noexcept {
  if (!contains(cx, cy)) return false;
  if (state(cx, cy) != kFree) return false;  // also stamps the cell
  const std::size_t i = linear(cx, cy);
  if ((flags_[i] & kTravKnown) == 0) {
    const auto c = static_cast<int32_t>(config_.clearance_cells);
    bool ok = true;
    for (int32_t dy = -c; dy <= c && ok; ++dy) {
      for (int32_t dx = -c; dx <= c; ++dx) {
        if (state(cx + dx, cy + dy) == kOccupied) {
          ok = false;
          break;
        }
      }
    }
    flags_[i] = static_cast<uint8_t>(flags_[i] | kTravKnown | (ok ? kTrav : 0));
  }
  return (flags_[i] & kTrav) != 0;
}

bool FrontierSearch::near_given_up(const Eigen::Vector2d& p) const noexcept {
  const double r2 = config_.given_up_radius_m * config_.given_up_radius_m;
  for (uint32_t k = 0; k < given_up_count_; ++k) {
    if ((given_up_[k] - p).squaredNorm() <= r2) return true;
  }
  return false;
}

bool FrontierSearch::edge_cell(int32_t cx, int32_t cy) noexcept {
  if (state(cx, cy) != kFree) return false;
  return state(cx + 1, cy) == kUnknown || state(cx - 1, cy) == kUnknown ||
         state(cx, cy + 1) == kUnknown || state(cx, cy - 1) == kUnknown;
}

bool FrontierSearch::frontier(int32_t cx, int32_t cy, Eigen::Vector2d& unknown_dir) noexcept {
  if (!edge_cell(cx, cy)) return false;
  // A stretch of edge cells, not the one or two in front of a gap in a mapped wall (a
  // wall seen at a grazing angle has holes; the rock behind them is unknown too).
  uint32_t edges = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  const auto w = static_cast<int32_t>(config_.window_cells);
  for (int32_t dy = -w; dy <= w; ++dy) {
    for (int32_t dx = -w; dx <= w; ++dx) {
      if (!contains(cx + dx, cy + dy)) continue;
      if (state(cx + dx, cy + dy) == kUnknown) {
        sum += Eigen::Vector2d(dx, dy);
      } else if (edge_cell(cx + dx, cy + dy)) {
        ++edges;
      }
    }
  }
  if (edges < config_.min_frontier_cells) return false;
  if (near_given_up(centre_of(cx, cy))) return false;
  const double norm = sum.norm();
  unknown_dir = norm > 1e-9 ? Eigen::Vector2d(sum / norm) : Eigen::Vector2d::UnitX();
  return true;
}

bool FrontierSearch::line_of_sight(int32_t ax, int32_t ay, int32_t bx, int32_t by) noexcept {
  // Samples a quarter cell apart along the segment between the cell centres (cell (i, j)
  // is the unit square around the point (i, j) here); a sample entering a cell diagonally
  // needs both side cells clear too, so the segment never grazes a corner.
  const double dx = bx - ax;
  const double dy = by - ay;
  const int32_t n = static_cast<int32_t>(std::ceil(4.0 * std::max(std::abs(dx), std::abs(dy))));
  int32_t px = ax;
  int32_t py = ay;
  for (int32_t k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    const auto x = static_cast<int32_t>(std::lround(ax + t * dx));
    const auto y = static_cast<int32_t>(std::lround(ay + t * dy));
    if (x == px && y == py) continue;
    if (x != px && y != py && (!traversable(x, py) || !traversable(px, y))) return false;
    if (!traversable(x, y)) return false;
    px = x;
    py = y;
  }
  return true;
}

FrontierResult FrontierSearch::search_frontier(const void* map, FrontierMapValue value_at,
                                               const Eigen::Vector2d& from_m) noexcept {
  return run(map, value_at, from_m, nullptr);
}

FrontierResult FrontierSearch::search_goal(const void* map, FrontierMapValue value_at,
                                           const Eigen::Vector2d& from_m,
                                           const Eigen::Vector2d& goal_m) noexcept {
  return run(map, value_at, from_m, &goal_m);
}

bool FrontierSearch::is_frontier_near(const void* map, FrontierMapValue value_at,
                                      const Eigen::Vector2d& point_m) noexcept {
  if (value_at == nullptr || !point_m.allFinite()) return false;
  const Eigen::Vector2d rel = (point_m - config_.map_origin_m) / config_.cell_m;
  if (!(rel.x() >= 0.0 && rel.y() >= 0.0 && rel.x() < nx_ && rel.y() < ny_)) return false;
  map_ = map;
  value_at_ = value_at;
  if (++search_stamp_ == 0) {  // wrapped: no stale stamp may match
    std::fill(stamp_.begin(), stamp_.end(), 0U);
    search_stamp_ = 1;
  }
  const auto px = static_cast<int32_t>(rel.x());
  const auto py = static_cast<int32_t>(rel.y());
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();
  for (int32_t dy = -1; dy <= 1; ++dy) {
    for (int32_t dx = -1; dx <= 1; ++dx) {
      if (contains(px + dx, py + dy) && frontier(px + dx, py + dy, dir)) return true;
    }
  }
  return false;
}

bool FrontierSearch::give_up(const Eigen::Vector2d& point_m) noexcept {
  if (given_up_count_ >= config_.max_given_up || !point_m.allFinite()) return false;
  given_up_[given_up_count_++] = point_m;
  return true;
}

FrontierResult FrontierSearch::run(const void* map, FrontierMapValue value_at,
                                   const Eigen::Vector2d& from_m,
                                   const Eigen::Vector2d* goal_m) noexcept {
  FrontierResult result;
  if (value_at == nullptr || !from_m.allFinite() || (goal_m != nullptr && !goal_m->allFinite())) {
    return result;
  }
  const Eigen::Vector2d rel = (from_m - config_.map_origin_m) / config_.cell_m;
  if (!(rel.x() >= 0.0 && rel.y() >= 0.0 && rel.x() < nx_ && rel.y() < ny_)) {
    result.status = FrontierStatus::kStartOutside;
    return result;
  }
  map_ = map;
  value_at_ = value_at;
  if (++search_stamp_ == 0) {  // wrapped: no stale stamp may match
    std::fill(stamp_.begin(), stamp_.end(), 0U);
    search_stamp_ = 1;
  }
  const auto sx = static_cast<int32_t>(rel.x());
  const auto sy = static_cast<int32_t>(rel.y());
  const double goal_r2 = kGoalRadiusM * kGoalRadiusM;

  std::size_t head = 0;
  std::size_t tail = 0;
  state(sx, sy);
  const std::size_t s = linear(sx, sy);
  flags_[s] = static_cast<uint8_t>(flags_[s] | kVisited);
  parent_[s] = -1;
  queue_[tail++] = static_cast<int32_t>(s);
  int32_t found = -1;
  static constexpr int32_t kStep[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                          {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  auto enterable = [&](int32_t x, int32_t y) {
    if (traversable(x, y)) return true;
    return std::abs(x - sx) <= kStartSlackCells && std::abs(y - sy) <= kStartSlackCells &&
           contains(x, y) && state(x, y) == kFree;
  };
  while (head < tail) {
    const int32_t c = queue_[head++];
    const int32_t cx = c % nx_;
    const int32_t cy = c / nx_;
    ++result.cells_visited;
    const bool is_start = c == static_cast<int32_t>(s);
    if (goal_m != nullptr) {
      if ((centre_of(cx, cy) - *goal_m).squaredNorm() <= goal_r2) {
        found = c;
        break;
      }
    } else if (!is_start || traversable(cx, cy)) {
      if (frontier(cx, cy, result.unknown_dir)) {
        found = c;
        break;
      }
    }
    for (const auto& st : kStep) {
      const int32_t x = cx + st[0];
      const int32_t y = cy + st[1];
      if (!contains(x, y)) continue;
      state(x, y);  // stamps the cell
      const std::size_t n = linear(x, y);
      if ((flags_[n] & kVisited) != 0) continue;
      if (!enterable(x, y)) continue;
      if (st[0] != 0 && st[1] != 0 && (!enterable(cx + st[0], cy) || !enterable(cx, cy + st[1]))) {
        continue;  // no corner cutting
      }
      flags_[n] = static_cast<uint8_t>(flags_[n] | kVisited);
      parent_[n] = c;
      queue_[tail++] = static_cast<int32_t>(n);
    }
  }
  if (found < 0) return result;

  // Shorten the parent chain (target first) by line of sight, then reverse into path_.
  uint32_t count = 0;
  int32_t anchor = found;
  path_[count++] = centre_of(found % nx_, found / nx_);
  int32_t last_visible = found;
  int32_t steps = 0;
  for (int32_t c = parent_[static_cast<std::size_t>(found)]; c >= 0;
       c = parent_[static_cast<std::size_t>(c)]) {
    ++steps;
    const bool last = parent_[static_cast<std::size_t>(c)] < 0;
    const bool visible = steps <= kMaxSegmentCells &&
                         line_of_sight(anchor % nx_, anchor / nx_, c % nx_, c / nx_);
    if (!visible) {
      if (count >= config_.max_path_points) {
        result.status = FrontierStatus::kPathTooLong;
        return result;
      }
      path_[count++] = centre_of(last_visible % nx_, last_visible / nx_);
      anchor = last_visible;
      steps = 1;  // c is next to the new anchor
    }
    last_visible = c;
    if (last) break;
  }
  if (found != static_cast<int32_t>(s)) {
    if (count >= config_.max_path_points) {
      result.status = FrontierStatus::kPathTooLong;
      return result;
    }
    path_[count++] = from_m;
  }
  std::reverse(path_.begin(), path_.begin() + count);
  result.status = FrontierStatus::kFound;
  result.path_count = count;
  result.target_m = path_[count - 1];
  for (uint32_t i = 1; i < count; ++i) result.length_m += (path_[i] - path_[i - 1]).norm();
  return result;
}

}  // namespace adit
