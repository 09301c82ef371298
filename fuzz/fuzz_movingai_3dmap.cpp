// libFuzzer target: Moving AI .3dmap loader.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "platform/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = adit::fuzz::write_file("input.3dmap", data, size);
  adit::Expected<adit::MovingAiMap> map = adit::load_movingai_3dmap(path);
  if (map && map->occupancy.size() != map->shape.voxels()) __builtin_trap();
  return 0;
}
