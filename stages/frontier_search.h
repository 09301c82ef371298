#pragma once
// FrontierSearch: where to go when the end-point rule has nothing left ahead (issue 5).
// A breadth-first search over a coarse copy of the vehicle's own 2D map, from the vehicle
// through known free space, to the nearest frontier (free space next to unknown space,
// Yamauchi 1997) or to a given goal (home). In a tunnel network the known free space is
// the tunnels already seen, so the way there is the way the vehicle came, back to the
// nearest junction with a branch nobody has looked into.
//
// Coarse cells (cell_m, a whole number of map cells) are read lazily from the map during
// a search: occupied when any map cell in them is >= occupied_value, unknown when all are
// unknown, free otherwise; just outside the searched area too (read, never entered: the
// border of an area cut to a window is no frontier where the map is known beyond it). A
// cell is traversable when it is free and no occupied cell lies within clearance_cells
// (Chebyshev), so the path keeps the vehicle off the walls; moves
// are 8-connected without corner cutting. An edge cell is a free cell with an unknown
// 4-neighbour; a frontier cell is a traversable edge cell with at least
// min_frontier_cells edge cells in its window (window_cells each side, 7 x 7 by default:
// a stretch of the boundary of the known space, not the cell in front of a hole in a wall
// seen at grazing angle), farther than given_up_radius_m from every point passed to
// give_up() (frontiers that could not be explored: shadows behind pillars, pockets too
// narrow to enter). The path is the BFS
// path shortened by line-of-sight over traversable cells, as world points (cell centres).
//
// Thread-safety: one thread. search_*() are noexcept and allocation-free: create() sizes
// every array for the map's extent.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"

namespace adit {

struct FrontierSearchConfig {
  Eigen::Vector2d map_origin_m = Eigen::Vector2d::Zero();  // corner of the searched area
  // The map's cell lattice (a corner of one of its cells): set_area() keeps the searched
  // area's corner on it, so the search samples map cell centres.
  Eigen::Vector2d map_lattice_m = Eigen::Vector2d::Zero();
  double map_size_x_m = 0.0;          // extent along x, > 0
  double map_size_y_m = 0.0;          // extent along y, > 0
  double map_resolution_m = 0.05;     // the map's cell edge
  double cell_m = 0.2;                // coarse cell edge: a whole number of map cells
  uint8_t occupied_value = 50;        // a map value (0-100) this high is a wall
  uint32_t clearance_cells = 1;       // occupied cells this close make a cell untraversable
  uint32_t min_frontier_cells = 4;    // edge cells in the window around a frontier cell
  // Half edge of that window in cells: (2 window_cells + 1)^2 cells, 1..16 (3: 7 x 7).
  uint32_t window_cells = 3;
  double given_up_radius_m = 1.5;
  uint32_t max_given_up = 256;
  uint32_t max_path_points = 1024;
  // Coarse cells preallocated: 0 = exactly the map_size area; more lets set_area() grow the
  // searched area up to this many cells at run time.
  uint32_t max_cells = 0;
};

// The map as the explorer reads it: value 0-100, 255 unknown, at a world point.
using FrontierMapValue = uint8_t (*)(const void* context, double x_m, double y_m) noexcept;

enum class FrontierStatus : uint8_t {
  kFound,         // a path to a frontier (or the goal)
  kNone,          // nothing reachable (no frontier left / goal unreachable)
  kStartOutside,  // the start lies outside the searched area
  kPathTooLong,   // the path does not fit max_path_points
};

struct FrontierResult {
  FrontierStatus status = FrontierStatus::kNone;
  uint32_t path_count = 0;                 // points in path(), start first, target last
  Eigen::Vector2d target_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d unknown_dir = Eigen::Vector2d::UnitX();  // frontier: towards the unknown
  double length_m = 0.0;                   // along the shortened path
  uint32_t cells_visited = 0;
};

class FrontierSearch {
 public:
  // Errors name the field and its value.
  static Expected<FrontierSearch> create(const FrontierSearchConfig& config);

  // The nearest frontier from `from_m`.
  FrontierResult search_frontier(const void* map, FrontierMapValue value_at,
                                 const Eigen::Vector2d& from_m) noexcept;
  // A path from `from_m` to the traversable cell nearest `goal_m` (within 1 m).
  FrontierResult search_goal(const void* map, FrontierMapValue value_at,
                             const Eigen::Vector2d& from_m, const Eigen::Vector2d& goal_m) noexcept;

  // Whether a coarse cell within one cell (Chebyshev) of `point_m` is still a frontier
  // cell by the search's own test (the map read afresh; a given-up point is no frontier).
  // False outside the searched area. For a target chosen earlier: once the scans have
  // seen it, it is none.
  bool is_frontier_near(const void* map, FrontierMapValue value_at, const Eigen::Vector2d& point_m) noexcept;

  // Makes [lo_m, hi_m] the searched area (its corner snapped on the map lattice), e.g. the
  // known part of a map with no extent known in advance. At most capacity_cells() coarse
  // cells: a larger area is cut to a window of that many around keep_m (false then).
  // Between searches only; the frontiers given up stay given up (they are world points).
  bool set_area(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                const Eigen::Vector2d& keep_m) noexcept;
  std::size_t capacity_cells() const noexcept { return flags_.size(); }
  // The frontier near `point_m` is not to be chosen again (false when the list is full).
  bool give_up(const Eigen::Vector2d& point_m) noexcept;
  uint32_t given_up_count() const noexcept { return given_up_count_; }

  const Eigen::Vector2d* path() const noexcept { return path_.data(); }
  const FrontierSearchConfig& config() const noexcept { return config_; }

 private:
  explicit FrontierSearch(const FrontierSearchConfig& c) : config_(c) {}
  enum : uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };
  FrontierResult run(const void* map, FrontierMapValue value_at, const Eigen::Vector2d& from_m,
                     const Eigen::Vector2d* goal_m) noexcept;
  uint8_t state(int32_t cx, int32_t cy) noexcept;
  uint8_t read_state(int32_t cx, int32_t cy) const noexcept;  // from the map, uncached
  bool traversable(int32_t cx, int32_t cy) noexcept;
  bool edge_cell(int32_t cx, int32_t cy) noexcept;
  bool frontier(int32_t cx, int32_t cy, Eigen::Vector2d& unknown_dir) noexcept;
  bool line_of_sight(int32_t ax, int32_t ay, int32_t bx, int32_t by) noexcept;
  bool near_given_up(const Eigen::Vector2d& p) const noexcept;
  Eigen::Vector2d centre_of(int32_t cx, int32_t cy) const noexcept;
  std::size_t linear(int32_t cx, int32_t cy) const noexcept {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(cx);
  }
  bool contains(int32_t cx, int32_t cy) const noexcept {
    return cx >= 0 && cy >= 0 && cx < nx_ && cy < ny_;
  }

  FrontierSearchConfig config_;
  int32_t nx_ = 0;
  int32_t ny_ = 0;
  int32_t sub_ = 1;                     // map cells per coarse cell edge
  // Per coarse cell, valid when its stamp equals the search's: the cell's state (low 2
  // bits), bit 2 = state known, bit 3 = traversability known, bit 4 = traversable,
  // bit 5 = visited.
  std::vector<uint8_t> flags_;
  std::vector<uint32_t> stamp_;
  std::vector<int32_t> parent_;         // linear index of the BFS parent, -1 at the start
  std::vector<int32_t> queue_;          // BFS queue (every cell enters it at most once)
  std::vector<Eigen::Vector2d> path_;
  std::vector<Eigen::Vector2d> given_up_;
  uint32_t given_up_count_ = 0;
  uint32_t search_stamp_ = 0;
  const void* map_ = nullptr;
  FrontierMapValue value_at_ = nullptr;
};

}  // namespace adit
