// The sweep's body (stages/esdt_sweep.cpp), included once per instruction set: plainly for
// the baseline build and again inside `#pragma GCC target("avx2")` for the AVX2 one, so
// that every helper below is compiled for the same target as the loop that inlines it.
// Not a header: it defines functions in the includer's namespace.

constexpr int32_t kUnroll = 4;  // offsets between two tests of "all proven"
static_assert(kUnroll == 4, "the sweeps reduce a group as a tree of four");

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

// Lanes c..c+kSweepLanes-1 of in's row i, lanes at or past `width` as +1 (see the header).
inline V load_in(const int32_t* in, std::size_t stride, std::size_t i, std::size_t c, V valid) {
  return select(valid, load(in + i * stride + c), valid - valid + 1);
}
// -1 on lanes c + l < width, 0 on the others.
inline V lanes_below(std::size_t c, int32_t width) {
  V lane;
  for (int32_t l = 0; l < kSweepLanes; ++l) lane[l] = static_cast<int32_t>(c) + l;
  return lane < width;
}

// Where the sites of voxel i of an n-voxel column lie: offsets <= lo inside below it, <= hi
// above. Past `reach` (the farther end, or the radius if nearer) the sweep stops: every site
// seen (exact) past the farther end, else the lane goes to the envelope. Offsets up to `both`
// lie inside on both sides (the unclamped group).
struct ColumnRoom {
  std::size_t lo, hi, room, both, reach;
};
inline ColumnRoom column_room(std::size_t i, std::size_t n, std::size_t radius) {
  ColumnRoom r;
  r.lo = i;
  r.hi = n - 1 - i;
  r.room = r.lo > r.hi ? r.lo : r.hi;
  r.both = r.lo < r.hi ? r.lo : r.hi;
  r.reach = r.room < radius ? r.room : radius;
  return r;
}

void sweep(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out, int32_t* mag,
           int32_t len, int32_t pitch, int32_t max_radius, uint8_t* needs_envelope) noexcept {
  const std::size_t p = static_cast<std::size_t>(pitch);
  const std::size_t is = in_stride;
  const std::size_t n = static_cast<std::size_t>(len);
  const std::size_t ur = static_cast<std::size_t>(max_radius < 0 ? 0 : max_radius);
  const V zero = {};
  const V one = zero + 1;
  const V cap = zero + kNoBoundary;
  const V inf = zero + kSweepInf;
  for (std::size_t c = 0; c < p; c += kSweepLanes) {
    // Down the column: magnitudes, the distance to the other class below (into out), and
    // each class's smallest magnitude in the lane (the floor of what its sites can add).
    V floor_free = inf;
    V floor_occupied = inf;
    const V valid = lanes_below(c, width);
    V prev = load_in(in, is, 0, c, valid) >> 31;
    V f = cap;
    for (std::size_t i = 0; i < n; ++i) {
      const V a = load_in(in, is, i, c, valid);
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
      const V s = load_in(in, is, i, c, valid) >> 31;
      g = select(s ^ prev, one, vmin(g + 1, cap));
      prev = s;
      const V b = vmin(load(out + i * p + c), g);
      store(out + i * p + c, vmin(b * b, load(mag + i * p + c)));
    }
    V envelope = zero;
    for (std::size_t i = 0; i < n; ++i) {
      V best = load(out + i * p + c);
      const V s = load_in(in, is, i, c, valid) >> 31;
      // A site of the voxel's own class at offset >= d adds at least floor + d^2; one of the
      // other class at least d^2 >= b^2, already in best.
      const V floor = select(s, floor_occupied, floor_free);
      const int32_t* const mc = mag + c;
      // Sites past an end of the column are not there: a group reads only the offsets that
      // lie inside, and once both ends are passed every site has been seen (exact).
      const ColumnRoom room = column_room(i, n, ur);
      for (int32_t d = 1;; d += kUnroll) {
        const V bad = (best > floor + d * d) & ~envelope;
        if (!any_lane(bad)) break;
        const std::size_t ud = static_cast<std::size_t>(d);
        if (ud > room.reach) {
          if (ud <= room.room) envelope |= bad;  // else exact
          break;
        }
        // Offsets kUnroll at a time, one test a group; inside the column (most rows) the
        // group's candidates are reduced in a tree (min(a + e^2, b + e^2) = min(a, b) + e^2:
        // nothing overflows, see kSweepInf) so that `best` waits on one minimum a group, not
        // on 2 * kUnroll.
        if (ud + kUnroll - 1 <= room.both) {
          const int32_t* lo = mc + (i - ud) * p;
          const int32_t* hi = mc + (i + ud) * p;
          V t[kUnroll];
          for (int32_t k = 0; k < kUnroll; ++k) {
            const int32_t e = d + k;
            t[k] = vmin(load(lo), load(hi)) + e * e;
            lo -= p;
            hi += p;
          }
          best = vmin(best, vmin(vmin(t[0], t[1]), vmin(t[2], t[3])));
        } else {
          for (int32_t k = 0; k < kUnroll; ++k) {
            const int32_t e = d + k;
            const std::size_t ue = static_cast<std::size_t>(e);
            if (ue <= room.lo) best = vmin(best, load(mc + (i - ue) * p) + e * e);
            if (ue <= room.hi) best = vmin(best, load(mc + (i + ue) * p) + e * e);
          }
        }
      }
      store(out + i * p + c, (best ^ s) - s);
    }
    for (int32_t l = 0; l < kSweepLanes; ++l) {
      needs_envelope[c + static_cast<std::size_t>(l)] = envelope[l] != 0 ? 1 : 0;
    }
  }
}


// In place: r[j] lane l becomes r[l] lane j (an 8 x 8 block of int32; three rounds of
// two-input shuffles, as unpacklo/hi, unpacklo/hi 64 and a 128-bit swap would do).
static_assert(kSweepLanes == 8, "transpose8 is written for 8 lanes");
inline void transpose8(V* r) {
  const V lo32 = {0, 8, 1, 9, 4, 12, 5, 13};
  const V hi32 = {2, 10, 3, 11, 6, 14, 7, 15};
  const V lo64 = {0, 1, 8, 9, 4, 5, 12, 13};
  const V hi64 = {2, 3, 10, 11, 6, 7, 14, 15};
  const V lo128 = {0, 1, 2, 3, 8, 9, 10, 11};
  const V hi128 = {4, 5, 6, 7, 12, 13, 14, 15};
  V t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = __builtin_shuffle(r[k], r[k + 1], lo32);
    t[k + 1] = __builtin_shuffle(r[k], r[k + 1], hi32);
  }
  for (int k = 0; k < 8; k += 4) {
    u[k] = __builtin_shuffle(t[k], t[k + 2], lo64);
    u[k + 1] = __builtin_shuffle(t[k], t[k + 2], hi64);
    u[k + 2] = __builtin_shuffle(t[k + 1], t[k + 3], lo64);
    u[k + 3] = __builtin_shuffle(t[k + 1], t[k + 3], hi64);
  }
  for (int k = 0; k < 4; ++k) {
    r[k] = __builtin_shuffle(u[k], u[k + 4], lo128);
    r[k + 4] = __builtin_shuffle(u[k], u[k + 4], hi128);
  }
}

typedef uint8_t B8 __attribute__((vector_size(kSweepLanes)));

// The x pass of up to kSweepLanes rows at once, one lane a row (see rows_x in the header).
// The rows go in and out through 8 x 8 register transposes, 8 voxels of every row a step.
void rows_x(const uint8_t* const* rows, int32_t* const* outs, int32_t count, int32_t nx,
            int32_t* scratch) noexcept {
  const std::size_t n = static_cast<std::size_t>(nx);
  constexpr std::size_t kL = static_cast<std::size_t>(kSweepLanes);
  int32_t* const cls = scratch;          // (x, lane): -1 occupied, 0 free
  int32_t* const fwd = scratch + n * kL;  // (x, lane): distance to the other class on the left
  const uint8_t* in[kL];
  for (std::size_t l = 0; l < kL; ++l) in[l] = rows[l < static_cast<std::size_t>(count) ? l : 0];
  std::size_t x0 = 0;
  for (; x0 + kL <= n; x0 += kL) {
    V r[kL];
    for (std::size_t l = 0; l < kL; ++l) {
      B8 b;
      std::memcpy(&b, in[l] + x0, sizeof(B8));
      r[l] = __builtin_convertvector(b, V) != 0;  // -1 where occupied
    }
    transpose8(r);
    for (std::size_t j = 0; j < kL; ++j) store(cls + (x0 + j) * kL, r[j]);
  }
  for (std::size_t l = 0; l < kL; ++l) {
    for (std::size_t x = x0; x < n; ++x) cls[x * kL + l] = in[l][x] != 0 ? -1 : 0;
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
  const std::size_t m = static_cast<std::size_t>(count);
  x0 = 0;
  for (; x0 + kL <= n; x0 += kL) {
    V r[kL];
    for (std::size_t j = 0; j < kL; ++j) r[j] = load(fwd + (x0 + j) * kL);
    transpose8(r);
    for (std::size_t l = 0; l < m; ++l) store(outs[l] + x0, r[l]);
  }
  for (std::size_t l = 0; l < m; ++l) {
    for (std::size_t x = x0; x < n; ++x) outs[l][x] = fwd[x * kL + l];
  }
}

// The same sweep on 16-bit lanes, twice the columns a vector (see sweep_columns_narrow in
// the header for when it is exact). Plain (wrapping) arithmetic never wraps here: every
// finite magnitude is < kNarrowInf, kNarrowInf + (kNarrowMaxRadius + kUnroll)^2 < 2^16, and
// kNarrowCap (no boundary) squares to kNarrowInf. A voxel still at kNarrowInf when proven
// has no finite site at all (every finite answer is < kNarrowInf), so kSweepInf is exact.
inline W wmin(W a, W b) { return a < b ? a : b; }  // pminuw / vpminuw / umin
inline W wselect(W mask, W a, W b) { return (mask & a) | (~mask & b); }
inline W wload(const uint16_t* p) {
  W v;
  std::memcpy(&v, p, sizeof(W));
  return v;
}
inline void wstore(uint16_t* p, W v) { std::memcpy(p, &v, sizeof(W)); }
// 16 int32 lanes travel as two 8-lane halves: GCC scalarised compares on one 64-byte vector
// without AVX-512.
struct Pair {
  V lo, hi;
};
inline Pair load2(const int32_t* p) { return {load(p), load(p + kSweepLanes)}; }
inline void store2(int32_t* p, Pair v) {
  store(p, v.lo);
  store(p + kSweepLanes, v.hi);
}
inline W narrow(Pair v) {
  V2 t;
  std::memcpy(&t, &v.lo, sizeof(V));
  std::memcpy(reinterpret_cast<char*>(&t) + sizeof(V), &v.hi, sizeof(V));
  return __builtin_convertvector(t, W);
}
// Each 16-bit lane to 32 bits, zero- or sign-extended as Narrow's lanes are unsigned or not.
template <class Narrow>
inline Pair widen(Narrow w) {
  const V2 t = __builtin_convertvector(w, V2);
  Pair v;
  std::memcpy(&v.lo, &t, sizeof(V));
  std::memcpy(&v.hi, reinterpret_cast<const char*>(&t) + sizeof(V), sizeof(V));
  return v;
}
inline Pair sign_of(Pair a) { return {a.lo >> 31, a.hi >> 31}; }
// min(|a|, kNarrowInf), s = a's sign: kSweepInf becomes kNarrowInf, and every finite
// magnitude is below it (the narrow sweep's precondition), so it is kept.
inline V narrow_magnitude(V a, V s) { return vmin((a ^ s) - s, a - a + kNarrowInf); }
// The 16-bit classes (0xFFFF occupied) back to 32-bit signs (-1 occupied).
typedef int16_t WS __attribute__((vector_size(kSweepLanes * sizeof(int32_t))));
inline Pair wide_sign(W cls) { return widen(reinterpret_cast<WS>(cls)); }
// sign * b with kNarrowInf mapped back to kSweepInf.
inline V wide_signed(V b, V s) {
  const V none = b == kNarrowInf;
  const V w = (none & kSweepInf) | (~none & b);
  return (w ^ s) - s;
}
inline bool any_lane_w(W v) {
  V x;
  std::memcpy(&x, &v, sizeof(V));
  return any_lane(x);
}

inline Pair load2_in(const int32_t* in, std::size_t stride, std::size_t i, std::size_t c,
                     const Pair& valid) {
  return {load_in(in, stride, i, c, valid.lo), load_in(in, stride, i, c + kSweepLanes, valid.hi)};
}

// min over k < kUnroll of row[k * step] + sq[k]: a group of offsets on one side of the voxel
// only, the other side's lying past the column's end (step < 0: the rows above).
inline W one_side_group(const uint16_t* row, std::ptrdiff_t step, const W* sq) {
  W t[kUnroll];
  for (int32_t k = 0; k < kUnroll; ++k) {
    t[k] = wload(row) + sq[k];
    row += step;
  }
  return wmin(wmin(t[0], t[1]), wmin(t[2], t[3]));
}

void sweep_narrow(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out,
                  int32_t* scratch, int32_t len, int32_t pitch, int32_t max_radius,
                  uint8_t* needs_envelope) noexcept {
  const std::size_t p = static_cast<std::size_t>(pitch);
  const std::size_t is = in_stride;
  const std::size_t n = static_cast<std::size_t>(len);
  // Scratch (sweep_scratch_int32): magnitudes and best values, (row, lane) rows p apart,
  // then the lane group's classes, so that the input is read and converted once.
  uint16_t* const mag = reinterpret_cast<uint16_t*>(scratch);
  uint16_t* const tmp = mag + n * p;
  uint16_t* const classes = tmp + n * p;
  constexpr std::size_t kL = static_cast<std::size_t>(kNarrowLanes);
  const int32_t radius = max_radius < kNarrowMaxRadius ? max_radius : kNarrowMaxRadius;
  const std::size_t ur = static_cast<std::size_t>(radius < 0 ? 0 : radius);
  const W wz = {};
  // e^2 in every lane, for every offset a group reads or tests (table loads fold into the
  // adds; a multiply and a broadcast each did not).
  W squares[kNarrowMaxRadius + 2 * kUnroll];
  for (int32_t e = 0; e < kNarrowMaxRadius + 2 * kUnroll; ++e) {
    squares[e] = wz + static_cast<uint16_t>(e * e);
  }
  const W one = wz + 1;
  const W cap = wz + kNarrowCap;
  const W inf = wz + kNarrowInf;
  for (std::size_t c = 0; c < p; c += kNarrowLanes) {
    W floor_free = inf;
    W floor_occupied = inf;
    const Pair valid = {lanes_below(c, width), lanes_below(c + kSweepLanes, width)};
    W prev = narrow(sign_of(load2_in(in, is, 0, c, valid)));
    W f = cap;
    for (std::size_t i = 0; i < n; ++i) {
      const Pair a = load2_in(in, is, i, c, valid);
      const Pair sign = sign_of(a);
      const W m = narrow({narrow_magnitude(a.lo, sign.lo), narrow_magnitude(a.hi, sign.hi)});
      const W cls = narrow(sign);
      wstore(mag + i * p + c, m);
      wstore(classes + i * kL, cls);
      floor_free = wmin(floor_free, wselect(cls, inf, m));
      floor_occupied = wmin(floor_occupied, wselect(cls, m, inf));
      f = wselect(cls ^ prev, one, wmin(f + 1, cap));
      wstore(tmp + i * p + c, f);
      prev = cls;
    }
    W g = cap;
    for (std::size_t i = n; i-- > 0;) {
      const W cls = wload(classes + i * kL);
      g = wselect(cls ^ prev, one, wmin(g + 1, cap));
      prev = cls;
      const W b = wmin(wload(tmp + i * p + c), g);
      wstore(tmp + i * p + c, wmin(b * b, wload(mag + i * p + c)));
    }
    W envelope = wz;
    for (std::size_t i = 0; i < n; ++i) {
      W best = wload(tmp + i * p + c);
      const W cls = wload(classes + i * kL);
      const W floor = wselect(cls, floor_occupied, floor_free);
      const uint16_t* const mc = mag + c;
      // As in sweep(): only the offsets inside the column are read.
      const ColumnRoom room = column_room(i, n, ur);
      for (int32_t d = 1;; d += kUnroll) {
        const W bound = floor + squares[d];
        // best - min(best, bound) is best > bound's saturating difference: AVX2 has no
        // unsigned 16-bit compare.
        if (!any_lane_w((best - wmin(best, bound)) & ~envelope)) break;
        const std::size_t ud = static_cast<std::size_t>(d);
        if (ud > room.reach) {
          if (ud <= room.room) envelope |= reinterpret_cast<W>(best > bound);  // else exact
          break;
        }
        if (ud + kUnroll - 1 <= room.both) {
          // Inside the column (most rows): one tree minimum a group, so that `best` waits on
          // one minimum, not on 2 * kUnroll (min(a + e^2, b + e^2) = min(a, b) + e^2: nothing
          // wraps).
          const uint16_t* lo = mc + (i - ud) * p;
          const uint16_t* hi = mc + (i + ud) * p;
          W t[kUnroll];
          for (int32_t k = 0; k < kUnroll; ++k) {
            t[k] = wmin(wload(lo), wload(hi)) + squares[d + k];
            lo -= p;
            hi += p;
          }
          best = wmin(best, wmin(wmin(t[0], t[1]), wmin(t[2], t[3])));
        } else if (ud > room.lo && ud + kUnroll - 1 <= room.hi) {  // the bottom passed
          best = wmin(best, one_side_group(mc + (i + ud) * p, static_cast<std::ptrdiff_t>(p),
                                           squares + d));
        } else if (ud > room.hi && ud + kUnroll - 1 <= room.lo) {  // the top passed
          best = wmin(best, one_side_group(mc + (i - ud) * p, -static_cast<std::ptrdiff_t>(p),
                                           squares + d));
        } else {
          for (int32_t k = 0; k < kUnroll; ++k) {
            const std::size_t ue = ud + static_cast<std::size_t>(k);
            if (ue <= room.lo) best = wmin(best, wload(mc + (i - ue) * p) + squares[d + k]);
            if (ue <= room.hi) best = wmin(best, wload(mc + (i + ue) * p) + squares[d + k]);
          }
        }
      }
      const Pair b32 = widen(best);
      const Pair s = wide_sign(cls);
      store2(out + i * p + c, {wide_signed(b32.lo, s.lo), wide_signed(b32.hi, s.hi)});
    }
    for (int32_t l = 0; l < kNarrowLanes; ++l) {
      needs_envelope[c + static_cast<std::size_t>(l)] = envelope[l] != 0 ? 1 : 0;
    }
  }
}
