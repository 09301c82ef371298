#include "tools/adit/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "platform/image_io.h"

namespace adit::plot {
namespace {

// 5x7 glyphs, 7 rows of 5 columns, '#' = ink. Lower-case letters use the capitals.
struct Glyph {
  char c;
  const char* rows[7];
};

constexpr Glyph kFont[] = {
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'<', {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."}},
    {'>', {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."}},
    {'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
    {'#', {".#.#.", ".#.#.", "#####", ".#.#.", "#####", ".#.#.", ".#.#."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
};

const Glyph* find_glyph(char c) noexcept {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont) {
    if (g.c == c) return &g;
  }
  return c == ' ' ? nullptr : find_glyph('?');
}

constexpr int32_t kCellW = 6;  // glyph 5 + 1 spacing

constexpr Rgb kPalette[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                            {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};

// Margins of a chart inside its area (pixels): room for tick labels, axis labels, title.
constexpr int32_t kLeft = 64, kRight = 16, kTop = 26, kBottom = 40;

double to_axis(double v, bool log) { return log ? std::log10(v) : v; }

// Data range of an axis over all series (finite, and > 0 on a log axis), padded.
void resolve_range(Axis& a, const std::vector<Series>& series, bool is_x) {
  if (a.min < a.max && (!a.log || a.min > 0.0)) return;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const Series& s : series) {
    for (double v : is_x ? s.x : s.y) {
      if (!std::isfinite(v) || (a.log && v <= 0.0)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(lo <= hi)) {
    lo = a.log ? 1.0 : 0.0;
    hi = a.log ? 10.0 : 1.0;
  }
  if (a.log) {
    lo = std::pow(10.0, std::floor(std::log10(lo)));
    hi = std::pow(10.0, std::ceil(std::log10(hi * 1.3)));  // headroom for labels
    if (hi <= lo) hi = lo * 10.0;
  } else {
    if (!is_x && lo > 0.0) lo = 0.0;  // value axes start at 0
    if (hi <= lo) hi = lo + 1.0;
    if (!is_x) hi += 0.05 * (hi - lo);
  }
  a.min = lo;
  a.max = hi;
}

struct Mapper {
  Rect r;
  Axis x, y;
  int32_t px(double v) const {
    if (x.log && v <= 0.0) v = x.min;
    const double t = (to_axis(v, x.log) - to_axis(x.min, x.log)) /
                     (to_axis(x.max, x.log) - to_axis(x.min, x.log));
    return r.x + static_cast<int32_t>(std::lround(std::clamp(t, -0.02, 1.02) * (r.width - 1)));
  }
  int32_t py(double v) const {
    if (y.log && v <= 0.0) v = y.min;
    const double t = (to_axis(v, y.log) - to_axis(y.min, y.log)) /
                     (to_axis(y.max, y.log) - to_axis(y.min, y.log));
    return r.y + r.height - 1 -
           static_cast<int32_t>(std::lround(std::clamp(t, -0.02, 1.02) * (r.height - 1)));
  }
};

void draw_frame_and_labels(Canvas& c, const Rect& area, const Rect& p, const std::string& title,
                           const std::string& x_label, const std::string& y_label) {
  c.text(area.x + (area.width - Canvas::text_width(title, 2)) / 2, area.y + 4, title, kBlack, 2);
  c.text(p.x + (p.width - Canvas::text_width(x_label)) / 2, p.y + p.height + 24, x_label, kBlack);
  c.text_vertical(area.x + 4, p.y + (p.height + Canvas::text_width(y_label)) / 2, y_label, kBlack);
}

void draw_box(Canvas& c, const Rect& p) {
  c.line(p.x, p.y, p.x + p.width - 1, p.y, kBlack);
  c.line(p.x, p.y + p.height - 1, p.x + p.width - 1, p.y + p.height - 1, kBlack);
  c.line(p.x, p.y, p.x, p.y + p.height - 1, kBlack);
  c.line(p.x + p.width - 1, p.y, p.x + p.width - 1, p.y + p.height - 1, kBlack);
}

void draw_y_ticks(Canvas& c, const Mapper& m) {
  for (double t : ticks(m.y.min, m.y.max, m.y.log)) {
    const int32_t y = m.py(t);
    c.line(m.r.x + 1, y, m.r.x + m.r.width - 2, y, kGrid);
    c.line(m.r.x - 4, y, m.r.x, y, kBlack);
    const std::string s = tick_label(t);
    c.text(m.r.x - 6 - Canvas::text_width(s), y - 3, s, kBlack);
  }
}

void draw_legend(Canvas& c, const Rect& p, const std::vector<std::string>& names) {
  int32_t widest = 0;
  for (const std::string& n : names) widest = std::max(widest, Canvas::text_width(n));
  if (names.empty()) return;
  const int32_t w = widest + 22, h = static_cast<int32_t>(names.size()) * 11 + 6;
  const int32_t x0 = p.x + p.width - w - 6, y0 = p.y + 6;
  c.fill_rect(x0, y0, x0 + w, y0 + h, kWhite);
  c.line(x0, y0, x0 + w, y0, kGrid);
  c.line(x0, y0 + h, x0 + w, y0 + h, kGrid);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int32_t y = y0 + 4 + static_cast<int32_t>(i) * 11;
    c.fill_rect(x0 + 4, y, x0 + 13, y + 7, palette(i));
    c.text(x0 + 18, y, names[i], kBlack);
  }
}

}  // namespace

Rgb palette(std::size_t i) noexcept { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

Canvas::Canvas(int32_t width, int32_t height, Rgb background) : background_(background) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192) return;
  width_ = width;
  height_ = height;
  rgb_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Rgb Canvas::at(int32_t x, int32_t y) const noexcept {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return background_;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) * 3;
  return Rgb{rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Canvas::set(int32_t x, int32_t y, Rgb c) noexcept {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) * 3;
  rgb_[i] = c.r;
  rgb_[i + 1] = c.g;
  rgb_[i + 2] = c.b;
}

void Canvas::fill_rect(int32_t x0, int32_t y0, int32_t x1, int32_t y1, Rgb c) noexcept {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_ - 1);
  y1 = std::min(y1, height_ - 1);
  for (int32_t y = y0; y <= y1; ++y) {
    for (int32_t x = x0; x <= x1; ++x) set(x, y, c);
  }
}

void Canvas::line(int32_t x0, int32_t y0, int32_t x1, int32_t y1, Rgb c, int32_t thickness) noexcept {
  // Bresenham; thickness as a square brush.
  const int32_t dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int32_t sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int32_t err = dx + dy;
  const int32_t lo = -(thickness - 1) / 2, hi = thickness / 2;
  for (int32_t guard = 0; guard < 40000; ++guard) {
    for (int32_t oy = lo; oy <= hi; ++oy) {
      for (int32_t ox = lo; ox <= hi; ++ox) set(x0 + ox, y0 + oy, c);
    }
    if (x0 == x1 && y0 == y1) break;
    const int32_t e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

int32_t Canvas::text_width(const std::string& s, int32_t scale) noexcept {
  return s.empty() ? 0 : (static_cast<int32_t>(s.size()) * kCellW - 1) * scale;
}

void Canvas::text(int32_t x, int32_t y, const std::string& s, Rgb c, int32_t scale) noexcept {
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Glyph* g = find_glyph(s[k]);
    const int32_t gx = x + static_cast<int32_t>(k) * kCellW * scale;
    if (g == nullptr) continue;
    for (int32_t row = 0; row < 7; ++row) {
      for (int32_t col = 0; col < 5; ++col) {
        if (g->rows[row][col] != '#') continue;
        fill_rect(gx + col * scale, y + row * scale, gx + col * scale + scale - 1,
                  y + row * scale + scale - 1, c);
      }
    }
  }
}

void Canvas::text_vertical(int32_t x, int32_t y, const std::string& s, Rgb c, int32_t scale) noexcept {
  // Glyph column col -> screen row (y - along), glyph row -> screen column x + row.
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Glyph* g = find_glyph(s[k]);
    const int32_t along = static_cast<int32_t>(k) * kCellW * scale;
    if (g == nullptr) continue;
    for (int32_t row = 0; row < 7; ++row) {
      for (int32_t col = 0; col < 5; ++col) {
        if (g->rows[row][col] != '#') continue;
        const int32_t sx = x + row * scale, sy = y - along - col * scale;
        fill_rect(sx, sy - scale + 1, sx + scale - 1, sy, c);
      }
    }
  }
}

std::vector<double> ticks(double min, double max, bool log) {
  std::vector<double> out;
  if (!(min < max) || !std::isfinite(min) || !std::isfinite(max)) return out;
  if (log) {
    if (min <= 0.0) return out;
    const int lo = static_cast<int>(std::ceil(std::log10(min) - 1e-9));
    const int hi = static_cast<int>(std::floor(std::log10(max) + 1e-9));
    const int decades = hi - lo + 1;
    const int step = decades > 10 ? (decades + 9) / 10 : 1;
    for (int e = lo; e <= hi; e += step) out.push_back(std::pow(10.0, e));
    if (decades <= 2) {
      // Few decades: add 2 and 5 of each decade inside the range.
      std::vector<double> more;
      for (int e = lo - 1; e <= hi; ++e) {
        for (double m : {2.0, 5.0}) {
          const double v = m * std::pow(10.0, e);
          if (v >= min && v <= max) more.push_back(v);
        }
      }
      out.insert(out.end(), more.begin(), more.end());
      std::sort(out.begin(), out.end());
    }
    return out;
  }
  const double span = max - min;
  double step = std::pow(10.0, std::floor(std::log10(span)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double s = m * std::pow(10.0, std::floor(std::log10(span)));
    if (span / s <= 10.0) {
      step = s;
      break;
    }
  }
  if (span / step < 3.0) step /= (span / step < 1.5 ? 5.0 : 2.0);
  for (double v = std::ceil(min / step - 1e-9) * step; v <= max + step * 1e-9; v += step) {
    out.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
    if (out.size() > 20) break;
  }
  return out;
}

std::string tick_label(double v) {
  // The shortest exact %g form ("100" rather than "1e+02"); 6 digits when none is exact.
  char buf[32];
  if (std::fabs(v) >= 1.0 && std::fabs(v) < 1e6 && v == std::floor(v)) {
    std::snprintf(buf, sizeof buf, "%.0f", v);  // whole numbers as such: "10000", not "1e+04"
    return buf;
  }
  std::string best;
  for (int digits = 1; digits <= 6; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    const bool exact = std::fabs(std::strtod(buf, nullptr) - v) <= 1e-9 * std::max(1.0, std::fabs(v));
    if ((exact || digits == 6) && (best.empty() || std::string(buf).size() < best.size())) best = buf;
  }
  return best;
}

Rect plot_area(const Rect& area) noexcept {
  return Rect{area.x + kLeft, area.y + kTop, std::max(area.width - kLeft - kRight, 8),
              std::max(area.height - kTop - kBottom, 8)};
}

void draw_chart(Canvas& c, const Rect& area, const Chart& chart) {
  Mapper m;
  m.r = plot_area(area);
  m.x = chart.x;
  m.y = chart.y;
  resolve_range(m.x, chart.series, true);
  resolve_range(m.y, chart.series, false);
  draw_frame_and_labels(c, area, m.r, chart.title, chart.x.label, chart.y.label);
  draw_y_ticks(c, m);
  for (double t : ticks(m.x.min, m.x.max, m.x.log)) {
    const int32_t x = m.px(t);
    c.line(x, m.r.y + 1, x, m.r.y + m.r.height - 2, kGrid);
    c.line(x, m.r.y + m.r.height, x, m.r.y + m.r.height + 3, kBlack);
    const std::string s = tick_label(t);
    c.text(x - Canvas::text_width(s) / 2, m.r.y + m.r.height + 8, s, kBlack);
  }
  std::vector<std::string> names;
  for (std::size_t si = 0; si < chart.series.size(); ++si) {
    const Series& s = chart.series[si];
    names.push_back(s.name);
    const Rgb col = palette(si);
    bool have_prev = false;
    int32_t px = 0, py = 0;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have_prev = false;
        continue;
      }
      const int32_t x = m.px(s.x[i]), y = m.py(s.y[i]);
      switch (s.style) {
        case SeriesStyle::kPoints:
          c.fill_rect(x - 1, y - 1, x + 1, y + 1, col);
          break;
        case SeriesStyle::kLine:
          if (have_prev) c.line(px, py, x, y, col, 2);
          else c.fill_rect(x, y, x + 1, y + 1, col);
          break;
        case SeriesStyle::kStep:
          if (have_prev) {
            c.line(px, py, x, py, col, 2);
            c.line(x, py, x, y, col, 2);
          } else {
            c.fill_rect(x, y, x + 1, y + 1, col);
          }
          break;
      }
      have_prev = true;
      px = x;
      py = y;
    }
  }
  draw_box(c, m.r);
  draw_legend(c, m.r, names);
}

void draw_bars(Canvas& c, const Rect& area, const BarChart& chart) {
  Mapper m;
  m.r = plot_area(area);
  m.y.log = chart.log_y;
  std::vector<Series> as_series(1);
  for (const auto& row : chart.values) as_series[0].y.insert(as_series[0].y.end(), row.begin(), row.end());
  resolve_range(m.y, as_series, false);
  draw_frame_and_labels(c, area, m.r, chart.title, "", chart.y_label);
  draw_y_ticks(c, m);
  const std::size_t cats = chart.categories.size(), ns = chart.values.size();
  if (cats > 0 && ns > 0) {
    const int32_t group_w = m.r.width / static_cast<int32_t>(cats);
    const int32_t bar_w = std::max(2, (group_w * 3 / 4) / static_cast<int32_t>(ns));
    for (std::size_t ci = 0; ci < cats; ++ci) {
      const int32_t gx = m.r.x + static_cast<int32_t>(ci) * group_w + group_w / 8;
      for (std::size_t si = 0; si < ns; ++si) {
        if (ci >= chart.values[si].size()) continue;
        const double v = chart.values[si][ci];
        if (!std::isfinite(v)) continue;
        const int32_t x0 = gx + static_cast<int32_t>(si) * bar_w;
        c.fill_rect(x0, m.py(v), x0 + bar_w - 2, m.r.y + m.r.height - 2, palette(si));
        const std::string s = tick_label(std::round(v * 100.0) / 100.0);
        c.text(x0 + (bar_w - Canvas::text_width(s)) / 2, m.py(v) - 10, s, kBlack);
      }
      const std::string& name = chart.categories[ci];
      c.text(m.r.x + static_cast<int32_t>(ci) * group_w + (group_w - Canvas::text_width(name)) / 2,
             m.r.y + m.r.height + 8, name, kBlack);
    }
  }
  draw_box(c, m.r);
  draw_legend(c, m.r, chart.series_names);
}

Series histogram_series(const std::string& name, const std::vector<double>& samples, double lo,
                        double hi, int bins, bool log_x) {
  Series s;
  s.name = name;
  s.style = SeriesStyle::kStep;
  if (bins < 1 || !(lo < hi) || (log_x && lo <= 0.0)) return s;
  const double a = to_axis(lo, log_x), b = to_axis(hi, log_x);
  std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
  for (double v : samples) {
    if (!std::isfinite(v)) continue;
    const double t = log_x && v <= 0.0 ? 0.0 : (to_axis(v, log_x) - a) / (b - a);
    const int i = std::clamp(static_cast<int>(std::floor(t * bins)), 0, bins - 1);
    counts[static_cast<std::size_t>(i)] += 1.0;
  }
  // Step edges: each bin drawn from its left edge to its right edge.
  for (int i = 0; i <= bins; ++i) {
    const double e = a + (b - a) * i / bins;
    s.x.push_back(log_x ? std::pow(10.0, e) : e);
    s.y.push_back(counts[static_cast<std::size_t>(std::min(i, bins - 1))]);
  }
  return s;
}

Status write_png(const Canvas& canvas, const std::string& path) {
  if (canvas.width() == 0) return make_error(path + ": empty canvas (bad size)");
  return write_png_rgb(path, canvas.width(), canvas.height(), canvas.rgb().data());
}

}  // namespace adit::plot
