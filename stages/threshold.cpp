#include "stages/threshold.h"

#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  const std::size_t n = occupancy.size();
  const uint8_t* in = occupancy.data;
  uint8_t* out = occupied.data;
  const auto threshold = static_cast<unsigned>(config_.occupied_above);
  const uint8_t unknown_value = config_.unknown_is_occupied ? 1 : 0;
  std::size_t count = 0;
  std::size_t bad = 0;
  std::size_t i = 0;
#if defined(__SSE2__)
  // 16 voxels a step (a 100^3 frame is 1 MB: the scalar table loop took ~1.4 ms of the
  // 0.05 m frame). Unsigned compares by saturating subtraction; values 101..254 are above
  // any threshold (<= 100), so they come out occupied as the scalar rule says.
  const __m128i zero = _mm_setzero_si128();
  const __m128i one = _mm_set1_epi8(1);
  const __m128i thr = _mm_set1_epi8(static_cast<char>(threshold));
  const __m128i hundred = _mm_set1_epi8(100);
  const __m128i unknown = _mm_set1_epi8(static_cast<char>(kOccupancyUnknown));
  const __m128i unknown_out = _mm_set1_epi8(static_cast<char>(unknown_value));
  __m128i count_acc = zero;  // 64-bit lane sums of occupied flags
  __m128i bad_acc = zero;    // and of bad-value flags
  for (; i + 16 <= n; i += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i));
    const __m128i is_unknown = _mm_cmpeq_epi8(v, unknown);
    const __m128i at_most_thr = _mm_cmpeq_epi8(_mm_subs_epu8(v, thr), zero);
    const __m128i above = _mm_andnot_si128(at_most_thr, one);  // 1 where v > threshold
    const __m128i o = _mm_or_si128(_mm_andnot_si128(is_unknown, above),
                                   _mm_and_si128(is_unknown, unknown_out));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), o);
    const __m128i at_most_100 = _mm_cmpeq_epi8(_mm_subs_epu8(v, hundred), zero);
    const __m128i b = _mm_andnot_si128(_mm_or_si128(at_most_100, is_unknown), one);
    count_acc = _mm_add_epi64(count_acc, _mm_sad_epu8(o, zero));
    bad_acc = _mm_add_epi64(bad_acc, _mm_sad_epu8(b, zero));
  }
  alignas(16) uint64_t lanes[2];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), count_acc);
  count += static_cast<std::size_t>(lanes[0] + lanes[1]);
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), bad_acc);
  bad += static_cast<std::size_t>(lanes[0] + lanes[1]);
#endif
  // The rest (or everything without SSE2): the same rule, one voxel at a time.
  for (; i < n; ++i) {
    const unsigned v = in[i];
    const uint8_t o = v == kOccupancyUnknown ? unknown_value : static_cast<uint8_t>(v > threshold ? 1 : 0);
    out[i] = o;
    count += o;
    bad += (v > 100 && v != kOccupancyUnknown) ? 1 : 0;
  }
  result.occupied = count;
  result.bad_values = bad;
  if (bad > 0) {
    // Bad input is rare (a corrupt frame): only then look for the first bad voxel.
    for (std::size_t j = 0; j < n; ++j) {
      if (in[j] > 100 && in[j] != kOccupancyUnknown) {
        result.first_bad_index = j;
        break;
      }
    }
  }
  if (result.bad_values > 0) result.status = ThresholdStatus::kBadValue;
  return result;
}

}  // namespace adit
