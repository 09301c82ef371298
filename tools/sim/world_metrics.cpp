#include "tools/sim/world_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace adit::sim {

double clearance_m(const World& w, const Eigen::Vector3d& p, double max_m) noexcept {
  if (!p.allFinite() || !(max_m > 0.0)) return 0.0;
  if (w.is_occupied(p.x(), p.y(), p.z())) return 0.0;
  const int32_t cx = w.cell_x(p.x());
  const int32_t cy = w.cell_y(p.y());
  const Band& b = w.band_of(cx, cy);
  double best = std::min({max_m, p.z() - static_cast<double>(b.floor_m),
                          static_cast<double>(b.ceiling_m) - p.z()});
  const double res = w.resolution_m();
  const auto reach = static_cast<int32_t>(std::ceil(best / res)) + 1;
  const Eigen::Vector2d o = w.origin_m();
  double best2 = best * best;
  for (int32_t iy = cy - reach; iy <= cy + reach; ++iy) {
    // Distance along y from p to the cell row's square.
    const double y0 = o.y() + iy * res;
    const double dy = std::max({0.0, y0 - p.y(), p.y() - (y0 + res)});
    if (dy * dy >= best2) continue;
    for (int32_t ix = cx - reach; ix <= cx + reach; ++ix) {
      if (w.cell_free(ix, iy)) {
        // A free cell with a lower ceiling or higher floor at p's height is rock there.
        const Band& nb = w.band_of(ix, iy);
        if (p.z() >= static_cast<double>(nb.floor_m) && p.z() < static_cast<double>(nb.ceiling_m))
          continue;
      }
      const double x0 = o.x() + ix * res;
      const double dx = std::max({0.0, x0 - p.x(), p.x() - (x0 + res)});
      best2 = std::min(best2, dx * dx + dy * dy);
    }
  }
  return std::sqrt(best2);
}

double planar_clearance_m(const World& w, const Eigen::Vector2d& p, double max_m) noexcept {
  if (!p.allFinite() || !(max_m > 0.0)) return 0.0;
  const int32_t cx = w.cell_x(p.x());
  const int32_t cy = w.cell_y(p.y());
  if (!w.cell_free(cx, cy)) return 0.0;
  const double res = w.resolution_m();
  const auto reach = static_cast<int32_t>(std::ceil(max_m / res)) + 1;
  const Eigen::Vector2d o = w.origin_m();
  double best2 = max_m * max_m;
  for (int32_t iy = cy - reach; iy <= cy + reach; ++iy) {
    const double y0 = o.y() + iy * res;
    const double dy = std::max({0.0, y0 - p.y(), p.y() - (y0 + res)});
    if (dy * dy >= best2) continue;
    for (int32_t ix = cx - reach; ix <= cx + reach; ++ix) {
      if (w.cell_free(ix, iy)) continue;
      const double x0 = o.x() + ix * res;
      const double dx = std::max({0.0, x0 - p.x(), p.x() - (x0 + res)});
      best2 = std::min(best2, dx * dx + dy * dy);
    }
  }
  return std::sqrt(best2);
}

Status check_flyable(const World& w, const Eigen::Vector2d& start, double radius_m) {
  char text[320];
  const double size_x = w.nx() * w.resolution_m();
  const double size_y = w.ny() * w.resolution_m();
  if (size_x < 2.0 * radius_m || size_y < 2.0 * radius_m) {
    std::snprintf(text, sizeof text,
                  "the map is %.2f m x %.2f m, smaller than the vehicle's disc of radius "
                  "astar.robot_radius_m = %.2f m: the vehicle cannot fly in it",
                  size_x, size_y, radius_m);
    return make_error(text);
  }
  const double clearance = planar_clearance_m(w, start, radius_m + w.resolution_m());
  if (clearance < radius_m) {
    std::snprintf(text, sizeof text,
                  "no free disc of astar.robot_radius_m = %.2f m around the start (%.2f, %.2f): "
                  "rock is %.2f m from it, so the vehicle cannot fly from there",
                  radius_m, start.x(), start.y(), clearance);
    return make_error(text);
  }
  return {};
}

std::vector<uint8_t> reachable_cells(const World& w, const Eigen::Vector2d& from) {
  const int32_t sx = w.cell_x(from.x());
  const int32_t sy = w.cell_y(from.y());
  if (!w.cell_free(sx, sy)) return {};
  const auto nx = static_cast<std::size_t>(w.nx());
  std::vector<uint8_t> seen(nx * static_cast<std::size_t>(w.ny()), 0);
  std::vector<std::pair<int32_t, int32_t>> stack{{sx, sy}};
  seen[static_cast<std::size_t>(sy) * nx + static_cast<std::size_t>(sx)] = 1;
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    const int32_t nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& q : nb) {
      if (!w.cell_free(q[0], q[1])) continue;
      uint8_t& s = seen[static_cast<std::size_t>(q[1]) * nx + static_cast<std::size_t>(q[0])];
      if (s) continue;
      s = 1;
      stack.emplace_back(q[0], q[1]);
    }
  }
  return seen;
}

std::vector<uint8_t> seeable_cells(const World& w, const Eigen::Vector2d& from, double disc_radius_m,
                                   double range_m) {
  const int32_t sx = w.cell_x(from.x());
  const int32_t sy = w.cell_y(from.y());
  if (!w.cell_free(sx, sy)) return {};
  const auto nx = static_cast<std::size_t>(w.nx());
  const std::size_t n = nx * static_cast<std::size_t>(w.ny());
  auto at = [nx](int32_t x, int32_t y) { return static_cast<std::size_t>(y) * nx + static_cast<std::size_t>(x); };
  // 1: disc-reachable; 2: seen only. The start cell counts as reachable whatever its clearance.
  std::vector<uint8_t> out(n, 0);
  const double res = w.resolution_m();
  const auto block = std::max<int32_t>(1, static_cast<int32_t>(std::lround(1.0 / res)));
  const int32_t bnx = (w.nx() + block - 1) / block;
  std::vector<uint8_t> block_sampled(static_cast<std::size_t>(bnx) * static_cast<std::size_t>((w.ny() + block - 1) / block), 0);
  std::vector<std::pair<int32_t, int32_t>> samples;
  std::vector<std::pair<int32_t, int32_t>> stack{{sx, sy}};
  out[at(sx, sy)] = 1;
  auto disc_free = [&](int32_t x, int32_t y) {
    return w.cell_free(x, y) && planar_clearance_m(w, w.cell_center(x, y), disc_radius_m + res) >= disc_radius_m;
  };
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    uint8_t& b = block_sampled[static_cast<std::size_t>(y / block) * static_cast<std::size_t>(bnx) +
                               static_cast<std::size_t>(x / block)];
    if (b == 0) {
      b = 1;
      samples.emplace_back(x, y);
    }
    const int32_t nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& q : nb) {
      if (!w.contains(q[0], q[1]) || out[at(q[0], q[1])] != 0 || !disc_free(q[0], q[1])) continue;
      out[at(q[0], q[1])] = 1;
      stack.emplace_back(q[0], q[1]);
    }
  }
  constexpr int kRays = 720;
  const double step = 0.7 * res;
  for (const auto& [x, y] : samples) {
    const Eigen::Vector2d c = w.cell_center(x, y);
    for (int k = 0; k < kRays; ++k) {
      const double a = 2.0 * 3.14159265358979323846 * k / kRays;
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      for (double s = step; s <= range_m; s += step) {
        const Eigen::Vector2d p = c + s * d;
        const int32_t px = w.cell_x(p.x());
        const int32_t py = w.cell_y(p.y());
        if (!w.cell_free(px, py)) break;
        uint8_t& o = out[at(px, py)];
        if (o == 0) o = 2;
      }
    }
  }
  for (uint8_t& o : out) o = o != 0 ? 1 : 0;
  return out;
}

}  // namespace adit::sim
