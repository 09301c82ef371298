#pragma once
// Internal to adit (the frame cuts of stages/occupancy_map and tools/sim): fills a cubic n^3 frame (x fastest, then y, then z, as GridShape)
// from per-column free bands. Column c = y * n + x holds inside[c] for layers
// lo[c] <= k < hi[c] and `outside` elsewhere. Layer k equals layer k - 1 except in the
// columns whose band starts or ends at k, so each layer is a memcpy of the one below plus
// a few patches (columns bucketed by lo and hi with a counting sort): ~n^3 bytes copied,
// O(n^2) other work. Scratch is allocated once in the constructor.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace adit::detail {

class ColumnFiller {
 public:
  ColumnFiller() = default;
  explicit ColumnFiller(int32_t n)
      : n_(n), lo_(columns(), 0), hi_(columns(), 0), inside_(columns(), 0),
        lo_start_(static_cast<std::size_t>(n) + 2, 0), hi_start_(static_cast<std::size_t>(n) + 2, 0),
        lo_cols_(columns(), 0), hi_cols_(columns(), 0) {}

  // Per-column inputs, n * n each, written by the caller before fill().
  int16_t* lo() noexcept { return lo_.data(); }
  int16_t* hi() noexcept { return hi_.data(); }
  uint8_t* inside() noexcept { return inside_.data(); }

  void fill(uint8_t outside, uint8_t* out) noexcept {
    const std::size_t cols = columns();
    const auto n = static_cast<std::size_t>(n_);
    // Layer 0, and the columns that change at each higher layer, bucketed by layer.
    std::fill(lo_start_.begin(), lo_start_.end(), 0U);
    std::fill(hi_start_.begin(), hi_start_.end(), 0U);
    for (std::size_t c = 0; c < cols; ++c) {
      const int16_t lo = lo_[c];
      const int16_t hi = hi_[c];
      const bool band = lo < hi;
      out[c] = (band && lo <= 0 && hi > 0) ? inside_[c] : outside;
      if (band && lo > 0 && lo < n_) ++lo_start_[static_cast<std::size_t>(lo) + 1];
      if (band && hi > 0 && hi < n_ && hi > lo) ++hi_start_[static_cast<std::size_t>(hi) + 1];
    }
    for (std::size_t k = 1; k < n + 2; ++k) {
      lo_start_[k] += lo_start_[k - 1];
      hi_start_[k] += hi_start_[k - 1];
    }
    // After the prefix sums, start[k] = columns with an event below layer k = where
    // bucket k begins; it is used as that bucket's write cursor.
    for (std::size_t c = 0; c < cols; ++c) {
      const int16_t lo = lo_[c];
      const int16_t hi = hi_[c];
      if (!(lo < hi)) continue;
      if (lo > 0 && lo < n_) lo_cols_[lo_start_[static_cast<std::size_t>(lo)]++] = static_cast<uint32_t>(c);
      if (hi > 0 && hi < n_) hi_cols_[hi_start_[static_cast<std::size_t>(hi)]++] = static_cast<uint32_t>(c);
    }
    // The cursors moved bucket k's start to bucket k + 1's start; bucket k is now
    // [start[k - 1], start[k]).
    for (std::size_t k = 1; k < n; ++k) {
      uint8_t* layer = out + k * cols;
      std::memcpy(layer, layer - cols, cols);
      for (uint32_t e = lo_start_[k - 1]; e < lo_start_[k]; ++e) layer[lo_cols_[e]] = inside_[lo_cols_[e]];
      for (uint32_t e = hi_start_[k - 1]; e < hi_start_[k]; ++e) layer[hi_cols_[e]] = outside;
    }
  }

 private:
  std::size_t columns() const noexcept {
    return static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  }
  int32_t n_ = 0;
  std::vector<int16_t> lo_, hi_;
  std::vector<uint8_t> inside_;
  std::vector<uint32_t> lo_start_, hi_start_;
  std::vector<uint32_t> lo_cols_, hi_cols_;
};

}  // namespace adit::detail
