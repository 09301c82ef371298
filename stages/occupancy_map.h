#pragma once
// OccupancyMap: the vehicle's own 2.5D probability map, built from its 2D scans only, as
// Cartographer's ProbabilityGrid: log-odds updates with hit 0.55 and miss 0.49,
// probabilities clamped to [0.1, 0.9], unknown until first observed. Per scan every cell
// is updated at most once, hits first (a cell hit by one beam is not cleared by another).
//
// Sparse: the plane is cut into blocks of kBlockCells x kBlockCells cells, taken from a
// pool preallocated at create() (pool_blocks) as scans first reach them; nothing is sized
// from a world known in advance. A block table (open addressing, twice the pool) finds a
// block from its coordinates. When the pool is exhausted, updates of cells in blocks that
// cannot be had are dropped and counted (IntegrateResult::cells_dropped, blocks_refused()),
// never allocated. Each scan first takes the blocks under the frame around the vehicle, so
// a full pool costs far-away cells first; the mapping stage marks a frame bad when a
// dropped cell lies within the frame, so the vehicle never flies on a map that silently
// lost its own surroundings.
//
// The 3D local frame is the 2D map extruded over a configured height band; outside the
// band is occupied (100) so the planner stays in the band. Exported values: round(100 p),
// 255 unknown.
//
// Thread-safety: one writer thread (integrate(), integrate_near(), integrate_rest(), cut()).
// Any number of other threads may read value() / value_at() / probability() at the same
// time (the explorer's frontier search): cells and the block table are relaxed atomics, a
// block is published with a release store after it is initialised, so a reader sees each
// cell either before or after an update, never torn. The writer's calls are noexcept and
// allocation-free.
#include <atomic>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"
#include "memory/voxel_frame.h"
#include "stages/column_fill.h"

namespace adit {

inline constexpr uint8_t kMapUnknown = 255;

struct OccupancyMapConfig {
  // Corner of cell (0, 0): the map's lattice (cells extend to any side of it, negative
  // indices included). The frame cut snaps frames on this lattice.
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  double resolution_m = 0.05;     // cell edge
  // Blocks of kBlockCells^2 cells (6 KiB each) preallocated. The default holds every block
  // the vehicle sees exploring the whole subt world at 0.05 m with a margin (README).
  uint32_t pool_blocks = 8192;
  double hit_probability = 0.55;  // in (0.5, 1)
  double miss_probability = 0.49; // in (0, 0.5)
  double min_probability = 0.1;   // clamp, in (0, 0.5)
  double max_probability = 0.9;   // clamp, in (0.5, 1)
  double max_range_m = 20.0;      // finite ranges above this are treated as no return
  double no_return_free_m = 20.0; // a beam without return clears this far (0 = not at all)
  // The local frame cut from the map.
  double frame_resolution_m = 0.1;
  double frame_size_m = 5.0;
  double band_floor_m = 0.0;      // the extruded band [floor, ceiling) gets the map's value
  double band_ceiling_m = 1.0;
};

struct IntegrateResult {
  uint32_t beams_used = 0;     // finite or no-return beams that updated the map
  uint32_t beams_invalid = 0;  // NaN or <= 0 ranges, skipped
  uint32_t cells_dropped = 0;  // updates lost because the block pool was exhausted
  // Chebyshev distance (m) from the scan's origin to the nearest dropped cell; +inf if none.
  double nearest_dropped_m = 0.0;
  bool bad_pose = false;       // non-finite pose or scan angles: nothing integrated
};

class OccupancyMap {
 public:
  static constexpr int32_t kBlockShift = 5;
  static constexpr int32_t kBlockCells = 1 << kBlockShift;  // 32 cells a side
  // Cell indices are limited to +-kMaxCell (at 0.05 m: +-26 km): beyond, nothing is stored.
  static constexpr int32_t kMaxCell = 1 << 29;

  // Validates every field (naming it and its value) and allocates the pool and the table.
  static Expected<OccupancyMap> create(const OccupancyMapConfig& config);

  // Integrates one scan taken at `pose` (the scan's (x, y) origin and yaw; z ignored).
  IntegrateResult integrate(const LaserScan& scan, const Pose& pose) noexcept;

  // The same integration in two parts, so that the mapping stage hands its frame on before
  // the far cells of 20 m beams are written. integrate_near() updates only the cells of the
  // blocks under the local frame around the pose (every cell cut() reads there) and keeps
  // where each beam leaves them; integrate_rest() then updates every other cell of that
  // scan. Together they update exactly the cells integrate() does, to the same values:
  // each cell once per scan, hits first, and the two cell sets are disjoint (a beam that
  // leaves a rectangle of blocks from inside never comes back). A scan still pending is
  // finished before any other is integrated, so the map never skips a part.
  IntegrateResult integrate_near(const LaserScan& scan, const Pose& pose) noexcept;
  IntegrateResult integrate_rest() noexcept;
  bool has_pending_rest() const noexcept { return pending_.walks > 0 || pending_.hits > 0; }

  // Cell value 0-100 (round(100 p)) or kMapUnknown (never observed, or no block there).
  uint8_t value(int32_t ix, int32_t iy) const noexcept;
  uint8_t value_at(double x_m, double y_m) const noexcept { return value(cell_x(x_m), cell_y(y_m)); }
  // Probability of a known cell, or a negative number for unknown.
  double probability(int32_t ix, int32_t iy) const noexcept;

  // The local frame around position_m: shape (n, n, n), n = frame_size / frame_resolution,
  // origin snapped on the map lattice (x, y) and on multiples of the resolution (z). A
  // voxel inside the band takes the highest known value of the map cells its footprint
  // covers (a voxel coarser than the map must not step over a one-cell wall), 255 when
  // all of them are unknown; outside the band 100. False on shape mismatch or bad position.
  bool cut(const Eigen::Vector3d& position_m, GridView<uint8_t> out, VoxelFrame& frame) noexcept;

  // The cell rectangle [lo, hi] (inclusive) holding every allocated block; false if none.
  bool known_bounds(int32_t& lo_x, int32_t& lo_y, int32_t& hi_x, int32_t& hi_y) const noexcept;
  // The map's cells in [lo, lo + out.shape) as a (nx, ny, 1) grid of values.
  bool export_grid(int32_t lo_x, int32_t lo_y, GridView<uint8_t> out) const noexcept;

  GridShape frame_shape() const noexcept { return GridShape{n_, n_, n_}; }
  int32_t cell_x(double x_m) const noexcept;
  int32_t cell_y(double y_m) const noexcept;
  Eigen::Vector2d cell_center(int32_t ix, int32_t iy) const noexcept;
  const OccupancyMapConfig& config() const noexcept { return config_; }
  std::size_t known_cells() const noexcept;
  // Pool use (any thread; relaxed): blocks taken, and requests refused for lack of one.
  uint32_t blocks_used() const noexcept { return pool_->used.load(std::memory_order_relaxed); }
  uint64_t blocks_refused() const noexcept { return pool_->refused.load(std::memory_order_relaxed); }

  OccupancyMap(OccupancyMap&&) noexcept = default;
  OccupancyMap& operator=(OccupancyMap&&) noexcept = default;

 private:
  explicit OccupancyMap(const OccupancyMapConfig& c) : config_(c) {}
  static constexpr std::size_t kCellsPerBlock = static_cast<std::size_t>(kBlockCells) * kBlockCells;
  static constexpr uint64_t kEmptyKey = ~uint64_t{0};
  // Block coordinates offset by 2^30 (|block| < 2^25 since |cell| < kMaxCell), so that no
  // key is ever kEmptyKey (block (-1, -1) packed as two's complement would be).
  static uint64_t key_of(int32_t bx, int32_t by) noexcept {
    constexpr int64_t kOffset = int64_t{1} << 30;
    return (static_cast<uint64_t>(bx + kOffset) << 32) | static_cast<uint64_t>(by + kOffset);
  }
  // The block holding the cell, -1 if none (and, with `create`, none could be taken).
  int32_t find_block(int32_t bx, int32_t by) const noexcept;
  int32_t find_or_take_block(int32_t bx, int32_t by) noexcept;
  // Takes the blocks under the local frame around (x, y), if the pool has them.
  void take_blocks_around(double x_m, double y_m) noexcept;
  // The cell's storage index, -1 when it has no block and none can be taken.
  int64_t writable_cell(int32_t ix, int32_t iy) noexcept;
  float logodds(int32_t ix, int32_t iy) const noexcept;
  void update(int32_t ix, int32_t iy, float delta, IntegrateResult& result) noexcept;
  void update_cell(std::size_t i, float delta) noexcept;  // at most once per scan
  // A beam's cell walk (exact ray casting, Amanatides-Woo), resumable where it stopped.
  struct BeamWalk {
    int32_t ix = 0, iy = 0;        // the cell entered at t_enter
    int32_t step_x = 0, step_y = 0;
    double t_max_x = 0.0, t_max_y = 0.0;      // distance (m) to the next x / y cell edge
    double t_delta_x = 0.0, t_delta_y = 0.0;  // distance (m) across a cell in x / y
    double t_enter = 0.0;                     // distance (m) at which cell (ix, iy) is entered
    double length = 0.0;                      // the beam clears [0, length)
  };
  // Cells [bx0, bx1] x [by0, by1] in block coordinates (inclusive).
  struct BlockRect {
    int32_t bx0 = 0, by0 = 0, bx1 = -1, by1 = -1;
    bool contains(int32_t bx, int32_t by) const noexcept {
      return bx >= bx0 && bx <= bx1 && by >= by0 && by <= by1;
    }
  };
  // The blocks holding the cells within half_m (Chebyshev) of (x, y).
  BlockRect blocks_around(double x_m, double y_m, double half_m) const noexcept;
  BeamWalk start_walk(double x, double y, double dx, double dy, double length) const noexcept;
  // Clears the beam's cells from where it stands to its length; with `near`, stops at the
  // first cell of a block outside it and returns true (the walk then resumes from there).
  bool walk(BeamWalk& w, const BlockRect* near, IntegrateResult& result) noexcept;
  // integrate() and integrate_near(): hits and misses within `near` (nullptr: everywhere);
  // the rest kept in pending_.
  IntegrateResult integrate_within(const LaserScan& scan, const Pose& pose, bool split) noexcept;
  uint8_t value_of_logodds(float l) const noexcept;

  OccupancyMapConfig config_;
  float hit_logodds_ = 0.0F;
  float miss_logodds_ = 0.0F;
  float min_logodds_ = 0.0F;
  float max_logodds_ = 0.0F;
  // Pool: pool_blocks x kCellsPerBlock log-odds (NaN = unknown) and scan stamps (writer
  // only), and each block's coordinates.
  std::unique_ptr<std::atomic<float>[]> logodds_;
  std::unique_ptr<uint16_t[]> stamp_;
  std::unique_ptr<int32_t[]> block_x_;
  std::unique_ptr<int32_t[]> block_y_;
  // Block table: key (block coordinates) -> pool index, linear probing, never deleted.
  std::unique_ptr<std::atomic<uint64_t>[]> table_keys_;
  std::unique_ptr<std::atomic<int32_t>[]> table_blocks_;
  uint64_t table_mask_ = 0;
  struct PoolCounters {
    std::atomic<uint32_t> used{0};     // written by the writer only
    std::atomic<uint64_t> refused{0};  // written by the writer only
  };
  std::unique_ptr<PoolCounters> pool_;
  // Writer's one-entry cache of the last block looked up.
  int32_t cache_bx_ = 0;
  int32_t cache_by_ = 0;
  int32_t cache_block_ = -1;
  // value_thresholds_[v - 1] = logit((v - 0.5) / 100): a known cell's value is the number
  // of thresholds at or below its log-odds, i.e. round(100 p) without an exp per lookup.
  std::unique_ptr<double[]> value_thresholds_;
  // Per frame column / row: the map cells [lo, hi] its footprint covers, offsets from the
  // first cell of the frame (the frame origin is snapped on the map lattice).
  std::unique_ptr<int32_t[]> footprint_lo_;
  std::unique_ptr<int32_t[]> footprint_hi_;
  // What integrate_near() left for integrate_rest(): the walks that left the near blocks
  // and the hits outside them (kMaxScanBeams each, allocated at create()).
  struct PendingRest {
    uint32_t walks = 0;
    uint32_t hits = 0;
    std::unique_ptr<BeamWalk[]> walk;
    std::unique_ptr<int32_t[]> hit_x;
    std::unique_ptr<int32_t[]> hit_y;
    std::unique_ptr<float[]> hit_range_m;
  };
  PendingRest pending_;
  uint16_t scan_stamp_ = 0;
  int32_t n_ = 0;
  detail::ColumnFiller filler_;
};

}  // namespace adit
