// Exact signed EDT: one signed int32 grid carries both transforms at once.
//
// Encoding of the work grid h (why: halves memory traffic and scratch): the sign is the
// voxel's class (+ free, - occupied) and the magnitude is the squared distance, in voxel
// units, to the nearest voxel of the other class found so far (over the axes already
// processed), or kInf when there is none yet. This works because each of the two unsigned
// transforms is 0 on its own target set: the "to occupied" transform is needed only at
// free voxels and the "to free" one only at occupied voxels, and every voxel is at least
// one voxel away from the other class, so no magnitude is ever 0.
//
// Passes: x by run lengths (exact for binary input: the nearest voxel of the other class
// along a row is just past either end of the voxel's run), then y and z by the
// Felzenszwalb-Huttenlocher lower envelope of parabolas on integer squared distances.
// The envelope splits per run: for a voxel in a run [a, b] of one class, the voxels at
// a-1 and b+1 are targets at distance 0 along this axis, so no site beyond them can win
// (its parabola is at least the boundary's there). Each run thus gets its own envelope of
// sites {a-1 (value 0), the run's own voxels, b+1 (value 0)}, queried only at the run.
// Breakpoints between parabolas are kept as exact rationals (num/den), so no division.
//
// Columns along y and z are strided; they are copied a block of kBlock adjacent columns
// at a time into contiguous scratch (reads and writes then go a cache line at a time),
// processed, and written back; the last pass writes metres into the float output directly.
#include "stages/esdt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <string>

namespace adit {
namespace {

constexpr int32_t kInf = std::numeric_limits<int32_t>::max();
// Squared distances up to 3 * kMaxAxis^2 stay far below kInf, and breakpoint products fit
// int64. Larger grids are rejected by create().
constexpr int32_t kMaxAxis = 16384;
constexpr std::size_t kMaxVoxels = std::size_t{1} << 30;
constexpr int kBlock = 16;  // columns per block: one 64-byte cache line of int32

template <class T>
std::unique_ptr<T[]> allocate(std::size_t n) {
  // Value-initialised so the pages are touched now, not on the first frame.
  return std::unique_ptr<T[]>(new (std::nothrow) T[n == 0 ? 1 : n]());
}

}  // namespace

struct EsdtStage::Scratch {
  std::unique_ptr<int32_t[]> h;        // signed squared distances, max_shape voxels
  std::unique_ptr<int32_t[]> columns;  // kBlock columns of the longest axis, contiguous
  // One envelope (the run plus its two boundary sites): site position, site value, and the
  // breakpoint where the site starts to be the minimum, as the rational za / zb (zb > 0).
  std::unique_ptr<int32_t[]> v;
  std::unique_ptr<int32_t[]> g;
  std::unique_ptr<int64_t[]> za;
  std::unique_ptr<int32_t[]> zb;
};

namespace {

// Raw pointers into the scratch for one envelope (see Scratch).
struct Envelope {
  int32_t* v;
  int32_t* g;
  int64_t* za;
  int32_t* zb;
};

// Row pass along x: distance to the nearest voxel of the other class along the row.
void pass_x(const uint8_t* occ, int32_t* h, int32_t nx, std::size_t rows) noexcept {
  for (std::size_t r = 0; r < rows; ++r) {
    const uint8_t* p = occ + r * static_cast<std::size_t>(nx);
    int32_t* o = h + r * static_cast<std::size_t>(nx);
    int32_t a = 0;
    while (a < nx) {
      const bool occupied = p[a] != 0;
      int32_t b = a;
      while (b + 1 < nx && (p[b + 1] != 0) == occupied) ++b;
      const int32_t sign = occupied ? -1 : 1;
      if (a == 0 && b == nx - 1) {
        for (int32_t x = a; x <= b; ++x) o[x] = sign * kInf;
      } else if (a == 0) {
        for (int32_t x = a; x <= b; ++x) o[x] = sign * (b + 1 - x) * (b + 1 - x);
      } else if (b == nx - 1) {
        for (int32_t x = a; x <= b; ++x) o[x] = sign * (x - a + 1) * (x - a + 1);
      } else {
        for (int32_t x = a; x <= b; ++x) {
          const int32_t d = std::min(x - a + 1, b + 1 - x);
          o[x] = sign * d * d;
        }
      }
      a = b + 1;
    }
  }
}

// One column of length n, in place. Each run of one class is solved by its own envelope.
void column_pass(int32_t* c, int32_t n, const Envelope& e) noexcept {
  int32_t* const v = e.v;
  int32_t* const g = e.g;
  int64_t* const za = e.za;
  int32_t* const zb = e.zb;
  int32_t a = 0;
  while (a < n) {
    const bool occupied = c[a] < 0;
    int32_t b = a;
    while (b + 1 < n && (c[b + 1] < 0) == occupied) ++b;

    // Adds the site (q, gq) to the envelope, popping parabolas it hides; a site that is
    // nowhere the minimum over the query range [.., b] is not added.
    int32_t k = -1;  // index of the top entry
    auto push = [&](int32_t q, int32_t gq) {
      const int64_t fq = int64_t{gq} + int64_t{q} * q;
      int64_t num = 0;
      int32_t den = 1;
      while (k >= 0) {
        num = fq - (int64_t{g[k]} + int64_t{v[k]} * v[k]);
        den = 2 * (q - v[k]);
        // The new parabola is below the top one for x > num/den; the top one is the
        // minimum only from za/zb on. Pop it when it would never be the minimum.
        if (k > 0 && num * zb[k] <= za[k] * den) {
          --k;
        } else {
          break;
        }
      }
      if (k >= 0 && num > int64_t{b} * den) return;  // starts beyond the last query
      ++k;
      v[k] = q;
      g[k] = gq;
      za[k] = k == 0 ? std::numeric_limits<int32_t>::min() : num;
      zb[k] = k == 0 ? 1 : den;
    };

    if (a > 0) push(a - 1, 0);
    for (int32_t q = a; q <= b; ++q) {
      const int32_t m = c[q] < 0 ? -c[q] : c[q];
      if (m != kInf) push(q, m);
    }
    if (b + 1 < n) push(b + 1, 0);

    const int32_t sign = occupied ? -1 : 1;
    if (k < 0) {
      for (int32_t u = a; u <= b; ++u) c[u] = sign * kInf;
    } else {
      const int32_t top = k;
      int32_t j = 0;
      for (int32_t u = a; u <= b; ++u) {
        while (j < top && za[j + 1] <= int64_t{u} * zb[j + 1]) ++j;
        const int32_t d = u - v[j];
        c[u] = sign * (g[j] + d * d);
      }
    }
    a = b + 1;
  }
}

inline float to_metres(int32_t h, float resolution_m) noexcept {
  const float inf = std::numeric_limits<float>::infinity();
  if (h == kInf) return inf;
  if (h == -kInf) return -inf;
  const float d = std::sqrt(static_cast<float>(h < 0 ? -h : h)) * resolution_m;
  return h < 0 ? -d : d;
}

// Runs column_pass on every column along one axis. Columns are indexed by x (adjacent in
// memory) and an outer index; element i of a column is at base + i * len_stride.
// With `out` set this is the last pass and writes metres there instead of back into h.
void pass_axis(int32_t* h, int32_t nx, int32_t n_outer, std::size_t outer_stride, int32_t len,
               std::size_t len_stride, int32_t* cols, const Envelope& s, float* out,
               float resolution_m) noexcept {
  const std::size_t ulen = static_cast<std::size_t>(len);
  for (int32_t o = 0; o < n_outer; ++o) {
    const std::size_t base = static_cast<std::size_t>(o) * outer_stride;
    for (int32_t x0 = 0; x0 < nx; x0 += kBlock) {
      const int32_t w = std::min(kBlock, nx - x0);
      const std::size_t bx = base + static_cast<std::size_t>(x0);
      for (std::size_t i = 0; i < ulen; ++i) {
        const int32_t* src = h + bx + i * len_stride;
        for (int32_t cx = 0; cx < w; ++cx) cols[static_cast<std::size_t>(cx) * ulen + i] = src[cx];
      }
      for (int32_t cx = 0; cx < w; ++cx) column_pass(cols + static_cast<std::size_t>(cx) * ulen, len, s);
      if (out != nullptr) {
        for (std::size_t i = 0; i < ulen; ++i) {
          float* dst = out + bx + i * len_stride;
          for (int32_t cx = 0; cx < w; ++cx) {
            dst[cx] = to_metres(cols[static_cast<std::size_t>(cx) * ulen + i], resolution_m);
          }
        }
      } else {
        for (std::size_t i = 0; i < ulen; ++i) {
          int32_t* dst = h + bx + i * len_stride;
          for (int32_t cx = 0; cx < w; ++cx) dst[cx] = cols[static_cast<std::size_t>(cx) * ulen + i];
        }
      }
    }
  }
}

}  // namespace

EsdtStage::EsdtStage(const EsdtConfig& config, std::unique_ptr<Scratch> scratch)
    : config_(config), scratch_(std::move(scratch)) {}
EsdtStage::EsdtStage(EsdtStage&&) noexcept = default;
EsdtStage& EsdtStage::operator=(EsdtStage&&) noexcept = default;
EsdtStage::~EsdtStage() = default;

Expected<EsdtStage> EsdtStage::create(const EsdtConfig& config) {
  const GridShape m = config.max_shape;
  const std::string shape_text = "(nx " + std::to_string(m.nx) + ", ny " + std::to_string(m.ny) +
                                 ", nz " + std::to_string(m.nz) + ")";
  if (m.empty()) {
    return make_error("esdt: max_shape " + shape_text + " has an axis < 1");
  }
  if (m.longest_axis() > kMaxAxis || m.voxels() > kMaxVoxels) {
    return make_error("esdt: max_shape " + shape_text + " is too large (at most " +
                      std::to_string(kMaxAxis) + " voxels per axis and " +
                      std::to_string(kMaxVoxels) + " voxels in all)");
  }
  auto scratch = std::make_unique<Scratch>();
  const std::size_t axis = static_cast<std::size_t>(m.longest_axis());
  scratch->h = allocate<int32_t>(m.voxels());
  scratch->columns = allocate<int32_t>(axis * kBlock);
  scratch->v = allocate<int32_t>(axis + 2);
  scratch->g = allocate<int32_t>(axis + 2);
  scratch->za = allocate<int64_t>(axis + 2);
  scratch->zb = allocate<int32_t>(axis + 2);
  if (!scratch->h || !scratch->columns || !scratch->v || !scratch->g || !scratch->za ||
      !scratch->zb) {
    return make_error("esdt: cannot allocate scratch for max_shape " + shape_text);
  }
  return EsdtStage(config, std::move(scratch));
}

EsdtStatus EsdtStage::step(GridView<const uint8_t> occupied, double resolution_m,
                           GridView<float> esdf_m) noexcept {
  const GridShape sh = occupied.shape;
  if (sh != esdf_m.shape) return EsdtStatus::kShapeMismatch;
  if (sh.empty() || !sh.fits_in(config_.max_shape)) return EsdtStatus::kShapeTooLarge;
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) return EsdtStatus::kBadResolution;
  const float res = static_cast<float>(resolution_m);
  Scratch& s = *scratch_;
  int32_t* const h = s.h.get();
  const std::size_t nx = static_cast<std::size_t>(sh.nx);
  const std::size_t slice = nx * static_cast<std::size_t>(sh.ny);

  const Envelope env{s.v.get(), s.g.get(), s.za.get(), s.zb.get()};
  int32_t* const cols = s.columns.get();
  pass_x(occupied.data, h, sh.nx, static_cast<std::size_t>(sh.ny) * static_cast<std::size_t>(sh.nz));
  const bool do_y = sh.ny > 1;
  const bool do_z = sh.nz > 1;
  if (do_y) {
    pass_axis(h, sh.nx, sh.nz, slice, sh.ny, nx, cols, env, do_z ? nullptr : esdf_m.data, res);
  }
  if (do_z) {
    pass_axis(h, sh.nx, sh.ny, nx, sh.nz, slice, cols, env, esdf_m.data, res);
  }
  if (!do_y && !do_z) {
    for (std::size_t i = 0; i < sh.voxels(); ++i) esdf_m.data[i] = to_metres(h[i], res);
  }
  return EsdtStatus::kOk;
}

}  // namespace adit
