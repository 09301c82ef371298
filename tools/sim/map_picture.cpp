#include "tools/sim/map_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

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

// A 5 x 7 pixel font for the legend and the scale bar: lower-case letters, digits, '-',
// '.', ' '. Each glyph is 7 rows of 5 bits (bit 4 the left column).
struct Glyph {
  char c;
  uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}}, {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
    {'c', {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}}, {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}}, {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'g', {0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E}}, {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}}, {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C}},
    {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}}, {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}}, {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}}, {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
    {'q', {0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01}}, {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}}, {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}}, {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A}}, {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
    {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}}, {'z', {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}}, {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
};

// Text at (x, y) (top left), each font pixel drawn as scale x scale; returns the width.
int32_t draw_text(Canvas& c, int32_t x, int32_t y, const char* text, int32_t scale) {
  int32_t cx = x;
  for (const char* t = text; *t != '\0'; ++t) {
    const Glyph* g = nullptr;
    for (const Glyph& f : kFont) {
      if (f.c == *t) g = &f;
    }
    if (g != nullptr) {
      for (int32_t r = 0; r < 7; ++r)
        for (int32_t b = 0; b < 5; ++b)
          if ((g->rows[r] >> (4 - b)) & 1)
            for (int32_t sy = 0; sy < scale; ++sy)
              for (int32_t sx = 0; sx < scale; ++sx) c.put(cx + b * scale + sx, y + r * scale + sy, 0, 0, 0);
    }
    cx += 6 * scale;
  }
  return cx - x;
}

void fill_box(Canvas& c, int32_t x0, int32_t y0, int32_t x1, int32_t y1, uint8_t r, uint8_t g, uint8_t b) {
  for (int32_t y = y0; y <= y1; ++y)
    for (int32_t x = x0; x <= x1; ++x) c.put(x, y, r, g, b);
}

void cross(Canvas& c, int32_t x, int32_t y, int32_t half) {
  for (int32_t d = -half; d <= half; ++d) {
    c.dot(x + d, y + d, 1, 220, 20, 20);
    c.dot(x + d, y - d, 1, 220, 20, 20);
  }
}

void ring(Canvas& c, int32_t x, int32_t y, double r) {
  for (int32_t a = 0; a < 32; ++a) {
    const double q = a * (2.0 * 3.14159265358979 / 32.0);
    c.dot(x + static_cast<int32_t>(std::lround(r * std::cos(q))),
          y + static_cast<int32_t>(std::lround(r * std::sin(q))), 1, 230, 0, 200);
  }
}

void diamond(Canvas& c, int32_t x, int32_t y, int32_t half) {
  for (int32_t dy = -half; dy <= half; ++dy)
    for (int32_t dx = -half; dx <= half; ++dx)
      if (std::abs(dx) + std::abs(dy) <= half) c.put(x + dx, y + dy, 240, 120, 0);
}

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
  for (const auto& [from, to] : marks.choices_m) {
    int32_t ax, ay, bx, by;
    to_px(from, &ax, &ay);
    to_px(to, &bx, &by);
    const int32_t n = std::max({1, std::abs(bx - ax), std::abs(by - ay)});
    for (int32_t i = 0; i <= n; ++i) {
      if ((i / 4) % 2 == 1) continue;  // dashed
      c.put(ax + (bx - ax) * i / n, ay + (by - ay) * i / n, 240, 120, 0);
    }
    diamond(c, bx, by, 4);
  }
  for (const auto& p : marks.dead_ends_m) {
    int32_t x, y;
    to_px(p, &x, &y);
    cross(c, x, y, 5);
  }
  for (const auto& p : marks.collisions_m) {
    int32_t x, y;
    to_px(p, &x, &y);
    ring(c, x, y, 6.0);
  }
  if (marks.start_m.allFinite()) {
    int32_t x, y;
    to_px(marks.start_m, &x, &y);
    for (int32_t dy = -4; dy <= 4; ++dy)
      for (int32_t dx = -4; dx <= 4; ++dx) c.put(x + dx, y + dy, 250, 140, 0);
  }

  // Legend (top left) of the marks drawn, and a scale bar (bottom left). Text is scaled
  // with the picture so that it stays readable on a 4000-pixel one.
  const int32_t s = std::max(1, std::min(c.w, c.h) / 400);
  struct Entry {
    const char* label;
    int kind;
  };
  Entry entries[7];
  int n_entries = 0;
  if (!marks.trajectory_m.empty()) entries[n_entries++] = {"trajectory", 0};
  if (!marks.endpoints_m.empty()) entries[n_entries++] = {"end-point", 1};
  if (!marks.dead_ends_m.empty()) entries[n_entries++] = {"dead end", 2};
  if (!marks.choices_m.empty()) entries[n_entries++] = {"target chosen there", 3};
  if (!marks.collisions_m.empty()) entries[n_entries++] = {"collision", 4};
  if (marks.start_m.allFinite()) entries[n_entries++] = {"start", 5};
  const int32_t row_h = 11 * s;
  const int32_t box_w = 24 * s + 6 * s * 19;
  if (n_entries > 0 && c.w > box_w + 8 && c.h > row_h * n_entries + 8) {
    const int32_t lx0 = 4, ly0 = 4;
    const int32_t lx1 = lx0 + box_w, ly1 = ly0 + row_h * n_entries + 4 * s;
    fill_box(c, lx0, ly0, lx1, ly1, 0, 0, 0);
    fill_box(c, lx0 + 1, ly0 + 1, lx1 - 1, ly1 - 1, 255, 255, 255);
    for (int i = 0; i < n_entries; ++i) {
      const int32_t cy = ly0 + 2 * s + row_h * i + row_h / 2;
      const int32_t cx = lx0 + 10 * s;
      switch (entries[i].kind) {
        case 0: fill_box(c, cx - 6 * s, cy - 1, cx + 6 * s, cy + 1, 30, 90, 230); break;
        case 1: c.dot(cx, cy, 2, 20, 170, 40); break;
        case 2: cross(c, cx, cy, 4); break;
        case 3: diamond(c, cx, cy, 4); break;
        case 4: ring(c, cx, cy, 4.0); break;
        default: fill_box(c, cx - 4, cy - 4, cx + 4, cy + 4, 250, 140, 0); break;
      }
      draw_text(c, lx0 + 20 * s, cy - 3 * s, entries[i].label, s);
    }
  }
  // The longest of 1-2-5 steps of metres under a quarter of the width.
  const double m_per_px = mc.resolution_m * k;
  double bar_m = 1.0;
  for (double m : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0}) {
    if (m / m_per_px <= 0.25 * c.w) bar_m = m;
  }
  const auto bar_px = static_cast<int32_t>(std::lround(bar_m / m_per_px));
  if (bar_px >= 4 && c.h > 20 * s) {
    const int32_t x0b = 8, yb = c.h - 6 * s;
    fill_box(c, x0b, yb - s, x0b + bar_px, yb + s, 0, 0, 0);
    fill_box(c, x0b, yb - 4 * s, x0b + s, yb + s, 0, 0, 0);
    fill_box(c, x0b + bar_px - s, yb - 4 * s, x0b + bar_px, yb + s, 0, 0, 0);
    char label[32];
    std::snprintf(label, sizeof label, bar_m < 1.0 ? "%.1f m" : "%.0f m", bar_m);
    const int32_t text_w = 6 * s * static_cast<int32_t>(std::strlen(label));
    fill_box(c, x0b + 2 * s, yb - 13 * s, x0b + 2 * s + text_w + 2 * s, yb - 5 * s, 255, 255, 255);
    draw_text(c, x0b + 3 * s, yb - 12 * s, label, s);
  }
  return write_png_rgb(path, c.w, c.h, c.rgb.data());
}

}  // namespace adit::sim
