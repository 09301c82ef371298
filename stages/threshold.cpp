#include "stages/threshold.h"

#include <string>

namespace adit {

Expected<ThresholdStage> ThresholdStage::create(const ThresholdConfig& config) {
  if (config.occupied_above < 0 || config.occupied_above > 100) {
    return make_error("threshold.occupied_above = " + std::to_string(config.occupied_above) +
                      ": must be in 0..100");
  }
  return ThresholdStage(config);
}

ThresholdResult ThresholdStage::step(GridView<const uint8_t> occupancy,
                                     GridView<uint8_t> occupied) const noexcept {
  ThresholdResult result;
  if (occupancy.shape != occupied.shape) {
    result.status = ThresholdStatus::kShapeMismatch;
    return result;
  }
  // A 256-entry table keeps the loop branch-free; values 101..254 are bad input, marked
  // occupied (the safe side) and counted so that the frame is reported bad.
  uint8_t table[256];
  const auto threshold = static_cast<unsigned>(config_.occupied_above);
  for (unsigned v = 0; v < 256; ++v) table[v] = v > threshold ? 1 : 0;
  table[kOccupancyUnknown] = config_.unknown_is_occupied ? 1 : 0;

  const std::size_t n = occupancy.size();
  const uint8_t* in = occupancy.data;
  uint8_t* out = occupied.data;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = table[in[i]];
    count += out[i];
  }
  result.occupied = count;
  for (std::size_t i = 0; i < n; ++i) {
    if (in[i] > 100 && in[i] != kOccupancyUnknown) {
      if (result.bad_values == 0) result.first_bad_index = i;
      ++result.bad_values;
    }
  }
  if (result.bad_values > 0) result.status = ThresholdStatus::kBadValue;
  return result;
}

}  // namespace adit
