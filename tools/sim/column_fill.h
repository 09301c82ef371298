#pragma once
// Internal to adit::sim: fills a cubic n^3 frame from per-column free bands, layer by
// layer (x fastest, matching GridShape's layout) so the writes are sequential.
// Column c = y * n + x is `inside[c]` for layers lo[c] <= k < hi[c] and `outside` elsewhere.
#include <cstdint>

namespace adit::sim::detail {

inline void fill_columns(const int16_t* lo, const int16_t* hi, const uint8_t* inside,
                         uint8_t outside, int32_t n, uint8_t* out) noexcept {
  const int32_t columns = n * n;
  for (int32_t k = 0; k < n; ++k) {
    uint8_t* layer = out + static_cast<std::ptrdiff_t>(k) * columns;
    const auto kk = static_cast<int16_t>(k);
    for (int32_t c = 0; c < columns; ++c) {
      layer[c] = (kk >= lo[c] && kk < hi[c]) ? inside[c] : outside;
    }
  }
}

}  // namespace adit::sim::detail
