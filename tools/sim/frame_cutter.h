#pragma once
// FrameCutter: cuts the local-map frame (a cube of size_m, centred on the vehicle) out of
// the ground-truth World as a uint8 occupancy grid, 0 free / 100 rock, and says where it
// sits (VoxelFrame). The origin is snapped to the frame's resolution on the world's cell
// lattice, so with a resolution that is a whole multiple of the world's, every voxel
// covers whole world cells. A voxel's value is the world's at the voxel's centre
// (World::is_occupied(frame.center_of(v))); outside the world is rock.
// Thread-safety: one thread per FrameCutter (it owns scratch). No allocation in cut().
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/voxel_frame.h"
#include "stages/column_fill.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct FrameCutConfig {
  double resolution_m = 0.1;  // voxel edge; size_m / resolution_m must be a whole number
  double size_m = 5.0;        // cube edge (the paper's 5 m window)
};

enum class FrameCutStatus : uint8_t {
  kOk,
  kShapeMismatch,  // `out` is not shape() (nothing written)
  kBadPosition,    // non-finite position (nothing written)
};

class FrameCutter {
 public:
  // Errors: resolution or size not finite/positive, size/resolution not a whole number,
  // or more than 512 voxels a side.
  static Expected<FrameCutter> create(const FrameCutConfig& config);

  // The frame around `position_m` (metres, world). Snaps origin: x, y on
  // world.origin + m * resolution, z on m * resolution (m integer), nearest to
  // position - size/2. Writes every voxel of `out` and sets `frame`.
  FrameCutStatus cut(const World& world, const Eigen::Vector3d& position_m,
                     GridView<uint8_t> out, VoxelFrame& frame) noexcept;

  // The snapped frame for a position, without cutting.
  VoxelFrame frame_at(const World& world, const Eigen::Vector3d& position_m) const noexcept;

  GridShape shape() const noexcept { return GridShape{n_, n_, n_}; }
  const FrameCutConfig& config() const noexcept { return config_; }

 private:
  explicit FrameCutter(const FrameCutConfig& config) : config_(config) {}
  FrameCutConfig config_;
  int32_t n_ = 0;
  std::vector<double> z_centres_;     // n
  std::vector<int16_t> band_lo_;      // 256: first free layer per palette entry
  std::vector<int16_t> band_hi_;      // 256: one past the last free layer
  detail::ColumnFiller filler_;       // per-column bands (inside value 0: free)
};

}  // namespace adit::sim
