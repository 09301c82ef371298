#pragma once
// .npy files (NumPy format 1.0/2.0/3.0), C order, 2D (ny, nx) or 3D (nz, ny, nx).
// Loaders check magic, version, header dict, dtype, fortran_order, shape and file size,
// and name the file and the field on error.
#include <string>
#include <vector>

#include "memory/expected.h"
#include "memory/grid_shape.h"

namespace adit {

struct NpyU8 {
  GridShape shape{};
  std::vector<uint8_t> data;  // shape.voxels() values, layout of memory/grid_shape.h
};

// Reads a uint8 array ('|u1' or '<u1'), 2D or 3D.
Expected<NpyU8> read_npy_u8(const std::string& path);
// Reads a little-endian float32 array ('<f4'), 2D or 3D.
Expected<std::vector<float>> read_npy_f32(const std::string& path, GridShape* shape_out);

// Writes a '<f4' array of `shape` (2D when shape.nz == 1).
Status write_npy_f32(const std::string& path, GridShape shape, const float* data);
Status write_npy_u8(const std::string& path, GridShape shape, const uint8_t* data);

}  // namespace adit
