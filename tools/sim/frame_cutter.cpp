#include "tools/sim/frame_cutter.h"

#include <algorithm>
#include <cmath>
#include <string>


namespace adit::sim {

Expected<FrameCutter> FrameCutter::create(const FrameCutConfig& config) {
  if (!(std::isfinite(config.resolution_m) && config.resolution_m > 0.0)) {
    return make_error("frame cut: resolution_m must be > 0, got " +
                      std::to_string(config.resolution_m));
  }
  if (!(std::isfinite(config.size_m) && config.size_m > 0.0)) {
    return make_error("frame cut: size_m must be > 0, got " + std::to_string(config.size_m));
  }
  const double q = config.size_m / config.resolution_m;
  const double n = std::round(q);
  if (std::abs(q - n) > 1e-6 || n < 1.0 || n > 512.0) {
    return make_error("frame cut: size_m / resolution_m = " + std::to_string(q) +
                      " must be a whole number in 1..512");
  }
  FrameCutter f(config);
  f.n_ = static_cast<int32_t>(n);
  const auto nn = static_cast<std::size_t>(f.n_);
  f.z_centres_.assign(nn, 0.0);
  f.band_lo_.assign(256, 0);
  f.band_hi_.assign(256, 0);
  f.filler_ = detail::ColumnFiller(f.n_);
  std::fill(f.filler_.inside(), f.filler_.inside() + nn * nn, kCellFree);
  return f;
}

VoxelFrame FrameCutter::frame_at(const World& world,
                                 const Eigen::Vector3d& position_m) const noexcept {
  const double res = config_.resolution_m;
  const double half = 0.5 * config_.size_m;
  VoxelFrame frame;
  frame.resolution_m = res;
  frame.shape = shape();
  const Eigen::Vector2d wo = world.origin_m();
  frame.origin_m.x() = wo.x() + std::round((position_m.x() - half - wo.x()) / res) * res;
  frame.origin_m.y() = wo.y() + std::round((position_m.y() - half - wo.y()) / res) * res;
  frame.origin_m.z() = std::round((position_m.z() - half) / res) * res;
  return frame;
}

FrameCutStatus FrameCutter::cut(const World& world, const Eigen::Vector3d& position_m,
                                GridView<uint8_t> out, VoxelFrame& frame) noexcept {
  if (out.shape != shape() || out.data == nullptr) return FrameCutStatus::kShapeMismatch;
  if (!position_m.allFinite()) return FrameCutStatus::kBadPosition;
  frame = frame_at(world, position_m);
  const double res = frame.resolution_m;
  const int32_t n = n_;
  // Same arithmetic as VoxelFrame::center_of, so the result equals per-voxel queries.
  for (int32_t k = 0; k < n; ++k) {
    z_centres_[static_cast<std::size_t>(k)] = frame.origin_m.z() + res * (k + 0.5);
  }
  // Free layers of each palette band: centre z in [floor, ceiling).
  const std::vector<Band>& palette = world.palette();
  const double* z0 = z_centres_.data();
  const double* z1 = z0 + n;
  for (std::size_t b = 0; b < palette.size(); ++b) {
    if (b == 0) {
      band_lo_[0] = band_hi_[0] = 0;
      continue;
    }
    band_lo_[b] = static_cast<int16_t>(
        std::lower_bound(z0, z1, static_cast<double>(palette[b].floor_m)) - z0);
    band_hi_[b] = static_cast<int16_t>(
        std::lower_bound(z0, z1, static_cast<double>(palette[b].ceiling_m)) - z0);
  }
  // One 2D lookup per column.
  const uint8_t* bands = world.band_indices();
  const uint8_t* cells = world.grid().data;
  const auto wnx = static_cast<std::size_t>(world.nx());
  int16_t* col_lo = filler_.lo();
  int16_t* col_hi = filler_.hi();
  for (int32_t j = 0; j < n; ++j) {
    const int32_t iy = world.cell_y(frame.origin_m.y() + res * (j + 0.5));
    for (int32_t i = 0; i < n; ++i) {
      const int32_t ix = world.cell_x(frame.origin_m.x() + res * (i + 0.5));
      const auto c = static_cast<std::size_t>(j * n + i);
      std::size_t b = 0;
      if (world.contains(ix, iy)) {
        const std::size_t w = static_cast<std::size_t>(iy) * wnx + static_cast<std::size_t>(ix);
        b = cells[w] == kCellFree ? bands[w] : 0;
      }
      col_lo[c] = band_lo_[b];
      col_hi[c] = band_hi_[b];
    }
  }
  filler_.fill(kCellRock, out.data);
  return FrameCutStatus::kOk;
}

}  // namespace adit::sim
