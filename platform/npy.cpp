// Placeholder; the .npy reader and writer replace this file.
#include "platform/npy.h"

namespace adit {
Expected<NpyU8> read_npy_u8(const std::string& path) { return make_error(path + ": .npy not built yet"); }
Expected<std::vector<float>> read_npy_f32(const std::string& path, GridShape*) {
  return make_error(path + ": .npy not built yet");
}
Status write_npy_f32(const std::string& path, GridShape, const float*) {
  return make_error(path + ": .npy not built yet");
}
Status write_npy_u8(const std::string& path, GridShape, const uint8_t*) {
  return make_error(path + ": .npy not built yet");
}
}  // namespace adit
