#include "tools/sim/forest_world.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tools/sim/split_mix64.h"

namespace adit::sim {

namespace {
constexpr double kFenceM = 0.3;        // rock fence thickness around the forest
constexpr double kStartClearM = 2.0;   // no trunk within this of the start
}  // namespace

Expected<ForestWorld> build_forest_world(const ForestWorldConfig& c) {
  auto bad = [](const char* field, double v, const char* want) {
    return make_error(std::string("forest world: ") + field + " = " + std::to_string(v) +
                      " is out of range (" + want + ")");
  };
  if (!(c.resolution_m >= 0.01 && c.resolution_m <= 0.2)) return bad("resolution_m", c.resolution_m, "0.01..0.2");
  if (!(c.size_x_m >= 10.0 && c.size_x_m <= 200.0)) return bad("size_x_m", c.size_x_m, "10..200");
  if (!(c.size_y_m >= 10.0 && c.size_y_m <= 200.0)) return bad("size_y_m", c.size_y_m, "10..200");
  if (!(c.density_per_100m2 >= 0.0 && c.density_per_100m2 <= 20.0))
    return bad("density_per_100m2", c.density_per_100m2, "0..20");
  if (!(c.min_trunk_diameter_m >= 0.1 && c.min_trunk_diameter_m <= c.max_trunk_diameter_m))
    return bad("min_trunk_diameter_m", c.min_trunk_diameter_m, "0.1..max_trunk_diameter_m");
  if (!(c.max_trunk_diameter_m <= 2.0)) return bad("max_trunk_diameter_m", c.max_trunk_diameter_m, "<= 2");
  if (!(c.min_gap_m >= 0.5 && c.min_gap_m <= 10.0)) return bad("min_gap_m", c.min_gap_m, "0.5..10");
  if (!(c.height_m >= 1.0 && c.height_m <= 10.0)) return bad("height_m", c.height_m, "1..10");

  const Eigen::Vector2d origin(-kFenceM - 1.0, -kFenceM - 1.0);
  const auto nx = static_cast<int32_t>(std::ceil((c.size_x_m + 2.0 * (kFenceM + 1.0)) / c.resolution_m));
  const auto ny = static_cast<int32_t>(std::ceil((c.size_y_m + 2.0 * (kFenceM + 1.0)) / c.resolution_m));
  Expected<World> world = World::create(origin, nx, ny, c.resolution_m);
  if (!world) return world.error();
  ForestWorld out{std::move(*world), {}};
  World& w = out.world;
  const auto h = static_cast<float>(c.height_m);
  for (int32_t iy = 0; iy < ny; ++iy)
    for (int32_t ix = 0; ix < nx; ++ix) {
      const Eigen::Vector2d p = w.cell_center(ix, iy);
      if (p.x() >= 0.0 && p.y() >= 0.0 && p.x() < c.size_x_m && p.y() < c.size_y_m)
        w.set_free(ix, iy, 0.0F, h);
    }
  // Dart throwing: keep a trunk when its surface is min_gap from every other trunk and
  // from the fence, and the start stays clear.
  const Eigen::Vector2d start(1.5, 0.5 * c.size_y_m);
  SplitMix64 rng(c.seed ^ 0x8CB92BA72F3D8DD7ULL);
  const auto attempts = static_cast<int>(c.density_per_100m2 * c.size_x_m * c.size_y_m / 100.0);
  for (int a = 0; a < attempts * 4 && static_cast<int>(out.trunks_m.size()) < attempts; ++a) {
    const double d = rng.uniform(c.min_trunk_diameter_m, c.max_trunk_diameter_m);
    const Eigen::Vector2d p(rng.uniform(0.0, c.size_x_m), rng.uniform(0.0, c.size_y_m));
    const double r = 0.5 * d;
    bool ok = p.x() - r >= c.min_gap_m && p.y() - r >= c.min_gap_m &&
              p.x() + r <= c.size_x_m - c.min_gap_m && p.y() + r <= c.size_y_m - c.min_gap_m &&
              (p - start).norm() - r >= kStartClearM;
    for (const Eigen::Vector3d& t : out.trunks_m) {
      ok = ok && (p - t.head<2>()).norm() - r - 0.5 * t.z() >= c.min_gap_m;
    }
    if (ok) out.trunks_m.emplace_back(p.x(), p.y(), d);
  }
  for (const Eigen::Vector3d& t : out.trunks_m) {
    const double r = 0.5 * t.z();
    for (int32_t iy = w.cell_y(t.y() - r); iy <= w.cell_y(t.y() + r); ++iy)
      for (int32_t ix = w.cell_x(t.x() - r); ix <= w.cell_x(t.x() + r); ++ix)
        if ((w.cell_center(ix, iy) - t.head<2>()).norm() <= r) w.set_rock(ix, iy);
  }
  Pose s;
  s.position_m = {start.x(), start.y(), std::min(1.0, 0.5 * c.height_m)};
  w.set_start(s);
  return out;
}

}  // namespace adit::sim
