#pragma once
// Explorer: the exploration behaviour around the paper's end-point rule (issue 5).
//
// EXPLORE: the end-point stage drives (no override). Meanwhile the explorer keeps
//   - a breadcrumb trail of its own positions (one every breadcrumb_spacing_m), which is
//     the way back: a stack from the start to here, cut back when a dead end is left;
//   - junctions: places where the scan shows >= 2 openings besides the way back. An
//     opening is a contiguous run of samples with S_k >= l - 1 (Eq. 1, the candidates of
//     the end-point rule); its branch direction is the run's middle sample. A branch is
//     taken once the vehicle comes within branch_visit_m of the point branch_goal_m out
//     along it; with a map, a branch whose rays meet a wall (or see far) before unknown
//     space is explored already.
// Dead end: no candidate, or the plan failing (status not kFound/kGoalMoved/kPartial), for
// more than dead_end_time_s; or, with a map, no frontier (unknown next to known free) in
// the half disc ahead for no_frontier_time_s; or, with the map search and
// behind_frontier_m > 0 (off by default), the nearest frontier by path nearer than that and
// its route leaving backwards (taken now, not come back for: FUEL's lesson that small
// frontiers left behind cost the most);
// or flying over its own old trail for revisit_m (a loop closed); or no progress
// (< no_progress_m in no_progress_time_s).
// RETURN: with a map and config.frontier set (the closed loop), a FrontierSearch through
//   the known free space of the vehicle's own map to the nearest frontier (in a tunnel
//   network: back the way it came to the nearest branch nobody has looked into), re-run
//   every route_refresh_every steps so that a frontier seen meanwhile is not flown to
//   for nothing; at the frontier a goal override branch_goal_m on into the unknown, held
//   until reached or commit_time_s, then EXPLORE again; if the scans on the way have seen
//   through it already (no unknown along that way, frontier_along), the next frontier at
//   once instead. A frontier reached, or not approached for no_progress_time_s, is given
//   up (never chosen again).
//   Without: a direct path back along the breadcrumbs to the last junction with an
//   unexplored branch, and there the goal override along that branch.
// HOME: nothing left to explore: the search's path to the start (else the breadcrumbs).
//   A search that found neither a frontier nor home was cut off (a pocket of the coarse
//   grid's clearance): then frontiers are searched again every route_refresh_every steps
//   on the way home, and one found means RETURN.
// DONE: at home; the direct path is the home point (hover), and the goal override home,
// so that the last metre there is planned too.
// Oscillation: the end-point jumping by more than flip_distance_m more than max_flips
// times within flip_window_s is broken by committing to the current end-point (a goal
// override) for commit_time_s.
//
// Thread-safety: one thread. step() is noexcept and allocation-free; create() allocates
// the trail, the junction table and the path scratch.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"
#include "stages/astar.h"
#include "stages/endpoint.h"
#include "stages/frontier_search.h"

namespace adit {

struct ExplorerConfig {
  // The end-point rule's parameters (keep them equal to EndpointConfig's).
  uint32_t samples = 48;                 // K
  double horizon_m = 5.0;                // l
  double max_range_m = 15.0;             // l_max
  double breadcrumb_spacing_m = 0.5;
  uint32_t max_breadcrumbs = 16384;      // 8 km of trail at 0.5 m
  uint32_t max_junctions = 512;
  // 0.5 s, not 1 s, with no_frontier_time_s 0.3 s (not 0.5 s), issue 16: the map search to
  // the nearest frontier is where a dead end leads, so the sooner it is declared the less
  // is flown on into mapped space. 25 Dec, 12 worlds and maps x 5 seeds, with the arrival
  // rule: 2362.4 -> 2315.6 s summed.
  double dead_end_time_s = 0.5;
  double junction_merge_m = 3.0;         // an observation this close joins a junction
  double branch_merge_rad = 0.6;         // branches closer in direction are one
  double back_exclusion_rad = 1.25;      // an opening this close to the way back is it
  double branch_goal_m = 4.0;            // goal override distance along a branch
  double branch_visit_m = 1.5;           // branch taken within this of its goal point
  double arrive_m = 0.7;                 // a breadcrumb / home is reached within this
  double commit_time_s = 6.0;            // how long a branch or oscillation commit holds
  double flip_distance_m = 2.0;          // an end-point jump this large is a flip
  uint32_t max_flips = 4;                // more flips than this within flip_window_s
  double flip_window_s = 4.0;
  double no_progress_time_s = 8.0;
  double no_progress_m = 1.0;
  // With a map only. 1 s, not 3 s: with the map the dead end's RETURN is the search to the
  // nearest frontier, so turning back as soon as nothing is left ahead costs nothing, and
  // each of the 3 s went on into a mapped room or arm (office 168.6 -> 131.5 s over 5
  // seeds, subt 718.7 -> 705.8 s, depot 77.7 -> 58.2 s; forest 77.0 -> 80.0 s). 0.5 s,
  // checked every 2nd step, and 30 lattice cells of frontier to go on (issue 16): in small
  // rooms and open halls a shadow behind a pillar kept the end-point rule flying on where
  // the search to the nearest frontier was quicker. 25 Dec, seed 1: small 100.4 -> 85.8 s,
  // stage_cave 44.2 -> 36.4 s, ca_cave 57.0 -> 43.0 s, office 113.3 -> 122.8 s; 5 seeds:
  // office 131.5 -> 120.2, small 90.5 -> 86.3, subt 705.8 -> 717.8, forest 80.0 -> 90.6 s.
  double no_frontier_time_s = 0.3;
  double frontier_ray_m = 25.0;          // with a map: how far branch rays look for unknown
  // With a map: frontier search ahead (> scanner range). 6 m made the simulator's closed loop
  // 2% quicker (2268.2 s against 2315.6 s, 5 seeds of 12 worlds and maps), but declared the
  // first dead end within a second of the start, where all behind the vehicle is never
  // observed and A* calls it free: a vehicle on DDS, without the closed loop's stopping
  // envelope, flew back into an unseen wall in 2 of 3 runs of small seed 2 (12 m: 2 of 3;
  // 24 m: 0 of 3, min clearance 0.55 m). 25 Dec.
  double frontier_radius_m = 24.0;
  // With the map search: a frontier nearer than this by path whose route leaves backwards
  // (more than 90 degrees off the heading) is a dead end of the way ahead. 0: off (the
  // default). 3 m in the simulator's closed loop: 25 Dec, 12 worlds and maps x seeds 1-3,
  // with the arrival check (start_return at a frontier seen through): tb3_sandbox 13.2 ->
  // 12.3 s, the sum 2280.3 -> 2248.0 s. Off because it turns the vehicle round into the
  // scanner's blind sector, where A* calls never-observed space free: the closed loop's
  // stopping envelope holds its vehicle there until it has looked, but a vehicle on DDS
  // (`adit vehicle`, a real airframe) has no such envelope, and on small seed 2 it flew
  // backwards into an unseen wall 2.6 s after its start. Costs one more map search every
  // frontier_every-th step while exploring.
  double behind_frontier_m = 0.0;
  uint32_t min_frontier_cells = 30;      // lattice hits (every 2nd map cell) that make a frontier
  uint32_t frontier_every = 2;           // steps between frontier searches
  double revisit_m = 15.0;               // flown over old trail this far: a loop closed
  uint32_t max_path_points = 1024;       // direct path scratch (512 m at 0.5 m)
  // The frontier search over the map (used when frontier.map_size_x_m > 0 and the input
  // carries a map); its max_path_points is capped at max_path_points.
  FrontierSearchConfig frontier{};
  // > 0: no map extent known in advance, as on a real vehicle: each search covers the
  // map's known part (ExplorerMap::known_bounds) plus frontier_margin_m, in at most this
  // many coarse cells preallocated (a larger known part: a window around the vehicle).
  // frontier.map_origin_m and map_size_* are then ignored. 0: the frontier config as given.
  uint32_t frontier_max_cells = 0;
  double frontier_margin_m = 2.0;
  uint32_t route_refresh_every = 10;     // steps between searches while returning
  double route_ahead_m = 3.0;            // goal override this far along the route
  // What the search counts as a frontier, in metres whatever its cell: at least
  // frontier_min_length_m of edge cells (lround(length / cell) of them) within
  // frontier_window_half_m (lround(half / cell) cells) each side of the frontier cell.
  // They set frontier.min_frontier_cells and frontier.window_cells: on the planner's 0.1 m
  // cells (frontier_as_planner, the default) 8 in 13 x 13; on 0.2 m cells 4 in 7 x 7.
  // 0.3 m / 0.4 m (the baseline's frontier, 4 in 7 x 7 of 0.1 m) also goes for the smaller
  // frontiers, at doors too narrow for A*: seed 1, 25 Dec, willow-full 484.0 -> 522.8 s
  // (explored 0.898 -> 0.902), willow-full-0.05 439.6 -> 449.1 s (0.919 -> 0.930),
  // ca_cave 37.5 -> 57.8 s, the 12 worlds and maps of the table 2318.8 -> 2387.6 s.
  double frontier_window_half_m = 0.6;
  double frontier_min_length_m = 0.8;
  // The frontier search on the planner's own cells: ExploreStep sets frontier.cell_m to the
  // frame's voxel edge and frontier.clearance_cells from A*'s robot_radius_m, as for the
  // baseline, so that a frontier the search reaches is one A* can fly to. false: frontier.
  // cell_m and clearance_cells as configured (0.2 m and 1 by default), which keep only
  // 0.3 m off the walls and pass doors A* does not: on willow-full the vehicle chose such
  // frontiers and gave them up one after another (60 dead ends, 0.869 explored at the 900 s
  // limit, 25 Dec). Seed 1, 25 Dec, after the route fix (advance_route by legs): willow-full
  // 900 s (0.868, not home) -> 484.0 s (0.898, home, 1.39 m/s), and every world and map of
  // the table within 1.05x of the nearest-frontier baseline. Before that fix the planner's
  // cells lost willow-full's west half (home at 612.1 s, 0.564): every route west from one
  // room doubled back round its wall and the vehicle hovered at it (see route_progress.h).
  bool frontier_as_planner = true;
};

enum class ExplorerMode : uint8_t { kExplore, kReturn, kHome, kDone };
const char* explorer_mode_name(ExplorerMode mode) noexcept;

// Optional global 2D map (the vehicle's own, built from its scans): value 0-100, 255
// unknown, at a world point. A plain function pointer so that stages stay free of the
// mapper's type.
struct ExplorerMap {
  const void* context = nullptr;
  uint8_t (*value_at)(const void* context, double x_m, double y_m) noexcept = nullptr;
  double resolution_m = 0.05;
  // The rectangle holding every known cell (world metres); false when nothing is known.
  // Optional; needed by ExplorerConfig::frontier_max_cells.
  bool (*known_bounds)(const void* context, Eigen::Vector2d& lo_m, Eigen::Vector2d& hi_m) noexcept = nullptr;
  bool valid() const noexcept { return value_at != nullptr && resolution_m > 0.0; }
};

struct ExplorerInput {
  double time_s = 0.0;
  Pose pose{};
  const LaserScan* scan = nullptr;     // may be null (no openings this step)
  EndpointResult endpoint{};           // the latest end-point stage result
  bool has_plan = false;               // false before the first plan
  AstarStatus plan_status = AstarStatus::kNoPath;  // the latest plan's status
  ExplorerMap map{};
};

struct ExplorerDecision {
  ExplorerMode mode = ExplorerMode::kExplore;
  bool goal_override = false;          // plan to goal_m instead of the end-point
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
  // RETURN/HOME/DONE: fly these world points directly (no planning); count 0 otherwise.
  const Eigen::Vector3d* path_m = nullptr;
  uint32_t path_count = 0;
  // The path is the vehicle's own trail (or the hover point): flown before, so it may be
  // flown without a plan. A map-search route is not: it may pass closer to walls than the
  // planner allows, so without a usable plan the vehicle hovers instead.
  bool path_is_trail = false;
  bool dead_end = false;               // a dead end was declared on this step
  bool oscillation = false;            // an oscillation was broken on this step
};

struct ExplorerBranch {
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();  // unit, world frame
  bool taken = false;
};

inline constexpr uint32_t kMaxBranches = 6;

struct ExplorerJunction {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  uint32_t crumb = 0;                  // trail index at the junction
  uint32_t branch_count = 0;
  ExplorerBranch branches[kMaxBranches];
};

class Explorer {
 public:
  // Errors name the field and value (non-finite, non-positive, zero capacities).
  static Expected<Explorer> create(const ExplorerConfig& config);

  // One decision per frame. A non-finite pose or time changes nothing (mode kept, no
  // override, no path).
  ExplorerDecision step(const ExplorerInput& in) noexcept;

  ExplorerMode mode() const noexcept { return mode_; }
  uint32_t junction_count() const noexcept { return junction_count_; }
  const ExplorerJunction& junction(uint32_t i) const noexcept { return junctions_[i]; }
  uint32_t breadcrumb_count() const noexcept { return crumb_count_; }
  const Eigen::Vector3d& breadcrumb(uint32_t i) const noexcept { return crumbs_[i]; }
  uint32_t dead_ends() const noexcept { return dead_ends_; }
  uint32_t oscillations_broken() const noexcept { return oscillations_; }
  uint32_t frontiers_given_up() const noexcept { return frontier_ ? frontier_->given_up_count() : 0; }
  // Searches whose known map did not fit frontier_max_cells (a window was searched).
  uint32_t frontier_areas_cut() const noexcept { return frontier_areas_cut_; }
  bool uses_frontier_search() const noexcept { return frontier_.has_value(); }
  bool has_home() const noexcept { return crumb_count_ > 0; }
  Eigen::Vector3d home_m() const noexcept { return crumb_count_ > 0 ? crumbs_[0] : Eigen::Vector3d::Zero(); }
  const ExplorerConfig& config() const noexcept { return config_; }

 private:
  explicit Explorer(const ExplorerConfig& c) : config_(c) {}
  void observe_openings(const ExplorerInput& in) noexcept;
  void update_taken(const Eigen::Vector2d& p) noexcept;
  bool branch_unexplored(const ExplorerJunction& j, const ExplorerBranch& b,
                         const ExplorerMap& map) const noexcept;
  bool frontier_along(const Eigen::Vector2d& from, const Eigen::Vector2d& dir,
                      const ExplorerMap& map) const noexcept;
  bool frontier_ahead(const ExplorerInput& in) const noexcept;
  bool revisiting(const Eigen::Vector2d& p) const noexcept;
  void start_return(const ExplorerInput& in) noexcept;
  void set_search_area(const ExplorerInput& in) noexcept;
  bool frontier_close_behind(const ExplorerInput& in) noexcept;
  void reset_timers(double t, const Eigen::Vector2d& p) noexcept;
  uint32_t fill_path() noexcept;
  bool start_route(const ExplorerInput& in, bool home) noexcept;
  void follow_route(const ExplorerInput& in, ExplorerDecision& d) noexcept;

  ExplorerConfig config_;
  std::vector<Eigen::Vector3d> crumbs_;
  uint32_t crumb_count_ = 0;
  std::vector<ExplorerJunction> junctions_;
  uint32_t junction_count_ = 0;
  std::vector<Eigen::Vector3d> path_;
  std::vector<double> flip_times_;     // ring of max_flips + 1
  uint32_t flip_next_ = 0;
  uint32_t flip_total_ = 0;

  ExplorerMode mode_ = ExplorerMode::kExplore;
  uint32_t target_crumb_ = 0;
  int32_t target_junction_ = -1;
  bool committed_ = false;
  double commit_until_s_ = 0.0;
  Eigen::Vector2d commit_goal_m_ = Eigen::Vector2d::Zero();
  double bad_since_s_ = -1.0;
  double no_frontier_since_s_ = -1.0;
  double anchor_time_s_ = 0.0;
  double revisit_m_ = 0.0;
  uint32_t frontier_tick_ = 0;
  Eigen::Vector2d previous_position_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d anchor_m_ = Eigen::Vector2d::Zero();
  bool has_previous_endpoint_ = false;
  Eigen::Vector2d previous_endpoint_m_ = Eigen::Vector2d::Zero();
  uint32_t dead_ends_ = 0;
  uint32_t oscillations_ = 0;

  // The frontier search's route (RETURN/HOME with a map): path_[0, route_count_),
  // flown from route_next_.
  std::optional<FrontierSearch> frontier_;
  uint32_t route_count_ = 0;
  uint32_t route_next_ = 0;
  Eigen::Vector2d route_unknown_dir_ = Eigen::Vector2d::UnitX();
  uint32_t route_tick_ = 0;
  uint32_t frontier_areas_cut_ = 0;
  // Progress along the route: its target, the route length left at the last progress, and
  // the steps left in which a new route's reference is taken (and whether it has a new
  // target).
  Eigen::Vector2d progress_target_m_ = Eigen::Vector2d::Constant(1e300);
  double progress_remaining_m_ = 1e300;
  uint32_t progress_rebase_steps_ = 0;
  bool progress_new_target_ = false;
  bool frontier_on_known_map_ = false;  // frontier_max_cells: the area follows the map
  // HOME because the search found no frontier and did reach home from where it ran; false:
  // the search was cut off (it found neither), so frontiers are looked for on the way home.
  bool home_verified_ = true;
};

}  // namespace adit
