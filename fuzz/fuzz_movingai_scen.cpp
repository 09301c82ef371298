// libFuzzer target: Moving AI scenario loader (.scen and .3dscen). The first input byte
// chooses the format (bit 0: 3D) and the map shape (bits 1-2, from kShapes); the rest is the
// file. The shapes are those of the data sets' maps, so real scenario lines are in range.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "platform/movingai.h"

namespace {
constexpr adit::GridShape kShapes2d[4] = {{512, 512, 1}, {256, 256, 1}, {49, 49, 1}, {1, 1, 1}};
constexpr adit::GridShape kShapes3d[4] = {{105, 132, 105}, {246, 154, 205}, {896, 390, 255}, {4, 4, 4}};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool is_3d = (data[0] & 1U) != 0;
  const adit::GridShape shape = (is_3d ? kShapes3d : kShapes2d)[(data[0] >> 1U) & 3U];
  const std::string path =
      adit::fuzz::write_file(is_3d ? "input.3dscen" : "input.scen", data + 1, size - 1);
  adit::Expected<std::vector<adit::MovingAiScenario>> scen =
      adit::load_movingai_scenarios(path, shape);
  if (scen) {
    for (const adit::MovingAiScenario& s : *scen) {
      if (!shape.contains(s.start) || !shape.contains(s.goal) || !(s.optimal_length >= 0.0) ||
          s.significant_decimals < 0) {
        __builtin_trap();
      }
    }
  }
  return 0;
}
