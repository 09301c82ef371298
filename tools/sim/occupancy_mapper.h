#pragma once
// OccupancyMapper: the 2.5D probability map built from 2D scans only (issue 5), as
// Cartographer's ProbabilityGrid: log-odds updates with hit 0.55 and miss 0.49,
// probabilities clamped to [0.1, 0.9], unknown until first observed. Per scan every cell
// is updated at most once, hits first (a cell hit by one beam is not cleared by another).
// The 3D local frame is the 2D map extruded over a configured height band; outside the
// band is occupied (100) so the planner stays in the band. Exported values: round(100 p),
// 255 unknown.
// Thread-safety: one thread per mapper. integrate() and cut() are noexcept and
// allocation-free; everything is sized in create().
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"
#include "memory/voxel_frame.h"
#include "tools/sim/column_fill.h"

namespace adit::sim {

inline constexpr uint8_t kMapUnknown = 255;

struct OccupancyMapConfig {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // corner of cell (0, 0)
  int32_t nx = 0;                 // cells along x
  int32_t ny = 0;                 // cells along y
  double resolution_m = 0.05;     // cell edge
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
  bool bad_pose = false;       // non-finite pose: nothing integrated
};

class OccupancyMapper {
 public:
  // Validates every field (naming it and its value) and allocates the map and scratch.
  static Expected<OccupancyMapper> create(const OccupancyMapConfig& config);

  // Integrates one scan taken at `pose` (the scan's (x, y) origin and yaw; z ignored).
  IntegrateResult integrate(const LaserScan& scan, const Pose& pose) noexcept;

  // Cell value 0-100 (round(100 p)) or kMapUnknown; outside the map: kMapUnknown.
  uint8_t value(int32_t ix, int32_t iy) const noexcept;
  // Probability of a known cell, or a negative number for unknown / outside.
  double probability(int32_t ix, int32_t iy) const noexcept;
  // The whole map as shape (nx, ny, 1). False (nothing written) on a shape mismatch.
  bool export_grid(GridView<uint8_t> out) const noexcept;
  // The local frame around position_m: shape (n, n, n), n = frame_size / frame_resolution,
  // origin snapped on the map lattice (x, y) and on multiples of the resolution (z). A
  // voxel inside the band takes the highest known value of the map cells its footprint
  // covers (a voxel coarser than the map must not step over a one-cell wall), 255 when
  // all of them are unknown or outside the map; outside the band 100. False on shape
  // mismatch or bad position.
  bool cut(const Eigen::Vector3d& position_m, GridView<uint8_t> out, VoxelFrame& frame) noexcept;

  GridShape map_shape() const noexcept { return GridShape{config_.nx, config_.ny, 1}; }
  GridShape frame_shape() const noexcept { return GridShape{n_, n_, n_}; }
  int32_t cell_x(double x_m) const noexcept;
  int32_t cell_y(double y_m) const noexcept;
  const OccupancyMapConfig& config() const noexcept { return config_; }
  std::size_t known_cells() const noexcept;

 private:
  explicit OccupancyMapper(const OccupancyMapConfig& c) : config_(c) {}
  bool contains(int32_t ix, int32_t iy) const noexcept {
    return ix >= 0 && iy >= 0 && ix < config_.nx && iy < config_.ny;
  }
  std::size_t linear(int32_t ix, int32_t iy) const noexcept {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(config_.nx) +
           static_cast<std::size_t>(ix);
  }
  void update(std::size_t i, float delta) noexcept;
  void clear_along(double x, double y, double dx, double dy, double length) noexcept;

  OccupancyMapConfig config_;
  float hit_logodds_ = 0.0F;
  float miss_logodds_ = 0.0F;
  float min_logodds_ = 0.0F;
  float max_logodds_ = 0.0F;
  std::vector<float> logodds_;     // NaN = unknown
  std::vector<uint16_t> stamp_;    // scan stamp of the last update (one update per scan)
  // value_thresholds_[v - 1] = logit((v - 0.5) / 100): a known cell's value is the number
  // of thresholds at or below its log-odds, i.e. round(100 p) without an exp per lookup.
  std::vector<double> value_thresholds_;
  // Per frame column / row: the map cells [lo, hi] its footprint covers, offsets from the
  // first cell of the frame (the frame origin is snapped on the map lattice).
  std::vector<int32_t> footprint_lo_;
  std::vector<int32_t> footprint_hi_;
  uint16_t scan_stamp_ = 0;
  int32_t n_ = 0;
  detail::ColumnFiller filler_;
};

}  // namespace adit::sim
