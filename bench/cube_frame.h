#pragma once
// cube_frame: an n^3 occupancy frame (1 occupied, 0 free) of a `side_m` cube centred on
// the vehicle, where voxel (ix, iy, iz) is free when is_free(x, y, z) holds at its centre
// (metres, relative to the cube's centre). Layout of memory/grid_shape.h.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace adit::bench {

template <class IsFree>
std::vector<uint8_t> cube_frame(int n, double side_m, IsFree is_free) {
  const double res = side_m / n;
  std::vector<uint8_t> occ(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) *
                           static_cast<std::size_t>(n));
  std::size_t i = 0;
  for (int iz = 0; iz < n; ++iz) {
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix, ++i) {
        const double x = (ix + 0.5) * res - side_m / 2;
        const double y = (iy + 0.5) * res - side_m / 2;
        const double z = (iz + 0.5) * res - side_m / 2;
        occ[i] = is_free(x, y, z) ? 0 : 1;
      }
    }
  }
  return occ;
}

}  // namespace adit::bench
