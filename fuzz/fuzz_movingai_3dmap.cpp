// libFuzzer target: Moving AI .3dmap loader.
//
// A header like "voxel 2097152 2 51" is a valid, empty 214-million-voxel map: the loader
// must allocate and clear it, which is linear in the declared size but takes seconds under
// ASan on a loaded machine, i.e. a fuzzer "timeout" that is no bug. Inputs whose header
// declares between kSkipAboveVoxels and the loader's cap (2^28) are therefore skipped;
// headers above the cap (rejected before allocating) and products that wrap around 64 bits
// are still fuzzed, as is everything small.
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_support.h"
#include "platform/movingai.h"

namespace {

constexpr double kSkipAboveVoxels = 1 << 24;  // 16 M voxels, ~20 ms to clear
constexpr double kLoaderCapVoxels = 1 << 28;  // kMaxVoxels3d in platform/movingai.cpp

// X * Y * Z of the first "voxel X Y Z" line (as a double, so it cannot wrap); 0 if none.
double declared_voxels(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size < 256 ? size : 256);
  const std::size_t at = text.find("voxel");
  if (at == std::string::npos) return 0.0;
  const char* p = text.c_str() + at + 5;
  double product = 1.0;
  for (int k = 0; k < 3; ++k) {
    while (*p == ' ' || *p == '\t') ++p;
    if (std::isdigit(static_cast<unsigned char>(*p)) == 0) return 0.0;
    char* end = nullptr;
    product *= std::strtod(p, &end);
    p = end;
  }
  return product;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const double voxels = declared_voxels(data, size);
  if (voxels > kSkipAboveVoxels && voxels <= kLoaderCapVoxels) return 0;
  const std::string path = adit::fuzz::write_file("input.3dmap", data, size);
  adit::Expected<adit::MovingAiMap> map = adit::load_movingai_3dmap(path);
  if (map && map->occupancy.size() != map->shape.voxels()) __builtin_trap();
  return 0;
}
