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

}  // namespace adit::sim
