#pragma once
// NearestFrontierExplorer: the classic baseline adit's Explorer is measured against
// (issue 16): Yamauchi 1997, "A frontier-based approach for autonomous exploration". Fly
// to the nearest reachable frontier of the vehicle's own map; choose again when it is
// reached or cannot be reached. No end-point rule, no junctions, no trail: the same
// vehicle, scanner, mapper, A* and frontier search as the Explorer, another decision.
//
// A choice is one FrontierSearch::search_frontier from the vehicle (breadth-first through
// known free space kept clearance_cells off the walls: the nearest by path, not by
// straight line). The route is handed over as a goal override route_ahead_m along it, so
// that A* plans the metres ahead with its own clearance. The target is
//  - reached when the vehicle is within arrive_m of it (given up, never chosen again), or
//    when the scans on the way have seen it (FrontierSearch::is_frontier_near false,
//    checked every route_refresh_every steps): choose again;
//  - unreachable when the route's remaining length has not shrunk by no_progress_m in
//    no_progress_time_s (given up, counted as a dead end): choose again.
// No frontier left: HOME, a search_goal route to the first pose; DONE there (hover at
// home, the goal override home) once a last search finds no frontier. A route home not
// shortened in no_progress_time_s is from then on flown as it is whenever A* has no usable
// plan (path_is_trail): the search keeps A*'s clearance, but where the vehicle hovers on a
// one-voxel island of it (the ESDF's local maximum, all round it a few cm under
// robot_radius_m) A* finds no way off; tb3_sandbox seed 1 held there from t 5.1 s to the
// 900 s limit (25 Dec). The Explorer flies its own trail back then. While no route is
// known the vehicle holds where it is (a goal override on itself), so the end-point rule
// never drives.
//
// Thread-safety: one thread. step() is noexcept and allocation-free; create() allocates
// the search's cells and the route.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "stages/exploration.h"
#include "stages/frontier_search.h"

namespace adit {

// The baseline's configuration is the Explorer's (ExplorerConfig), of which it reads: the
// search (frontier: the area, cell and clearance; frontier_max_cells > 0: the searched
// area is the map's known part (ExplorerMap::known_bounds) plus frontier_margin_m, in at
// most that many coarse cells; 0: frontier's area as given), arrive_m (a target, frontier
// or home, is reached within this), no_progress_time_s / no_progress_m (route not
// shortened by no_progress_m in that long: the target is unreachable),
// route_refresh_every (steps between "target still a frontier?" checks), route_ahead_m
// (the goal override this far along the route) and max_path_points (route scratch; the
// search's max_path_points is capped at it). The rest is the Explorer's own.

class NearestFrontierExplorer {
 public:
  // Errors name the field and value (non-finite or non-positive distances and times, zero
  // counts, a search config FrontierSearch::create refuses, no searched area at all).
  static Expected<NearestFrontierExplorer> create(const ExplorerConfig& config);

  // One decision per frame. Without a map (in.map not valid) or with a non-finite pose or
  // time: the mode kept, no override, no path.
  ExplorerDecision step(const ExplorerInput& in) noexcept;

  ExplorerMode mode() const noexcept { return mode_; }
  uint32_t frontiers_chosen() const noexcept { return chosen_; }
  uint32_t dead_ends() const noexcept { return dead_ends_; }  // targets given up as unreachable
  uint32_t frontiers_given_up() const noexcept { return search_.given_up_count(); }
  bool has_target() const noexcept { return route_count_ > 0; }
  Eigen::Vector2d target_m() const noexcept {
    return route_count_ > 0 ? route_[route_count_ - 1] : Eigen::Vector2d::Zero();
  }
  const ExplorerConfig& config() const noexcept { return config_; }

 private:
  NearestFrontierExplorer(const ExplorerConfig& c, FrontierSearch s)
      : config_(c), search_(std::move(s)) {}
  void set_area(const ExplorerInput& in) noexcept;
  bool choose_frontier(const ExplorerInput& in) noexcept;
  bool route_home(const ExplorerInput& in) noexcept;
  void take_route(const FrontierResult& r, double t, const Eigen::Vector2d& p) noexcept;
  void choose(const ExplorerInput& in, ExplorerDecision& d) noexcept;
  void follow(const ExplorerInput& in, ExplorerDecision& d) noexcept;

  ExplorerConfig config_;
  FrontierSearch search_;
  std::vector<Eigen::Vector2d> route_;
  std::vector<Eigen::Vector3d> out_;   // the decision's path (world points at flight height)
  uint32_t route_count_ = 0;
  uint32_t route_next_ = 0;
  ExplorerMode mode_ = ExplorerMode::kExplore;
  bool has_home_ = false;
  Eigen::Vector3d home_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d hold_m_ = Eigen::Vector2d::Zero();  // where to hover without a route
  uint32_t tick_ = 0;
  double progress_time_s_ = 0.0;       // last time the route's remaining length shrank
  double progress_remaining_m_ = 1e300;
  uint32_t chosen_ = 0;
  uint32_t dead_ends_ = 0;
  bool home_route_direct_ = false;     // HOME made no progress: its route is flyable as it is
};

}  // namespace adit
