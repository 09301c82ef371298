#include "tools/sim/closed_loop_sim.h"

#include <algorithm>
#include <cmath>

#include "tools/sim/world_metrics.h"

namespace adit::sim {

Expected<ClosedLoopSim> ClosedLoopSim::create(const ClosedLoopConfig& c) {
  Expected<World> world = build_world(c.world);
  if (!world) return world.error();
  // The flyable band everywhere: from the highest floor to the lowest ceiling.
  float floor_m = -1e9F;
  float ceiling_m = 1e9F;
  for (std::size_t b = 1; b < world->palette().size(); ++b) {
    floor_m = std::max(floor_m, world->palette()[b].floor_m);
    ceiling_m = std::min(ceiling_m, world->palette()[b].ceiling_m);
  }
  if (world->palette().size() < 2 || !(floor_m < ceiling_m)) {
    return make_error("closed loop: the world has no height band free everywhere");
  }
  const double height = 0.5 * (static_cast<double>(floor_m) + static_cast<double>(ceiling_m));
  Expected<Scanner> scanner = Scanner::create(c.scanner);
  if (!scanner) return scanner.error();

  OccupancyMapConfig mc;
  if (!(c.map_margin_m >= 0.0 && c.map_margin_m <= 100.0))
    return make_error("closed loop: map_margin_m = " + std::to_string(c.map_margin_m) +
                      " is out of range (0..100)");
  if (!(c.map_resolution_m > 0.0 && std::isfinite(c.map_resolution_m)))
    return make_error("closed loop: map_resolution_m = " + std::to_string(c.map_resolution_m) +
                      " must be > 0");
  // Map origin on the world lattice so map cells and frames align with world cells.
  const double margin_cells = std::ceil(c.map_margin_m / c.map_resolution_m);
  mc.origin_m = world->origin_m() - Eigen::Vector2d::Constant(margin_cells * c.map_resolution_m);
  const double wx = world->nx() * world->resolution_m();
  const double wy = world->ny() * world->resolution_m();
  mc.nx = static_cast<int32_t>(std::ceil(wx / c.map_resolution_m) + 2.0 * margin_cells);
  mc.ny = static_cast<int32_t>(std::ceil(wy / c.map_resolution_m) + 2.0 * margin_cells);
  mc.resolution_m = c.map_resolution_m;
  mc.max_range_m = c.scanner.max_range_m;
  mc.no_return_free_m = c.scanner.max_range_m;
  mc.frame_resolution_m = c.frame_resolution_m;
  mc.frame_size_m = c.frame_size_m;
  mc.band_floor_m = static_cast<double>(floor_m);
  mc.band_ceiling_m = static_cast<double>(ceiling_m);
  Expected<OccupancyMapper> mapper = OccupancyMapper::create(mc);
  if (!mapper) return mapper.error();

  Pose start = world->start();
  start.position_m.z() = height;
  if (world->is_occupied(start.position_m.x(), start.position_m.y(), height))
    return make_error("closed loop: the start pose is in rock at the flight height");
  Expected<Vehicle> vehicle = Vehicle::create(c.vehicle, start);
  if (!vehicle) return vehicle.error();
  std::vector<uint8_t> reachable = reachable_cells(*world, start.position_m.head<2>());
  ClosedLoopSim sim(std::move(*world), std::move(*scanner), std::move(*mapper),
                    std::move(*vehicle), std::move(reachable), height);
  sim.reachable_count_ = static_cast<std::size_t>(
      std::count(sim.reachable_.begin(), sim.reachable_.end(), uint8_t{1}));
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

bool ClosedLoopSim::sense(GridView<uint8_t> occupancy, VoxelFrame& frame, LaserScan& scan,
                          Pose& pose) noexcept {
  if (occupancy.shape != mapper_.frame_shape() || occupancy.data == nullptr) return false;
  const Pose p = vehicle_.pose();
  scanner_.scan(world_, p, scan);
  mapper_.integrate(scan, p);
  if (!mapper_.cut(p.position_m, occupancy, frame)) return false;
  pose = p;
  return true;
}

double ClosedLoopSim::explored_fraction() const noexcept {
  if (reachable_count_ == 0) return 0.0;
  std::size_t known = 0;
  for (int32_t iy = 0; iy < world_.ny(); ++iy) {
    for (int32_t ix = 0; ix < world_.nx(); ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(world_.nx()) +
                            static_cast<std::size_t>(ix);
      if (!reachable_[i]) continue;
      const Eigen::Vector2d c = world_.cell_center(ix, iy);
      const uint8_t v = mapper_.value(mapper_.cell_x(c.x()), mapper_.cell_y(c.y()));
      if (v < 50) ++known;
    }
  }
  return static_cast<double>(known) / static_cast<double>(reachable_count_);
}

}  // namespace adit::sim
