#pragma once
// ClosedLoopSim: the simulator side of the closed loop (issue 5). A ground-truth world,
// the vehicle flying whatever path it is given, the scanner on the vehicle, and the
// occupancy map built from those scans only; the pipeline's frames are cut from the map,
// never from the ground truth. It also keeps the ground-truth scores: collisions,
// minimum clearance, distance flown, explored fraction.
//
// Heights: the map is 2.5D, extruded over the band [0, flight band ceiling): the lowest
// ceiling of the world (so the band is flyable everywhere), and the vehicle holds the
// middle of it.
// Thread-safety: one thread. step(), sense() and set_path() are noexcept and
// allocation-free; create() allocates everything (map sized to the world + margin).
#include <cstdint>
#include <vector>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/laser_scan.h"
#include "memory/path.h"
#include "memory/pose.h"
#include "memory/voxel_frame.h"
#include "tools/sim/occupancy_mapper.h"
#include "tools/sim/scanner.h"
#include "tools/sim/sim_world.h"
#include "tools/sim/vehicle.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct ClosedLoopConfig {
  SimWorldConfig world{};
  ScannerConfig scanner{};
  VehicleConfig vehicle{};
  double frame_resolution_m = 0.1;   // local frame voxel edge (0.1 -> 50^3, 0.05 -> 100^3)
  double frame_size_m = 5.0;
  double map_resolution_m = 0.05;    // occupancy map cell edge
  double map_margin_m = 5.0;         // map extends the world's grid by this on every side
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
  // Scan at the current pose, integrate it into the map, cut the local frame from the
  // map. False (map unchanged) when `occupancy` is not frame_shape().
  bool sense(GridView<uint8_t> occupancy, VoxelFrame& frame, LaserScan& scan,
             Pose& pose) noexcept;
  bool set_path(const PathView& path, const VoxelFrame& frame) noexcept {
    return vehicle_.set_path(path, frame);
  }
  bool set_path(const Eigen::Vector3d* points_m, uint32_t count) noexcept {
    return vehicle_.set_path(points_m, count);
  }

  // Fraction of the free cells reachable from the start (ground truth) that the map
  // knows as free (< 50). Costs one pass over the world: call it at the end.
  double explored_fraction() const noexcept;

  GridShape frame_shape() const noexcept { return mapper_.frame_shape(); }
  double flight_height_m() const noexcept { return flight_height_m_; }
  const World& world() const noexcept { return world_; }
  const OccupancyMapper& map() const noexcept { return mapper_; }
  const Vehicle& vehicle() const noexcept { return vehicle_; }
  const ClosedLoopScores& scores() const noexcept { return scores_; }

 private:
  ClosedLoopSim(World w, Scanner s, OccupancyMapper m, Vehicle v, std::vector<uint8_t> r,
                double h)
      : world_(std::move(w)), scanner_(std::move(s)), mapper_(std::move(m)),
        vehicle_(std::move(v)), reachable_(std::move(r)), flight_height_m_(h) {}
  World world_;
  Scanner scanner_;
  OccupancyMapper mapper_;
  Vehicle vehicle_;
  std::vector<uint8_t> reachable_;  // ground truth, from the start
  std::size_t reachable_count_ = 0;
  double flight_height_m_ = 0.5;
  bool in_contact_ = false;
  ClosedLoopScores scores_;
};

}  // namespace adit::sim
