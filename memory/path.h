#pragma once
// PathBuffer: caller-owned, fixed-capacity storage for a planned voxel path, start first.
#include <cstdint>

#include "memory/grid_shape.h"

namespace adit {

struct PathView {
  Index3* voxels = nullptr;  // capacity entries, owned by the caller
  uint32_t capacity = 0;
  uint32_t count = 0;        // voxels written, start first
};

}  // namespace adit
