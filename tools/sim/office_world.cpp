#include "tools/sim/office_world.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tools/sim/split_mix64.h"

namespace adit::sim {

namespace {


// Frees the axis-aligned box [x0, x1) x [y0, y1) (metres) by cell centre.
void free_box(World& w, double x0, double y0, double x1, double y1, float h) {
  for (int32_t iy = std::max(0, w.cell_y(y0)); iy <= std::min(w.ny() - 1, w.cell_y(y1)); ++iy)
    for (int32_t ix = std::max(0, w.cell_x(x0)); ix <= std::min(w.nx() - 1, w.cell_x(x1)); ++ix) {
      const Eigen::Vector2d c = w.cell_center(ix, iy);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) w.set_free(ix, iy, 0.0F, h);
    }
}

}  // namespace

Expected<World> build_office_world(const OfficeWorldConfig& c) {
  auto bad = [](const char* field, double v, const char* want) {
    return make_error(std::string("office world: ") + field + " = " + std::to_string(v) +
                      " is out of range (" + want + ")");
  };
  if (!(c.resolution_m >= 0.01 && c.resolution_m <= 0.2)) return bad("resolution_m", c.resolution_m, "0.01..0.2");
  if (!(c.length_m >= 10.0 && c.length_m <= 200.0)) return bad("length_m", c.length_m, "10..200");
  if (!(c.corridor_width_m >= 1.2 && c.corridor_width_m <= 4.0))
    return bad("corridor_width_m", c.corridor_width_m, "1.2..4");
  if (!(c.room_depth_m >= 2.0 && c.room_depth_m <= 15.0)) return bad("room_depth_m", c.room_depth_m, "2..15");
  if (!(c.max_room_width_m <= 15.0 && c.min_room_width_m >= 2.0 && c.min_room_width_m <= c.max_room_width_m))
    return bad("min_room_width_m", c.min_room_width_m, "2..max_room_width_m, max <= 15");
  if (!(c.wall_thickness_m >= 2.0 * c.resolution_m && c.wall_thickness_m <= 1.0))
    return bad("wall_thickness_m", c.wall_thickness_m, "2 cells..1");
  if (!(c.door_width_m >= 0.6 && c.door_width_m <= c.min_room_width_m - 2.0 * c.wall_thickness_m))
    return bad("door_width_m", c.door_width_m, "0.6..min_room_width_m - 2 walls");
  if (!(c.height_m >= 1.0 && c.height_m <= 10.0)) return bad("height_m", c.height_m, "1..10");

  const double t = c.wall_thickness_m;
  const double half_corridor = 0.5 * c.corridor_width_m;
  const double extent_y = half_corridor + t + c.room_depth_m + t;
  const Eigen::Vector2d origin(-t - 1.0, -extent_y - 1.0);
  const auto nx = static_cast<int32_t>(std::ceil((c.length_m + 2.0 * (t + 1.0)) / c.resolution_m));
  const auto ny = static_cast<int32_t>(std::ceil((2.0 * extent_y + 2.0) / c.resolution_m));
  Expected<World> world = World::create(origin, nx, ny, c.resolution_m);
  if (!world) return world.error();
  World& w = *world;
  const auto h = static_cast<float>(c.height_m);
  SplitMix64 rng(c.seed ^ 0xD1B54A32D192ED03ULL);
  free_box(w, 0.0, -half_corridor, c.length_m, half_corridor, h);
  for (int side = -1; side <= 1; side += 2) {
    const double y_near = half_corridor + t;           // inner face of the room, from axis
    const double y_far = y_near + c.room_depth_m;
    double x = 0.0;
    while (x + c.min_room_width_m <= c.length_m + 1e-9) {
      double width = rng.uniform(c.min_room_width_m, c.max_room_width_m);
      if (c.length_m - (x + width) < c.min_room_width_m) width = c.length_m - x;  // last room fills
      const double x0 = x + (x > 0.0 ? t : 0.0);
      const double x1 = x + width;
      const double y0 = side > 0 ? y_near : -y_far;
      const double y1 = side > 0 ? y_far : -y_near;
      free_box(w, x0, y0, x1, y1, h);
      // Door through the wall between room and corridor.
      const double door_x = rng.uniform(x0 + 0.2, std::max(x0 + 0.2, x1 - c.door_width_m - 0.2));
      const double wy0 = side > 0 ? half_corridor - 1e-9 : -y_near;
      const double wy1 = side > 0 ? y_near : -half_corridor + 1e-9;
      free_box(w, door_x, wy0, door_x + c.door_width_m, wy1, h);
      x += width;
    }
  }
  Pose start;
  start.position_m = {1.0, 0.0, std::min(1.0, 0.5 * c.height_m)};
  start.yaw_rad = 0.0;
  w.set_start(start);
  return world;
}

}  // namespace adit::sim
