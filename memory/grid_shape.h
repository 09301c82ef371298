#pragma once
// GridShape and Index3: the size of a flat voxel array and how a voxel is addressed.
// Layout is x fastest, then y, then z: index = (z * ny + y) * nx + x. A .npy array of
// shape (nz, ny, nx) in C order, or (ny, nx) for 2D, has exactly this layout.
#include <cstddef>
#include <cstdint>

namespace adit {

struct Index3 {
  int32_t x = 0;
  int32_t y = 0;
  int32_t z = 0;
  friend constexpr bool operator==(Index3 a, Index3 b) noexcept {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend constexpr bool operator!=(Index3 a, Index3 b) noexcept { return !(a == b); }
};

struct GridShape {
  int32_t nx = 0;  // voxels along x (columns)
  int32_t ny = 0;  // voxels along y (rows)
  int32_t nz = 1;  // voxels along z (layers); 1 for a 2D grid

  constexpr std::size_t voxels() const noexcept {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
           static_cast<std::size_t>(nz);
  }
  // 2 for a single-layer grid, else 3. Planning uses 8- or 26-connectivity accordingly.
  constexpr int dims() const noexcept { return nz == 1 ? 2 : 3; }
  constexpr bool empty() const noexcept { return nx <= 0 || ny <= 0 || nz <= 0; }
  constexpr int32_t longest_axis() const noexcept {
    return nx > ny ? (nx > nz ? nx : nz) : (ny > nz ? ny : nz);
  }
  constexpr bool contains(Index3 p) const noexcept {
    return p.x >= 0 && p.y >= 0 && p.z >= 0 && p.x < nx && p.y < ny && p.z < nz;
  }
  // Linear index of an in-bounds voxel. Callers check contains() first.
  constexpr std::size_t index(Index3 p) const noexcept {
    return (static_cast<std::size_t>(p.z) * static_cast<std::size_t>(ny) +
            static_cast<std::size_t>(p.y)) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(p.x);
  }
  constexpr Index3 unindex(std::size_t i) const noexcept {
    const std::size_t row = i / static_cast<std::size_t>(nx);
    return Index3{static_cast<int32_t>(i % static_cast<std::size_t>(nx)),
                  static_cast<int32_t>(row % static_cast<std::size_t>(ny)),
                  static_cast<int32_t>(row / static_cast<std::size_t>(ny))};
  }
  // True when every axis of this shape is within the same axis of `max`.
  constexpr bool fits_in(GridShape max) const noexcept {
    return nx <= max.nx && ny <= max.ny && nz <= max.nz;
  }
  friend constexpr bool operator==(GridShape a, GridShape b) noexcept {
    return a.nx == b.nx && a.ny == b.ny && a.nz == b.nz;
  }
  friend constexpr bool operator!=(GridShape a, GridShape b) noexcept { return !(a == b); }
};

}  // namespace adit
