// plot: charts written as PNG decode (platform/image_io's reader) with the requested size,
// series colours appear inside the plot area where the data is, ticks are sane, bad sizes
// and paths give errors.
// tools/adit is a program, not a library: its plot.cpp is compiled into this test.
#include "tools/adit/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "platform/image_io.h"
#include "tests/tests_support/test_support.h"

namespace adit::plot {
namespace {

int count_colour(const Canvas& c, Rgb col, const Rect& r) {
  int n = 0;
  for (int32_t y = r.y; y < r.y + r.height; ++y) {
    for (int32_t x = r.x; x < r.x + r.width; ++x) n += c.at(x, y) == col ? 1 : 0;
  }
  return n;
}

TEST(Plot, TicksAndLabels) {
  const std::vector<double> lin = ticks(0.0, 10.0, false);
  ASSERT_GE(lin.size(), 3u);
  EXPECT_LE(lin.size(), 12u);
  EXPECT_DOUBLE_EQ(lin.front(), 0.0);
  const std::vector<double> lg = ticks(0.01, 1000.0, true);
  ASSERT_EQ(lg.size(), 6u);
  EXPECT_NEAR(lg[0], 0.01, 1e-12);
  EXPECT_NEAR(lg[5], 1000.0, 1e-9);
  EXPECT_TRUE(ticks(1.0, 1.0, false).empty());
  EXPECT_TRUE(ticks(-1.0, 1.0, true).empty());
  EXPECT_EQ(tick_label(0.5), "0.5");
  EXPECT_EQ(tick_label(100.0), "100");
  EXPECT_EQ(tick_label(0.25), "0.25");
  EXPECT_EQ(Canvas::text_width("ab"), 11);
}

TEST(Plot, TextInksPixels) {
  Canvas c(64, 32);
  c.text(2, 2, "P99.9 10%", kBlack);
  EXPECT_GT(count_colour(c, kBlack, Rect{0, 0, 64, 32}), 20);
  Canvas v(32, 64);
  v.text_vertical(2, 60, "MS", kBlack);
  EXPECT_GT(count_colour(v, kBlack, Rect{0, 0, 32, 64}), 10);
}

TEST(Plot, HistogramAndTimeSeriesPngsDecodeWithSeriesWhereTheDataIs) {
  const std::string dir = test::make_temp_dir();
  // Log-scale histogram: two series, one around 1 ms, one around 10 ms.
  std::vector<double> a, b;
  for (int i = 0; i < 1000; ++i) {
    a.push_back(1.0 + 0.001 * i);
    b.push_back(10.0 + 0.01 * i);
  }
  Chart h;
  h.title = "latency";
  h.x = Axis{"ms", true, 0.1, 100.0};
  h.y = Axis{"frames", true, 0.5, 2000.0};
  h.series.push_back(histogram_series("fast", a, 0.1, 100.0, 60, true));
  h.series.push_back(histogram_series("slow", b, 0.1, 100.0, 60, true));
  Canvas c(640, 400);
  const Rect area{0, 0, 640, 400};
  draw_chart(c, area, h);
  const Rect p = plot_area(area);
  // Series 0's ink lies in the left half of the log axis (1..2 ms: 1/3 of the way),
  // series 1's further right (10..20 ms: 2/3 of the way).
  const Rect left{p.x, p.y, p.width / 2, p.height}, right{p.x + p.width / 2, p.y, p.width / 2, p.height};
  EXPECT_GT(count_colour(c, palette(0), left), 20);
  EXPECT_GT(count_colour(c, palette(1), right), 20);
  const std::string hist_png = dir + "/hist.png";
  ASSERT_TRUE(write_png(c, hist_png).has_value());
  Expected<GrayImage> back = read_png(hist_png);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(back->width, 640);
  EXPECT_EQ(back->height, 400);
  int dark = 0;
  for (uint8_t v : back->value) dark += v < 200 ? 1 : 0;
  EXPECT_GT(dark, 500);

  // Time series: value over frame index, a constant 5 and a ramp.
  Chart t;
  t.title = "over time";
  t.x.label = "frame";
  t.y.label = "ms";
  Series flat{"flat", {}, {}, SeriesStyle::kLine}, ramp{"ramp", {}, {}, SeriesStyle::kLine};
  for (int i = 0; i < 200; ++i) {
    flat.x.push_back(i);
    flat.y.push_back(5.0);
    ramp.x.push_back(i);
    ramp.y.push_back(0.1 * i);
  }
  t.series = {flat, ramp};
  Canvas tc(800, 300);
  draw_chart(tc, Rect{0, 0, 800, 300}, t);
  const Rect tp = plot_area(Rect{0, 0, 800, 300});
  EXPECT_GT(count_colour(tc, palette(0), tp), 100);
  EXPECT_GT(count_colour(tc, palette(1), tp), 100);
  const std::string ts_png = dir + "/ts.png";
  ASSERT_TRUE(write_png(tc, ts_png).has_value());
  Expected<GrayImage> ts_back = read_png(ts_png);
  ASSERT_TRUE(ts_back.has_value());
  EXPECT_EQ(ts_back->width, 800);
  EXPECT_EQ(ts_back->height, 300);

  // Grouped bars.
  BarChart bars;
  bars.title = "jitter";
  bars.y_label = "us";
  bars.log_y = true;
  bars.categories = {"p50", "p99", "p99.9", "max"};
  bars.series_names = {"adit", "cyclictest"};
  bars.values = {{20, 40, 60, 80}, {10, 30, 50, 90}};
  Canvas bc(600, 300);
  draw_bars(bc, Rect{0, 0, 600, 300}, bars);
  EXPECT_GT(count_colour(bc, palette(0), plot_area(Rect{0, 0, 600, 300})), 200);
  EXPECT_GT(count_colour(bc, palette(1), plot_area(Rect{0, 0, 600, 300})), 200);
  const std::string bar_png = dir + "/bars.png";
  ASSERT_TRUE(write_png(bc, bar_png).has_value());
  EXPECT_TRUE(read_png(bar_png).has_value());

  for (const std::string& f : {hist_png, ts_png, bar_png}) std::remove(f.c_str());
  rmdir(dir.c_str());
}

TEST(Plot, BadSizeAndBadPathAreErrors) {
  Canvas tiny(4, 4);
  EXPECT_EQ(tiny.width(), 0);
  EXPECT_FALSE(write_png(tiny, "/nonexistent-dir/never.png").has_value());
  Canvas ok(32, 32);
  EXPECT_FALSE(write_png(ok, "/nonexistent-dir/x.png").has_value());
  // Empty and non-finite data draw axes without crashing.
  Chart empty;
  Series nan_series{"nan", {1.0, NAN}, {NAN, 2.0}, SeriesStyle::kLine};
  empty.series.push_back(nan_series);
  draw_chart(ok, Rect{0, 0, 32, 32}, empty);
}

}  // namespace
}  // namespace adit::plot
