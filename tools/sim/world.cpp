#include "tools/sim/world.h"

#include <algorithm>
#include <string>

namespace adit::sim {

namespace {
constexpr int64_t kMaxCells = int64_t{1} << 31;  // 2 G cells; a bad size, not a real world
}

Expected<World> World::create(Eigen::Vector2d origin_m, int32_t nx, int32_t ny,
                              double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    return make_error("world: resolution_m must be finite and > 0, got " +
                      std::to_string(resolution_m));
  }
  if (!origin_m.allFinite()) return make_error("world: origin_m is not finite");
  if (nx <= 0 || ny <= 0 || int64_t{nx} * int64_t{ny} > kMaxCells) {
    return make_error("world: shape " + std::to_string(nx) + " x " + std::to_string(ny) +
                      " is empty or larger than 2^31 cells");
  }
  World w;
  w.origin_m_ = origin_m;
  w.resolution_m_ = resolution_m;
  w.inv_res_ = 1.0 / resolution_m;
  w.nx_ = nx;
  w.ny_ = ny;
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  w.cells_.assign(n, kCellRock);
  w.band_index_.assign(n, 0);
  w.palette_.reserve(256);
  w.palette_.push_back(Band{0.0F, 0.0F});  // index 0: rock cells
  return w;
}

bool World::set_free(int32_t ix, int32_t iy, float floor_m, float ceiling_m) {
  if (!contains(ix, iy) || !std::isfinite(floor_m) || !std::isfinite(ceiling_m) ||
      !(floor_m < ceiling_m)) {
    return false;
  }
  std::size_t b = 1;
  for (; b < palette_.size(); ++b) {
    if (palette_[b].floor_m == floor_m && palette_[b].ceiling_m == ceiling_m) break;
  }
  if (b == palette_.size()) {
    if (palette_.size() >= 256) return false;
    palette_.push_back(Band{floor_m, ceiling_m});
  }
  const std::size_t i = linear(ix, iy);
  cells_[i] = kCellFree;
  band_index_[i] = static_cast<uint8_t>(b);
  return true;
}

bool World::set_rock(int32_t ix, int32_t iy) noexcept {
  if (!contains(ix, iy)) return false;
  const std::size_t i = linear(ix, iy);
  cells_[i] = kCellRock;
  band_index_[i] = 0;
  return true;
}

std::size_t World::free_cells() const noexcept {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), kCellFree));
}

Band World::flyable_band() const noexcept {
  Band band{-1e9F, 1e9F};
  for (std::size_t b = 1; b < palette_.size(); ++b) {
    band.floor_m = std::max(band.floor_m, palette_[b].floor_m);
    band.ceiling_m = std::min(band.ceiling_m, palette_[b].ceiling_m);
  }
  if (palette_.size() < 2) band = Band{0.0F, 0.0F};
  return band;
}

}  // namespace adit::sim
