#pragma once
// VoxelFrame: where a local-map grid sits in the world. Voxel (i, j, k) covers
// [origin + (i, j, k) * resolution, origin + (i+1, j+1, k+1) * resolution) and its centre
// is origin + (i + 0.5, j + 0.5, k + 0.5) * resolution (metres, world frame, axis-aligned).
#include <cmath>

#include <Eigen/Core>

#include "memory/grid_shape.h"

namespace adit {

struct VoxelFrame {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  // outer corner of voxel (0, 0, 0)
  double resolution_m = 0.1;                           // edge of one voxel
  GridShape shape{};

  Eigen::Vector3d center_of(Index3 v) const noexcept {
    return origin_m + resolution_m * Eigen::Vector3d(v.x + 0.5, v.y + 0.5, v.z + 0.5);
  }
  // The voxel containing world point p; may lie outside the grid (check shape.contains).
  Index3 voxel_of(const Eigen::Vector3d& p) const noexcept {
    const Eigen::Vector3d q = (p - origin_m) / resolution_m;
    return Index3{static_cast<int32_t>(std::floor(q.x())), static_cast<int32_t>(std::floor(q.y())),
                  static_cast<int32_t>(std::floor(q.z()))};
  }
};

}  // namespace adit
