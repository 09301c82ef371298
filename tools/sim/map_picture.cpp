#include "tools/sim/map_picture.h"

#include <algorithm>
#include <cmath>

#include "platform/image_io.h"

namespace adit::sim {

namespace {

struct Canvas {
  int32_t w = 0, h = 0;
  std::vector<uint8_t> rgb;
  void put(int32_t x, int32_t y, uint8_t r, uint8_t g, uint8_t b) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                           static_cast<std::size_t>(x)) * 3;
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
  void dot(int32_t x, int32_t y, int32_t radius, uint8_t r, uint8_t g, uint8_t b) {
    for (int32_t dy = -radius; dy <= radius; ++dy)
      for (int32_t dx = -radius; dx <= radius; ++dx)
        if (dx * dx + dy * dy <= radius * radius) put(x + dx, y + dy, r, g, b);
  }
};

}  // namespace

Status write_map_picture(const std::string& path, const OccupancyMap& map,
                         const PictureMarks& marks, const PictureConfig& config) {
  if (!(config.margin_m >= 0.0) || config.max_side_px < 16)
    return make_error("map picture: margin_m must be >= 0 and max_side_px >= 16");
  const OccupancyMapConfig& mc = map.config();
  // Bounding box of the known cells, within the blocks the map has taken.
  int32_t bx0 = 0, by0 = 0, bx1 = -1, by1 = -1;
  if (!map.known_bounds(bx0, by0, bx1, by1)) {
    return make_error("map picture: " + path + ": the map has no known cell");
  }
  int32_t x0 = bx1 + 1, y0 = by1 + 1, x1 = bx0 - 1, y1 = by0 - 1;
  for (int32_t y = by0; y <= by1; ++y)
    for (int32_t x = bx0; x <= bx1; ++x)
      if (map.value(x, y) != kMapUnknown) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  if (x1 < x0) return make_error("map picture: " + path + ": the map has no known cell");
  const auto margin = static_cast<int32_t>(std::ceil(config.margin_m / mc.resolution_m));
  x0 -= margin;
  y0 -= margin;
  x1 += margin;
  y1 += margin;
  const int32_t side = std::max(x1 - x0 + 1, y1 - y0 + 1);
  const int32_t k = (side + config.max_side_px - 1) / config.max_side_px;  // cells per pixel
  Canvas c;
  c.w = (x1 - x0 + 1 + k - 1) / k;
  c.h = (y1 - y0 + 1 + k - 1) / k;
  c.rgb.assign(static_cast<std::size_t>(c.w) * static_cast<std::size_t>(c.h) * 3, 0);
  // Each pixel shows the most occupied cell of its block (walls survive shrinking).
  for (int32_t py = 0; py < c.h; ++py)
    for (int32_t px = 0; px < c.w; ++px) {
      int best = -1;
      for (int32_t by = 0; by < k; ++by)
        for (int32_t bx = 0; bx < k; ++bx) {
          const int32_t x = x0 + px * k + bx;
          const int32_t y = y0 + py * k + by;
          if (x > x1 || y > y1) continue;
          const uint8_t v = map.value(x, y);
          best = std::max(best, v == kMapUnknown ? -1 : static_cast<int>(v));
        }
      // Image row 0 at the top: world y up.
      const int32_t row = c.h - 1 - py;
      if (best < 0) {
        c.put(px, row, 160, 160, 170);
      } else {
        const auto g = static_cast<uint8_t>(255 - (255 * best) / 100);
        c.put(px, row, g, g, g);
      }
    }
  auto to_px = [&](const Eigen::Vector2d& p, int32_t* x, int32_t* y) {
    const double gx = (p.x() - mc.origin_m.x()) / mc.resolution_m - x0;
    const double gy = (p.y() - mc.origin_m.y()) / mc.resolution_m - y0;
    *x = static_cast<int32_t>(std::floor(gx / k));
    *y = c.h - 1 - static_cast<int32_t>(std::floor(gy / k));
  };
  const auto& t = marks.trajectory_m;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double len = (t[i] - t[i - 1]).norm();
    const int steps = std::max(1, static_cast<int>(len / (0.5 * mc.resolution_m * k)));
    for (int s = 0; s <= steps; ++s) {
      int32_t x, y;
      to_px(t[i - 1] + (t[i] - t[i - 1]) * (static_cast<double>(s) / steps), &x, &y);
      c.dot(x, y, 1, 30, 90, 230);
    }
  }
  for (const auto& p : marks.endpoints_m) {
    int32_t x, y;
    to_px(p, &x, &y);
    c.dot(x, y, 2, 20, 170, 40);
  }
  for (const auto& p : marks.dead_ends_m) {
    int32_t x, y;
    to_px(p, &x, &y);
    for (int32_t d = -5; d <= 5; ++d) {
      c.dot(x + d, y + d, 1, 220, 20, 20);
      c.dot(x + d, y - d, 1, 220, 20, 20);
    }
  }
  for (const auto& p : marks.collisions_m) {
    int32_t x, y;
    to_px(p, &x, &y);
    for (int32_t a = 0; a < 32; ++a) {
      const double r = 6.0;
      const double q = a * (2.0 * 3.14159265358979 / 32.0);
      c.dot(x + static_cast<int32_t>(std::lround(r * std::cos(q))),
            y + static_cast<int32_t>(std::lround(r * std::sin(q))), 1, 230, 0, 200);
    }
  }
  if (marks.start_m.allFinite()) {
    int32_t x, y;
    to_px(marks.start_m, &x, &y);
    for (int32_t dy = -4; dy <= 4; ++dy)
      for (int32_t dx = -4; dx <= 4; ++dx) c.put(x + dx, y + dy, 250, 140, 0);
  }
  return write_png_rgb(path, c.w, c.h, c.rgb.data());
}

}  // namespace adit::sim
