#pragma once
// ClosedLoopSim: the simulator side of the closed loop: a ground-truth world, the vehicle
// flying whatever path it is given, and the scanner on the vehicle. It gives the pipeline
// what a real vehicle gives it, a pose and a scan; the pipeline's mapping stage builds its
// own map from them and never sees the ground truth. It also keeps the ground-truth
// scores: collisions, minimum clearance, distance flown, explored fraction.
//
// Heights: the vehicle's map is 2.5D, extruded over the flight band, here the highest
// floor to the lowest ceiling of the world (flyable everywhere; band_floor_m() and
// band_ceiling_m(), for the pipeline's map config, as an operator would set them for a
// mine of known height), and the vehicle holds the middle of it.
// Thread-safety: one thread. step(), sense() and set_path() are noexcept and
// allocation-free; create() allocates everything.
#include <cstdint>
#include <vector>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/laser_scan.h"
#include "memory/path.h"
#include "memory/pose.h"
#include "memory/voxel_frame.h"
#include "stages/occupancy_map.h"
#include "tools/sim/scanner.h"
#include "tools/sim/sim_world.h"
#include "tools/sim/vehicle.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct ClosedLoopConfig {
  SimWorldConfig world{};
  ScannerConfig scanner{};
  VehicleConfig vehicle{};
  // Where explored_fraction counts that the vehicle can go: cells whose centre keeps this
  // many metres off rock (seeable_cells' disc). The planner's clearance, not the airframe's:
  // a gap A* will not fly is one the vehicle does not pass, and what lies behind it is not
  // there to explore. 0 (or less than vehicle.radius_m): the vehicle's own radius.
  double reach_radius_m = 0.0;
};

struct ClosedLoopScores {
  uint64_t collisions = 0;           // steps that began a contact (closer than the radius)
  double min_clearance_m = 1e9;      // over all steps, capped at 2 m
  double distance_m = 0.0;           // flown
  double time_s = 0.0;               // simulated
};

class ClosedLoopSim {
 public:
  static Expected<ClosedLoopSim> create(const ClosedLoopConfig& config);

  // Vehicle physics for dt_s, then the ground-truth scores.
  void step(double dt_s) noexcept;
  // The vehicle's pose and the scan taken there.
  void sense(LaserScan& scan, Pose& pose) noexcept;
  bool set_path(const PathView& path, const VoxelFrame& frame) noexcept {
    return vehicle_.set_path(path, frame);
  }
  bool set_path(const Eigen::Vector3d* points_m, uint32_t count) noexcept {
    return vehicle_.set_path(points_m, count);
  }
  void set_stop_envelope(const StopEnvelope& envelope) noexcept { vehicle_.set_stop_envelope(envelope); }

  // Fraction of the free cells the vehicle could ever see (ground truth, seeable_cells in
  // world_metrics.h: in sight, within the scanner's range, of where a disc of
  // reach_radius_m() can go from the start) that `map` (the vehicle's own) knows as free
  // (< 50). One pass over the world: call it at the end.
  double explored_fraction(const OccupancyMap& map) const noexcept;
  // The same, counted from where the airframe's own disc (vehicle.radius_m) can go: gaps
  // only the airframe passes, and what lies behind them, included (lower where they are).
  double explored_fraction_vehicle_disc(const OccupancyMap& map) const noexcept;
  double reach_radius_m() const noexcept { return reach_radius_m_; }
  // The denominators: cells counted by explored_fraction and by its vehicle-disc twin.
  std::size_t seeable_count() const noexcept { return seeable_count_; }
  std::size_t seeable_count_vehicle_disc() const noexcept {
    return seeable_vehicle_disc_.empty() ? seeable_count_ : seeable_vehicle_disc_count_;
  }

  double flight_height_m() const noexcept { return flight_height_m_; }
  double band_floor_m() const noexcept { return band_floor_m_; }
  double scanner_max_range_m() const noexcept { return scanner_.config().max_range_m; }
  double band_ceiling_m() const noexcept { return band_ceiling_m_; }
  const World& world() const noexcept { return world_; }
  const Vehicle& vehicle() const noexcept { return vehicle_; }
  const ClosedLoopScores& scores() const noexcept { return scores_; }

 private:
  ClosedLoopSim(World w, Scanner s, Vehicle v, double h)
      : world_(std::move(w)), scanner_(std::move(s)), vehicle_(std::move(v)), flight_height_m_(h) {}
  // Share of `cells` (seeable_cells, `count` of them set) that `map` knows as free.
  double known_share(const OccupancyMap& map, const std::vector<uint8_t>& cells, std::size_t count) const noexcept;

  World world_;
  Scanner scanner_;
  Vehicle vehicle_;
  // Ground truth, what the vehicle could see (seeable_cells): from where a disc of
  // reach_radius_m_ can go, and from where the airframe's can (empty: the same cells).
  std::vector<uint8_t> seeable_;
  std::size_t seeable_count_ = 0;
  std::vector<uint8_t> seeable_vehicle_disc_;
  std::size_t seeable_vehicle_disc_count_ = 0;
  double reach_radius_m_ = 0.0;
  double flight_height_m_ = 0.5;
  double band_floor_m_ = 0.0;
  double band_ceiling_m_ = 1.0;
  bool in_contact_ = false;
  ClosedLoopScores scores_;
};

}  // namespace adit::sim
