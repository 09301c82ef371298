#include "tools/sim/closed_loop_sim.h"

#include <algorithm>
#include <cmath>

#include "tools/sim/world_metrics.h"

namespace adit::sim {

Expected<ClosedLoopSim> ClosedLoopSim::create(const ClosedLoopConfig& c) {
  Expected<World> world = build_world(c.world);
  if (!world) return world.error();
  const Band band = world->flyable_band();
  const float floor_m = band.floor_m;
  const float ceiling_m = band.ceiling_m;
  if (!(floor_m < ceiling_m)) {
    return make_error("closed loop: the world has no height band free everywhere");
  }
  const double height = 0.5 * (static_cast<double>(floor_m) + static_cast<double>(ceiling_m));
  Expected<Scanner> scanner = Scanner::create(c.scanner);
  if (!scanner) return scanner.error();

  Pose start = world->start();
  start.position_m.z() = height;
  if (world->is_occupied(start.position_m.x(), start.position_m.y(), height))
    return make_error("closed loop: the start pose is in rock at the flight height");
  Expected<Vehicle> vehicle = Vehicle::create(c.vehicle, start);
  if (!vehicle) return vehicle.error();
  const double airframe_m = c.vehicle.radius_m;
  const double reach_m = std::max(airframe_m, std::isfinite(c.reach_radius_m) ? c.reach_radius_m : 0.0);
  const Eigen::Vector2d from = start.position_m.head<2>();
  ClosedLoopSim sim(std::move(*world), std::move(*scanner), std::move(*vehicle), height);
  sim.reach_radius_m_ = reach_m;
  sim.seeable_ = seeable_cells(sim.world_, from, reach_m, c.scanner.max_range_m);
  sim.seeable_count_ = static_cast<std::size_t>(std::count(sim.seeable_.begin(), sim.seeable_.end(), uint8_t{1}));
  if (reach_m > airframe_m) {
    sim.seeable_vehicle_disc_ = seeable_cells(sim.world_, from, airframe_m, c.scanner.max_range_m);
    sim.seeable_vehicle_disc_count_ = static_cast<std::size_t>(
        std::count(sim.seeable_vehicle_disc_.begin(), sim.seeable_vehicle_disc_.end(), uint8_t{1}));
  }
  sim.band_floor_m_ = static_cast<double>(floor_m);
  sim.band_ceiling_m_ = static_cast<double>(ceiling_m);
  sim.scores_.min_clearance_m = sim.vehicle_.clearance(sim.world_);
  return sim;
}

void ClosedLoopSim::step(double dt_s) noexcept {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return;
  const Eigen::Vector3d before = vehicle_.state().position_m;
  vehicle_.step(dt_s);
  scores_.time_s += dt_s;
  scores_.distance_m += (vehicle_.state().position_m - before).norm();
  const double clearance = vehicle_.clearance(world_);
  scores_.min_clearance_m = std::min(scores_.min_clearance_m, clearance);
  const bool contact = clearance < vehicle_.config().radius_m;
  if (contact && !in_contact_) ++scores_.collisions;
  in_contact_ = contact;
}

void ClosedLoopSim::sense(LaserScan& scan, Pose& pose) noexcept {
  const Pose p = vehicle_.pose();
  scanner_.scan(world_, p, scan);
  pose = p;
}

double ClosedLoopSim::explored_fraction(const OccupancyMap& map) const noexcept {
  return known_share(map, seeable_, seeable_count_);
}

double ClosedLoopSim::explored_fraction_vehicle_disc(const OccupancyMap& map) const noexcept {
  if (seeable_vehicle_disc_.empty()) return explored_fraction(map);
  return known_share(map, seeable_vehicle_disc_, seeable_vehicle_disc_count_);
}

double ClosedLoopSim::known_share(const OccupancyMap& map, const std::vector<uint8_t>& cells,
                                  std::size_t count) const noexcept {
  if (count == 0 || cells.empty()) return 0.0;
  std::size_t known = 0;
  for (int32_t iy = 0; iy < world_.ny(); ++iy) {
    for (int32_t ix = 0; ix < world_.nx(); ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(world_.nx()) +
                            static_cast<std::size_t>(ix);
      if (!cells[i]) continue;
      const Eigen::Vector2d c = world_.cell_center(ix, iy);
      const uint8_t v = map.value_at(c.x(), c.y());
      if (v < 50) ++known;
    }
  }
  return static_cast<double>(known) / static_cast<double>(count);
}

}  // namespace adit::sim
