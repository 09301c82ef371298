// libFuzzer target: .npy reader (uint8 and float32 entry points on the same bytes).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "platform/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = adit::fuzz::write_file("input.npy", data, size);
  adit::Expected<adit::NpyU8> u8 = adit::read_npy_u8(path);
  // A success must hold exactly the voxels its shape promises.
  if (u8 && u8->data.size() != u8->shape.voxels()) __builtin_trap();
  adit::GridShape shape{};
  adit::Expected<std::vector<float>> f32 = adit::read_npy_f32(path, &shape);
  if (f32 && f32->size() != shape.voxels()) __builtin_trap();
  return 0;
}
