#pragma once
// Small raster charts for `adit profile`: an RGB canvas with lines, rectangles and text in
// a built-in 5x7 bitmap font (digits, letters shown as capitals, and . - % : / ( ) _ , + =
// < > * #), x-y charts with linear or log axes, ticks with numeric labels and a legend,
// grouped bar charts, and a PNG writer (platform/image_io.h). Tool use only: allocates.
// Thread-safety: reentrant (no globals besides the constant font table).
#include <cstdint>
#include <string>
#include <vector>

#include "memory/expected.h"

namespace adit::plot {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const noexcept { return r == o.r && g == o.g && b == o.b; }
};

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrid{225, 225, 225};
// Distinct series colours (index modulo the count).
Rgb palette(std::size_t i) noexcept;

class Canvas {
 public:
  // width, height in pixels, 16..8192 each (bad sizes give an empty 0x0 canvas).
  Canvas(int32_t width, int32_t height, Rgb background = kWhite);
  int32_t width() const noexcept { return width_; }
  int32_t height() const noexcept { return height_; }
  const std::vector<uint8_t>& rgb() const noexcept { return rgb_; }
  Rgb at(int32_t x, int32_t y) const noexcept;  // background colour outside the canvas

  void set(int32_t x, int32_t y, Rgb c) noexcept;  // clipped
  void fill_rect(int32_t x0, int32_t y0, int32_t x1, int32_t y1, Rgb c) noexcept;  // inclusive
  void line(int32_t x0, int32_t y0, int32_t x1, int32_t y1, Rgb c, int32_t thickness = 1) noexcept;
  // Text with its top-left corner at (x, y); scale 1 = 5x7 glyphs on a 6x9 cell.
  void text(int32_t x, int32_t y, const std::string& s, Rgb c, int32_t scale = 1) noexcept;
  static int32_t text_width(const std::string& s, int32_t scale = 1) noexcept;
  static int32_t text_height(int32_t scale = 1) noexcept { return 7 * scale; }
  // Text rotated 90 degrees counter-clockwise (for a y-axis label), reading bottom to top,
  // its bottom-left corner at (x, y).
  void text_vertical(int32_t x, int32_t y, const std::string& s, Rgb c, int32_t scale = 1) noexcept;

 private:
  int32_t width_ = 0, height_ = 0;
  Rgb background_;
  std::vector<uint8_t> rgb_;
};

struct Axis {
  std::string label;
  bool log = false;      // log10 scale; values <= 0 are drawn at the axis minimum
  double min = 0.0;      // min >= max: chosen from the data
  double max = 0.0;
};

enum class SeriesStyle : uint8_t { kLine, kStep, kPoints };

struct Series {
  std::string name;
  std::vector<double> x, y;  // same length; non-finite points are skipped
  SeriesStyle style = SeriesStyle::kLine;
};

struct Chart {
  std::string title;
  Axis x, y;
  std::vector<Series> series;  // colour i = palette(i)
};

struct Rect {
  int32_t x = 0, y = 0, width = 0, height = 0;
};

// The pixel rectangle inside the axes that draw_chart would use for `area` (for tests).
Rect plot_area(const Rect& area) noexcept;
// Title, axes with ticks and numeric labels, grid, series and legend inside `area`.
void draw_chart(Canvas& canvas, const Rect& area, const Chart& chart);

// Grouped bars: values[s][c] is series s in category c; bars of one category side by side.
struct BarChart {
  std::string title;
  std::string y_label;
  bool log_y = false;
  std::vector<std::string> categories;
  std::vector<std::string> series_names;
  std::vector<std::vector<double>> values;
};
void draw_bars(Canvas& canvas, const Rect& area, const BarChart& chart);

// A histogram as a kStep series: `bins` bins between lo and hi (log-spaced when log_x, lo > 0
// then); x = bin centres, y = counts. Samples outside [lo, hi] go to the end bins.
Series histogram_series(const std::string& name, const std::vector<double>& samples, double lo,
                        double hi, int bins, bool log_x);

// Tick positions for an axis range: decades (and 2, 5 within them when few) for log,
// 1-2-5 steps for linear, 3..10 ticks. Exposed for the tests.
std::vector<double> ticks(double min, double max, bool log);
std::string tick_label(double v);  // shortest of %g forms, e.g. "0.5", "100", "1e+06"

Status write_png(const Canvas& canvas, const std::string& path);

}  // namespace adit::plot
