#pragma once
// Synthetic local frames of every kind of content the planner meets (issue 15), so that
// stage costs are measured on their worst case and not only on the frames they were tuned
// on: tunnels along each axis, a vertical shaft, a junction, forest, office (1-voxel
// walls), dilated random blobs and i.i.d. clutter at several densities, all free, all
// occupied. Each frame is an n^3 cube of 5 m side (resolution 5/n m), 1 occupied, 0 free,
// in memory/grid.h's layout (x fastest). Seeded: the same (kind, n, seed) gives the same
// frame on every platform (SplitMix64, no standard-library distributions).
// Thread-safety: pure functions. Used by adit_bench, the tests and `adit esdt --kind`.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace adit::sim {

enum class FrameKind : uint8_t {
  kTunnelX,     // bench/esdt_bench.cpp's tunnel (2.4 m x 2 m, side branch to +y), along x
  kTunnelY,     // the same tunnel turned to run along y
  kTunnelZ,     // the same tunnel turned to run along z (its cross-section in x-y)
  kShaft,       // vertical round shaft, 1.2 m radius, rock around
  kJunction,    // two tunnels crossing (x and y) at the vehicle, and a shaft up from it
  kForest,      // vertical trunks (0.1-0.3 m radius) on open ground, floor below
  kOffice,      // rooms of 1-voxel walls every ~1.6 m with door gaps, floor and ceiling
  kBlobs1,      // balls of 2-voxel radius at random centres: ~1 % occupied
  kBlobs10,     // ~10 %
  kBlobs40,     // ~40 %
  kRandom5,     // i.i.d. occupied voxels, 5 %
  kRandom20,    // 20 %
  kRandom50,    // 50 %
  kAllFree,
  kAllOccupied,
};

constexpr int kFrameKindCount = 15;
constexpr double kFrameKindSideM = 5.0;

// An n^3 occupancy frame (1 occupied, 0 free) of a `side_m` cube centred on the vehicle,
// where voxel (ix, iy, iz) is free when is_free(x, y, z) holds at its centre (metres,
// relative to the cube's centre). Layout of memory/grid_shape.h. The frame kinds are built
// with it; benchmarks build frames of their own shapes with it.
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


// Every kind, in the order above.
const FrameKind* all_frame_kinds() noexcept;
// Short lower-case name ("tunnel_x", "blobs10", "all_free", ...), stable for scripts.
const char* frame_kind_name(FrameKind kind) noexcept;
// The kind whose name is `name`; false (and *kind untouched) when there is none.
bool parse_frame_kind(const std::string& name, FrameKind* kind) noexcept;

// The n^3 frame (n >= 1; n < 1 gives an empty vector). Allocates; not for the RT path.
std::vector<uint8_t> make_kind_frame(FrameKind kind, int n, uint64_t seed = 1);

}  // namespace adit::sim
