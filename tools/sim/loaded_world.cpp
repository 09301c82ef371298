#include "tools/sim/loaded_world.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "platform/map_server.h"
#include "platform/movingai.h"

namespace adit::sim {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

Expected<World> world_from_occupancy(const uint8_t* occ, int32_t nx, int32_t ny,
                                     double resolution_m, Eigen::Vector2d origin_m,
                                     const LoadedWorldConfig& c) {
  if (occ == nullptr) return make_error("world from map: no occupancy data");
  if (!(c.occupied_above >= 0 && c.occupied_above <= 100))
    return make_error("world from map: occupied_above = " + std::to_string(c.occupied_above) +
                      " is out of range (0..100)");
  if (!(std::isfinite(c.floor_m) && std::isfinite(c.ceiling_m) && c.floor_m < c.ceiling_m))
    return make_error("world from map: band floor_m = " + std::to_string(c.floor_m) +
                      ", ceiling_m = " + std::to_string(c.ceiling_m) + " is empty");
  Expected<World> world = World::create(origin_m, nx, ny, resolution_m);
  if (!world) return world.error();
  World& w = *world;
  const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<int32_t> dist(n, 0);  // chessboard distance to rock, for the automatic start
  std::size_t free = 0;
  for (int32_t y = 0; y < ny; ++y)
    for (int32_t x = 0; x < nx; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) +
                            static_cast<std::size_t>(x);
      const uint8_t v = occ[i];
      if (v > 100 && v != 255)
        return make_error("world from map: cell (" + std::to_string(x) + ", " +
                          std::to_string(y) + ") has value " + std::to_string(v) +
                          " (want 0-100 or 255)");
      const bool rock = v == 255 ? c.unknown_is_rock : v > c.occupied_above;
      if (rock) continue;
      w.set_free(x, y, static_cast<float>(c.floor_m), static_cast<float>(c.ceiling_m));
      dist[i] = 1 << 29;
      ++free;
    }
  if (free == 0) return make_error("world from map: no free cell");
  if (c.use_start) {
    const Eigen::Vector3d& p = c.start.position_m;
    if (w.is_occupied(p.x(), p.y(), p.z()))
      return make_error("world from map: start (" + std::to_string(p.x()) + ", " +
                        std::to_string(p.y()) + ", " + std::to_string(p.z()) + ") is in rock");
    w.set_start(c.start);
    return world;
  }
  // Two-pass chessboard distance transform; the grid border counts as rock.
  auto at = [&](int32_t x, int32_t y) -> int32_t {
    if (x < 0 || y < 0 || x >= nx || y >= ny) return 0;
    return dist[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)];
  };
  for (int32_t y = 0; y < ny; ++y)
    for (int32_t x = 0; x < nx; ++x) {
      int32_t& d = dist[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)];
      if (d == 0) continue;
      d = std::min({d, at(x - 1, y) + 1, at(x - 1, y - 1) + 1, at(x, y - 1) + 1, at(x + 1, y - 1) + 1});
    }
  std::size_t best = 0;
  for (int32_t y = ny - 1; y >= 0; --y)
    for (int32_t x = nx - 1; x >= 0; --x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x);
      int32_t& d = dist[i];
      if (d == 0) continue;
      d = std::min({d, at(x + 1, y) + 1, at(x + 1, y + 1) + 1, at(x, y + 1) + 1, at(x - 1, y + 1) + 1});
      if (d >= dist[best]) best = i;
    }
  Pose start;
  const auto bx = static_cast<int32_t>(best % static_cast<std::size_t>(nx));
  const auto by = static_cast<int32_t>(best / static_cast<std::size_t>(nx));
  const Eigen::Vector2d centre = w.cell_center(bx, by);
  start.position_m = {centre.x(), centre.y(),
                      std::min(c.floor_m + 1.0, 0.5 * (c.floor_m + c.ceiling_m))};
  w.set_start(start);
  return world;
}

Expected<World> load_world(const std::string& path, const LoadedWorldConfig& c) {
  if (ends_with(path, ".yaml") || ends_with(path, ".yml")) {
    Expected<OccupancyMap2D> map = load_map_server(path);
    if (!map) return map.error();
    Expected<World> w = world_from_occupancy(map->occupancy.data(), map->shape.nx, map->shape.ny,
                                             map->resolution_m, map->origin_m, c);
    if (!w) return make_error(path + ": " + w.error().message);
    return w;
  }
  if (ends_with(path, ".map")) {
    if (!(c.movingai_resolution_m > 0.0 && std::isfinite(c.movingai_resolution_m)))
      return make_error("world from map: movingai_resolution_m = " +
                        std::to_string(c.movingai_resolution_m) + " must be > 0");
    Expected<MovingAiMap> map = load_movingai_map(path);
    if (!map) return map.error();
    Expected<World> w = world_from_occupancy(map->occupancy.data(), map->shape.nx, map->shape.ny,
                                             c.movingai_resolution_m, Eigen::Vector2d::Zero(), c);
    if (!w) return make_error(path + ": " + w.error().message);
    return w;
  }
  return make_error(path + ": unknown world file type (want .yaml or .map)");
}

}  // namespace adit::sim
