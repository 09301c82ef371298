#pragma once
// Vehicle: the simulated 350 mm quadrotor of the closed loop (issue 5), a point mass with
// limited speed and acceleration that follows the latest plan by pure pursuit: it aims at
// the point `lookahead_m` further along the path than its nearest point, at max speed,
// braking so that it can stop at the path's end (v <= sqrt(2 a d)) and slowing for the
// bends ahead (see corner_deviation_m); yaw turns towards the direction of motion at a
// limited rate (when still, towards where the path leads). Collisions are judged against
// the ground truth: see collides(). A stopping envelope (set_stop_envelope: how far the
// vehicle's own map is free in each direction from a point) caps the speed in the direction
// it wants to fly so that it can always brake to a stop before the map's walls
// (v <= sqrt(2 a d)): a plan replaced by one that turns back, or a failed plan, never leaves
// it coasting into a wall; with no room at all that way it slides (slide_velocity).
// Thread-safety: one thread. set_path() and step() are noexcept and allocation-free (the
// path buffer is sized in create()).
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/path.h"
#include "memory/pose.h"
#include "memory/voxel_frame.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct VehicleConfig {
  double radius_m = 0.175;          // 350 mm quadrotor
  double max_speed_mps = 2.0;
  double max_accel_mps2 = 2.0;
  double max_yaw_rate_radps = 2.0;
  double lookahead_m = 0.6;         // pure-pursuit look-ahead along the path
  // Corners: a turn of angle theta flown at speed v swings out by about
  // v^2 (1 - cos theta) / a; the speed is limited so that this stays under
  // corner_deviation_m at every bend of the path within corner_preview_m (braking
  // distance included), so that the vehicle does not cut a door jamb or a tunnel wall.
  double corner_deviation_m = 0.1;
  double corner_preview_m = 3.0;
  uint32_t max_path_points = 4096;  // path buffer capacity
};

// Free distance (metres) of the vehicle's own map from `origin_m`, in kStopDirections
// directions evenly spaced from +x counter-clockwise: how far the vehicle may fly that way
// before it must have stopped.
inline constexpr uint32_t kStopDirections = 32;
struct StopEnvelope {
  bool valid = false;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  float free_m[kStopDirections] = {};
};
// The unit vector of StopEnvelope::free_m[k]: k * 360 / kStopDirections degrees from +x.
inline Eigen::Vector2d stop_direction(uint32_t k) noexcept {
  const double a = 2.0 * 3.14159265358979323846 * k / kStopDirections;
  return Eigen::Vector2d(std::cos(a), std::sin(a));
}

struct VehicleState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

class Vehicle {
 public:
  // Errors: non-positive or non-finite limits, zero capacity, non-finite start.
  static Expected<Vehicle> create(const VehicleConfig& config, const Pose& start);

  // Replaces the path (world points, start first). Points beyond the capacity are
  // dropped (returns false then); an empty path makes the vehicle brake to a hover.
  bool set_path(const Eigen::Vector3d* points_m, uint32_t count) noexcept;
  // The planner's voxel path, converted with its frame's voxel centres.
  bool set_path(const PathView& path, const VoxelFrame& frame) noexcept;
  void clear_path() noexcept { path_count_ = 0; }
  // Replaces the stopping envelope (invalid: no cap). noexcept, no allocation.
  void set_stop_envelope(const StopEnvelope& envelope) noexcept { envelope_ = envelope; }
  // The speed cap (m/s) for flying along unit direction `dir` from where the vehicle is,
  // from the envelope (max_speed_mps without one).
  double stop_speed_cap(const Eigen::Vector2d& dir) const noexcept;
  // The velocity (m/s) flown when the envelope leaves no room towards the pursuit target
  // (unit `wanted`): along the open direction within 90 degrees of it that makes the most
  // speed good along it (no faster than speed_mps nor that direction's cap), with its
  // projection on that direction, as a safety filter keeps what of a command it can; zero
  // when no open direction lies within 90 degrees. A plan along a wall the vehicle is
  // already too near is flown along the wall, not held at it for ever: at a bend of subt
  // seed 3 (t 284.8 s, 25 Dec) both explorers hovered there until they gave up the two
  // tunnels beyond it and went home with 0.789 explored.
  Eigen::Vector3d slide_velocity(const Eigen::Vector2d& wanted, double speed_mps) const noexcept;

  // Advances by dt_s seconds (ignored unless finite and > 0).
  void step(double dt_s) noexcept;

  const VehicleState& state() const noexcept { return state_; }
  Pose pose() const noexcept;
  uint32_t path_size() const noexcept { return path_count_; }
  // True when the vehicle's sphere touches rock: ground-truth clearance < radius.
  bool collides(const World& world) const noexcept;
  // Ground-truth clearance of the vehicle's centre (metres), capped at cap_m.
  double clearance(const World& world, double cap_m = 2.0) const noexcept;
  const VehicleConfig& config() const noexcept { return config_; }

 private:
  explicit Vehicle(const VehicleConfig& c) : config_(c) {}
  Eigen::Vector3d pursuit_target(double* remaining_m, double* corner_speed_mps) const noexcept;

  VehicleConfig config_;
  VehicleState state_;
  std::vector<Eigen::Vector3d> path_;
  uint32_t path_count_ = 0;
  StopEnvelope envelope_{};
};

}  // namespace adit::sim
