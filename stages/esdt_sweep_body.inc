// The sweep's body (stages/esdt_sweep.cpp), included once per instruction set: plainly for
// the baseline build and again inside `#pragma GCC target("avx2")` for the AVX2 one, so
// that every helper below is compiled for the same target as the loop that inlines it.
// Not a header: it defines functions in the includer's namespace.

constexpr int32_t kUnroll = 4;  // offsets between two tests of "all proven"

inline V vmin(V a, V b) { return a < b ? a : b; }  // pminsd / vpminsd / smin
inline bool any_lane(V v) {
#if defined(ADIT_SWEEP_AVX2_BODY)
  const __m256i x = reinterpret_cast<__m256i>(v);
  return _mm256_testz_si256(x, x) == 0;
#else
  uint64_t w[sizeof(V) / sizeof(uint64_t)];
  std::memcpy(w, &v, sizeof(V));
  uint64_t r = 0;
  for (uint64_t x : w) r |= x;
  return r != 0;
#endif
}
inline V load(const int32_t* p) {
  V v;
  std::memcpy(&v, p, sizeof(V));
  return v;
}
inline void store(int32_t* p, V v) { std::memcpy(p, &v, sizeof(V)); }
inline V select(V mask, V a, V b) { return (mask & a) | (~mask & b); }

void sweep(const int32_t* in, int32_t* out, int32_t* mag, int32_t len,
             int32_t pitch, int32_t max_radius, uint8_t* needs_envelope) noexcept {
  const std::size_t p = static_cast<std::size_t>(pitch);
  const std::size_t n = static_cast<std::size_t>(len);
  const V zero = {};
  const V one = zero + 1;
  const V cap = zero + kNoBoundary;
  const V inf = zero + kSweepInf;
  for (std::size_t c = 0; c < p; c += kSweepLanes) {
    // Down the column: magnitudes, the distance to the other class below (into out), and
    // each class's smallest magnitude in the lane (the floor of what its sites can add).
    V floor_free = inf;
    V floor_occupied = inf;
    V prev = load(in + c) >> 31;
    V f = cap;
    for (std::size_t i = 0; i < n; ++i) {
      const V a = load(in + i * p + c);
      const V s = a >> 31;
      const V m = (a ^ s) - s;
      store(mag + i * p + c, m);
      floor_free = vmin(floor_free, select(s, inf, m));
      floor_occupied = vmin(floor_occupied, select(s, m, inf));
      f = select(s ^ prev, one, vmin(f + 1, cap));
      store(out + i * p + c, f);
      prev = s;
    }
    // Up the column: the distance to the other class above; each voxel starts from
    // min(its own m, b^2).
    V g = cap;
    for (std::size_t i = n; i-- > 0;) {
      const V s = load(in + i * p + c) >> 31;
      g = select(s ^ prev, one, vmin(g + 1, cap));
      prev = s;
      const V b = vmin(load(out + i * p + c), g);
      store(out + i * p + c, vmin(b * b, load(mag + i * p + c)));
    }
    V envelope = zero;
    for (std::size_t i = 0; i < n; ++i) {
      V best = load(out + i * p + c);
      const V s = load(in + i * p + c) >> 31;
      // A site of the voxel's own class at offset >= d adds at least floor + d^2; one of the
      // other class at least d^2 >= b^2, already in best.
      const V floor = select(s, floor_occupied, floor_free);
      // Offsets kUnroll at a time, one test a group. Past an end of the column the row index
      // is clamped: the clamped row is a real site whose offset is smaller than d, so its
      // candidate with d^2 is larger than one already seen and changes nothing.
      for (int32_t d = 1;; d += kUnroll) {
        const V bad = (best > floor + d * d) & ~envelope;
        if (!any_lane(bad)) break;
        if (d >= len) break;  // every site seen: exact
        if (d > max_radius) {
          envelope |= bad;
          break;
        }
        for (int32_t k = 0; k < kUnroll; ++k) {
          const int32_t e = d + k;
          const std::size_t ue = static_cast<std::size_t>(e);
          const std::size_t lo = i >= ue ? i - ue : 0;
          const std::size_t hi = i + ue < n ? i + ue : n - 1;
          best = vmin(best, load(mag + lo * p + c) + e * e);
          best = vmin(best, load(mag + hi * p + c) + e * e);
        }
      }
      store(out + i * p + c, (best ^ s) - s);
    }
    for (int32_t l = 0; l < kSweepLanes; ++l) {
      needs_envelope[c + static_cast<std::size_t>(l)] = envelope[l] != 0 ? 1 : 0;
    }
  }
}


// The x pass of up to kSweepLanes rows at once, one lane a row (see rows_x in the header).
void rows_x(const uint8_t* const* rows, int32_t* const* outs, int32_t count, int32_t nx,
            int32_t* scratch) noexcept {
  const std::size_t n = static_cast<std::size_t>(nx);
  constexpr std::size_t kL = static_cast<std::size_t>(kSweepLanes);
  int32_t* const cls = scratch;          // (x, lane): -1 occupied, 0 free
  int32_t* const fwd = scratch + n * kL;  // (x, lane): distance to the other class on the left
  for (std::size_t l = 0; l < kL; ++l) {
    const uint8_t* r = rows[l < static_cast<std::size_t>(count) ? l : 0];
    for (std::size_t x = 0; x < n; ++x) cls[x * kL + l] = r[x] != 0 ? -1 : 0;
  }
  const V zero = {};
  const V one = zero + 1;
  const V cap = zero + kNoBoundary;
  V prev = load(cls);
  V f = cap;
  for (std::size_t x = 0; x < n; ++x) {
    const V s = load(cls + x * kL);
    f = select(s ^ prev, one, vmin(f + 1, cap));
    prev = s;
    store(fwd + x * kL, f);
  }
  V g = cap;
  for (std::size_t x = n; x-- > 0;) {
    const V s = load(cls + x * kL);
    g = select(s ^ prev, one, vmin(g + 1, cap));
    prev = s;
    const V b = vmin(load(fwd + x * kL), g);
    store(fwd + x * kL, ((b * b) ^ s) - s);
  }
  for (std::size_t l = 0; l < static_cast<std::size_t>(count); ++l) {
    int32_t* o = outs[l];
    for (std::size_t x = 0; x < n; ++x) o[x] = fwd[x * kL + l];
  }
}
