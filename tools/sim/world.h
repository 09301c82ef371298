#pragma once
// World: the simulator's 2.5D ground truth. A 2D occupancy grid (0 free, 100 rock) of
// square cells, and for every free cell a vertical band [floor_m, ceiling_m) of free air.
// A point (x, y, z) is rock when its cell is rock, lies outside the grid, or
// z < floor_m or z >= ceiling_m of its cell (metres, world frame, z up).
// Bands are stored as a palette (at most 255 distinct (floor, ceiling) pairs) and a
// uint8 band index per cell, so that a several-hundred-metre world at 0.05 m stays small.
// Thread-safety: const queries are safe from any number of threads; building is not.
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/pose.h"

namespace adit::sim {

inline constexpr uint8_t kCellFree = 0;
inline constexpr uint8_t kCellRock = 100;

struct Band {
  float floor_m = 0.0F;    // lowest free height
  float ceiling_m = 0.0F;  // first rock height above the floor
};

class World {
 public:
  // A world of nx * ny cells, all rock, cell (0, 0) covering [origin, origin + resolution).
  // Errors: non-positive or non-finite resolution, empty or too-large shape, bad origin.
  static Expected<World> create(Eigen::Vector2d origin_m, int32_t nx, int32_t ny,
                                double resolution_m);

  // Build phase. Makes cell (ix, iy) free with band [floor_m, ceiling_m). Returns false
  // (and changes nothing) when the cell is outside, floor_m >= ceiling_m, a value is not
  // finite, or the palette is full (255 distinct bands).
  bool set_free(int32_t ix, int32_t iy, float floor_m, float ceiling_m);
  // Makes cell (ix, iy) rock; false when outside.
  bool set_rock(int32_t ix, int32_t iy) noexcept;
  void set_start(const Pose& start) noexcept { start_ = start; }

  // Queries. Units: metres. Outside the grid is rock.
  bool is_occupied(double x_m, double y_m, double z_m) const noexcept {
    const int32_t ix = cell_x(x_m);
    const int32_t iy = cell_y(y_m);
    if (!cell_free(ix, iy)) return true;
    const Band& b = band_of(ix, iy);
    return z_m < static_cast<double>(b.floor_m) || z_m >= static_cast<double>(b.ceiling_m);
  }
  bool cell_free(int32_t ix, int32_t iy) const noexcept {
    return contains(ix, iy) && cells_[linear(ix, iy)] == kCellFree;
  }
  // Band of a free cell (undefined content for rock cells: band 0 is {0, 0}).
  const Band& band_of(int32_t ix, int32_t iy) const noexcept {
    return palette_[band_index_[linear(ix, iy)]];
  }
  bool contains(int32_t ix, int32_t iy) const noexcept {
    return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_;
  }
  // Cell index of a coordinate (may be outside the grid). Floor division.
  int32_t cell_x(double x_m) const noexcept { return to_cell((x_m - origin_m_.x()) * inv_res_); }
  int32_t cell_y(double y_m) const noexcept { return to_cell((y_m - origin_m_.y()) * inv_res_); }
  Eigen::Vector2d cell_center(int32_t ix, int32_t iy) const noexcept {
    return origin_m_ + resolution_m_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }

  // The 2D ground-truth grid: shape (nx, ny, 1), values 0 or 100, x fastest.
  GridView<const uint8_t> grid() const noexcept {
    return {cells_.data(), GridShape{nx_, ny_, 1}};
  }
  const uint8_t* band_indices() const noexcept { return band_index_.data(); }
  const std::vector<Band>& palette() const noexcept { return palette_; }
  // The band free everywhere a vehicle can be: from the highest floor to the lowest
  // ceiling over the palette's free bands (entry 0 is rock). Its floor is not below its
  // ceiling when no such band exists (or the world is all rock).
  Band flyable_band() const noexcept;
  Eigen::Vector2d origin_m() const noexcept { return origin_m_; }
  double resolution_m() const noexcept { return resolution_m_; }
  int32_t nx() const noexcept { return nx_; }
  int32_t ny() const noexcept { return ny_; }
  const Pose& start() const noexcept { return start_; }
  std::size_t free_cells() const noexcept;

 private:
  World() = default;
  std::size_t linear(int32_t ix, int32_t iy) const noexcept {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(ix);
  }
  static int32_t to_cell(double q) noexcept {
    // Clamp before the cast so that far-away or non-finite points are simply outside.
    if (!(q > -1.0e9)) return -1000000000;
    if (q > 1.0e9) return 1000000000;
    return static_cast<int32_t>(std::floor(q));
  }

  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  double resolution_m_ = 0.05;
  double inv_res_ = 20.0;
  int32_t nx_ = 0;
  int32_t ny_ = 0;
  std::vector<uint8_t> cells_;
  std::vector<uint8_t> band_index_;
  std::vector<Band> palette_;
  Pose start_{};
};

}  // namespace adit::sim
