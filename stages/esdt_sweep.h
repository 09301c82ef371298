#pragma once
// The column passes' content-independent kernel (esdt.cpp's y and z passes; issue 15):
// many adjacent columns at once, one SIMD lane a column, in a row-major block.
//
// Input: `len` rows `in_stride` int32 apart, element (i, lane) at in[i * in_stride + lane] is
// voxel i of column `lane`, in esdt.cpp's signed encoding (sign = class, magnitude = squared
// distance to the other class over the axes done so far, or kSweepInf). `pitch` (a multiple of
// kSweepLanes) int32 are read from every row, so the caller's buffer must hold them; lanes at
// or past `width` (<= pitch) are taken as +1 whatever is there, proven at once (so the sweep
// can read the grid's own rows, no copy). Output: `len` rows of `pitch` int32, the columns
// with this axis folded in, exactly as the lower envelope computes it, for every lane < width
// whose `needs_envelope[lane]` is 0 on return; lanes set to 1 could not be proven within
// max_radius voxels and must be solved by the caller (the exact envelope).
// Thread-safety: pure; `out` and `mag` (sweep_scratch_int32(len, pitch) int32 of scratch)
// are the caller's. No allocation. Runs an AVX2 build on x86-64 CPUs that have it (sweep_isa()).
#include <cstddef>
#include <cstdint>

namespace adit::esdt_detail {

constexpr int32_t kSweepLanes = 8;
constexpr int32_t kSweepInf = int32_t{1} << 30;

// int32 of scratch (`mag`) a sweep of `len` rows `pitch` lanes wide needs, either width.
constexpr std::size_t sweep_scratch_int32(int32_t len, int32_t pitch) {
  return static_cast<std::size_t>(len) * static_cast<std::size_t>(pitch + kSweepLanes + 1);
}

void sweep_columns(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out,
                   int32_t* mag, int32_t len, int32_t pitch, int32_t max_radius,
                   uint8_t* needs_envelope) noexcept;

// The first (x) pass of esdt.cpp on count <= kSweepLanes rows of nx voxels at once, one lane
// a row, branch-free: outs[l][x] = sign * (distance along the row to the nearest voxel of
// the other class)^2, kSweepInf when the row has none (sign: - occupied, rows[l][x] != 0).
// scratch: 2 * nx * kSweepLanes int32 of the caller's. Rows need not be adjacent.
void rows_x(const uint8_t* const* rows, int32_t* const* outs, int32_t count, int32_t nx,
            int32_t* scratch) noexcept;
// rows_x on the baseline build whatever the CPU (for the tests: both builds agree).
void rows_x_baseline(const uint8_t* const* rows, int32_t* const* outs, int32_t count, int32_t nx,
                     int32_t* scratch) noexcept;

// The same on 16-bit lanes (twice the columns a vector), exact when every finite squared
// distance the pass can produce is below kSweepNarrowLimit, i.e. the grid's
// (nx-1)^2 + (ny-1)^2 + (nz-1)^2 < kSweepNarrowLimit (up to 115^3), and len < 200. pitch a
// multiple of 2 * kSweepLanes; max_radius is capped at 64. Same contract otherwise.
constexpr int32_t kSweepNarrowLimit = 40000;
void sweep_columns_narrow(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out,
                          int32_t* mag, int32_t len, int32_t pitch, int32_t max_radius,
                          uint8_t* needs_envelope) noexcept;
void sweep_columns_narrow_baseline(const int32_t* in, std::size_t in_stride, int32_t width,
                                   int32_t* out, int32_t* mag, int32_t len, int32_t pitch,
                                   int32_t max_radius, uint8_t* needs_envelope) noexcept;

// sweep_columns on the baseline build whatever the CPU (for the tests: both builds agree).
void sweep_columns_baseline(const int32_t* in, std::size_t in_stride, int32_t width, int32_t* out,
                            int32_t* mag, int32_t len, int32_t pitch, int32_t max_radius,
                            uint8_t* needs_envelope) noexcept;

// Which build sweep_columns and rows_x run on this CPU: "avx2", "sse2", "neon" or "generic".
const char* sweep_isa() noexcept;

// dst row i = src row i, `width` int32 each (rows `*_stride` int32 apart). Vector moves: the
// block copies are short rows, where an inlined `rep movs` memcpy was a quarter of the pass.
void copy_rows(int32_t* dst, std::size_t dst_stride, const int32_t* src, std::size_t src_stride,
               std::size_t rows, std::size_t width) noexcept;

}  // namespace adit::esdt_detail
