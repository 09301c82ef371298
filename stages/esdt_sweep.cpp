// Column passes by bounded sweeps, one SIMD lane a column (issue 15).
//
// Why not the envelope everywhere: on clutter it is branchy (every short run of one class
// builds a new envelope, each push a data-dependent pop loop and a division), 25-30 ns a
// voxel on i.i.d. clutter against 2-3 on a tunnel. The sweep's cost depends only on how far
// the answer is, never on how the sites are arranged:
//
//   result(u) = min( b(u)^2, min over every site q of m(q) + (u - q)^2 )
//
// with m = |h| (the squared distance over the axes done so far; kSweepInf when none) and
// b(u) the distance along this column to the nearest voxel of the other class. The other
// class's voxels are targets (value 0), which b^2 accounts for; using their own m(q) in the
// second term as well only adds candidates >= (u - q)^2 >= b(u)^2, so it changes nothing and
// the sweep needs no class test. Sites are visited by increasing offset d = |u - q|; once
// the best value so far is <= d^2 no site at offset >= d can lower it, so the voxel is exact
// (a proof, not a guess); better, a site of the voxel's own class adds at least that
// class's smallest magnitude in the lane (its floor), so best <= floor + d^2 suffices: a
// column of equal sites (forest trunks seen along z) is proven at d = 1. A lane not proven within max_radius is handed back to the caller's
// exact envelope, which is cheap exactly there: few, far sites (open space, deep rock).
// Portable: GCC/Clang vector extensions (SSE2 baseline, NEON on
// aarch64); on x86-64 an AVX2 build of the same body is chosen once, at static
// initialisation, by a CPU check (AVX-512 would add nothing at 8 lanes of 32-bit sites
// that AVX2 does not do, and this machine has none to measure it on).
#include "stages/esdt_sweep.h"

#include <cstddef>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define ADIT_SWEEP_X86 1
#endif

// 32-byte vectors are only ever passed between inlined helpers of one build.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace adit::esdt_detail {
namespace {

typedef int32_t V __attribute__((vector_size(kSweepLanes * sizeof(int32_t))));
// "No boundary": its square is kSweepInf, and +1 on it cannot overflow.
constexpr int32_t kNoBoundary = int32_t{1} << 15;
static_assert(kNoBoundary * kNoBoundary == kSweepInf, "no boundary squares to kSweepInf");

typedef uint16_t W __attribute__((vector_size(kSweepLanes * sizeof(int32_t))));  // 16 lanes
typedef int32_t V2 __attribute__((vector_size(2 * kSweepLanes * sizeof(int32_t))));
constexpr int32_t kNarrowLanes = 2 * kSweepLanes;
constexpr uint16_t kNarrowInf = kSweepNarrowLimit;  // "no site" on 16-bit lanes
constexpr uint16_t kNarrowCap = 200;                // "no boundary": 200^2 = kNarrowInf
constexpr int32_t kNarrowMaxRadius = 64;
static_assert(kNarrowCap * kNarrowCap == kNarrowInf, "no boundary squares to no site");
static_assert(kNarrowInf + (kNarrowMaxRadius + 4) * (kNarrowMaxRadius + 4) < 65536,
              "the narrow sweep never wraps");

using SweepFn = void (*)(const int32_t*, std::size_t, int32_t, int32_t*, int32_t*, int32_t,
                         int32_t, int32_t, uint8_t*) noexcept;
using RowsXFn = void (*)(const uint8_t* const*, int32_t* const*, int32_t, int32_t,
                         int32_t*) noexcept;

namespace generic {
#include "stages/esdt_sweep_body.inc"
}  // namespace generic

#if defined(ADIT_SWEEP_X86)
#pragma GCC push_options
#pragma GCC target("avx2")
#define ADIT_SWEEP_AVX2_BODY 1
namespace avx2 {
#include "stages/esdt_sweep_body.inc"
}  // namespace avx2
#undef ADIT_SWEEP_AVX2_BODY
#pragma GCC pop_options
#endif

bool use_avx2() noexcept {
#if defined(ADIT_SWEEP_X86)
  __builtin_cpu_init();  // may run before the constructors that would call it
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}

// Chosen once, before main: the RT path only loads the pointers.
const bool kAvx2 = use_avx2();
#if defined(ADIT_SWEEP_X86)
const SweepFn kSweep = kAvx2 ? avx2::sweep : generic::sweep;
const SweepFn kSweepNarrow = kAvx2 ? avx2::sweep_narrow : generic::sweep_narrow;
const RowsXFn kRowsX = kAvx2 ? avx2::rows_x : generic::rows_x;
#else
const SweepFn kSweep = generic::sweep;
const SweepFn kSweepNarrow = generic::sweep_narrow;
const RowsXFn kRowsX = generic::rows_x;
#endif

}  // namespace

void sweep_columns(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out,
                   int32_t* mag, int32_t len, int32_t pitch, int32_t max_radius,
                   uint8_t* needs_envelope) noexcept {
  kSweep(in, in_stride, width, out, mag, len, pitch, max_radius, needs_envelope);
}

void sweep_columns_narrow(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out,
                          int32_t* mag, int32_t len, int32_t pitch, int32_t max_radius,
                          uint8_t* needs_envelope) noexcept {
  kSweepNarrow(in, in_stride, width, out, mag, len, pitch, max_radius, needs_envelope);
}

void sweep_columns_narrow_baseline(const int32_t* in, std::size_t in_stride, int32_t width,
                                   int32_t* out, int32_t* mag, int32_t len, int32_t pitch,
                                   int32_t max_radius, uint8_t* needs_envelope) noexcept {
  generic::sweep_narrow(in, in_stride, width, out, mag, len, pitch, max_radius, needs_envelope);
}

void sweep_columns_baseline(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out,
                            int32_t* mag, int32_t len, int32_t pitch, int32_t max_radius,
                            uint8_t* needs_envelope) noexcept {
  generic::sweep(in, in_stride, width, out, mag, len, pitch, max_radius, needs_envelope);
}

void rows_x(const uint8_t* const* rows, int32_t* const* outs, int32_t count, int32_t nx,
            int32_t* scratch) noexcept {
  kRowsX(rows, outs, count, nx, scratch);
}

void rows_x_baseline(const uint8_t* const* rows, int32_t* const* outs, int32_t count, int32_t nx,
                     int32_t* scratch) noexcept {
  generic::rows_x(rows, outs, count, nx, scratch);
}

const char* sweep_isa() noexcept {
#if defined(ADIT_SWEEP_X86)
  return kAvx2 ? "avx2" : "sse2";
#elif defined(__aarch64__)
  return "neon";
#else
  return "generic";
#endif
}

void copy_rows(int32_t* dst, std::size_t dst_stride, const int32_t* src, std::size_t src_stride,
               std::size_t rows, std::size_t width) noexcept {
  for (std::size_t i = 0; i < rows; ++i) {
    int32_t* d = dst + i * dst_stride;
    const int32_t* s = src + i * src_stride;
    std::size_t x = 0;
    for (; x + kSweepLanes <= width; x += kSweepLanes) generic::store(d + x, generic::load(s + x));
    for (; x < width; ++x) d[x] = s[x];
  }
}

}  // namespace adit::esdt_detail
