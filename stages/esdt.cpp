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
// along a row is just past either end of the voxel's run); rows of three runs or more
// (clutter) go through a branch-free vector form of the same, eight rows at once
// (esdt_sweep.h rows_x). Then y and z: up to kBlock adjacent columns, read where they lie in
// h (their voxels are adjacent rows of a row-major block), are swept together, one SIMD lane
// a column, by increasing offset until every voxel's minimum is proven, into a block that is
// then copied back (esdt_sweep.h; cost set by how far the answers are, not by how the sites
// are arranged: issue 15). Columns not proven within kSweepRadius fall back to
// the exact Felzenszwalb-Huttenlocher envelope below, which is cheap exactly there (few, far
// sites). The envelope splits per run: for a voxel in a run [a, b] of one class, the voxels
// at a-1 and b+1 are targets at distance 0 along this axis, so no site beyond them can win.
// Each run gets its own envelope of sites {a-1 (value 0), the run's own voxels, b+1 (value
// 0)}, queried only at the run; each parabola keeps the first integer where it is the
// minimum (one division per site). Voxels with no site yet (+-kInf: the rock above and below
// a tunnel) are skipped 4 at a time. The last pass writes metres into the float output. x
// and y run one z slice at a time, so the y pass finds the slice in cache; a slice of one
// class skips the y pass.
//
// Measured and dropped: strided in-place columns (no copy) were slower; 32-bit rational
// breakpoints made no difference against 64-bit ones; the 5-voxel window shortcut before the
// envelope (succeeded on ~0 % of cluttered columns, issue 15); a sweep reach of 16 voxels
// (more columns fell to the envelope, slower on tunnels and forest than 64); scalar
// branch-free x rows (3 ns a voxel; the compiler also turned their selects into branches).
// On 18 Dec, CPU time per frame at 100^3 in alternating runs: a reach of 32 (shaft 4.4 ->
// 6.2 ms, junction 3.6 -> 5.5, tunnel_x 2.6 -> 3.9) and of 96 (no change: few columns reach
// past 64); proving voxels against the prefix / suffix minima of the magnitudes beyond the
// offset as well as the class floor (10-15 % slower everywhere: those minima are nearly the
// floor a few voxels out, and cost two loads a test); the first group of offsets taken
// without a test (random20 5.1 -> 4.4 ms, but tunnels and shaft 5-20 % slower, blobs1 the
// same). On 25 Dec, paired whole-process runs: the offsets swept over a list of the rows
// still unproven, offset-major (no row's exit a branch to predict: 1.04x the time); a
// software prefetch of the z pass's rows, a slice apart (no change); the envelope on every
// y column (blobs1 5.2 -> 8.2 ms, though its slices hold few sites).
#include "stages/esdt.h"

#include "stages/esdt_sweep.h"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>
#include <new>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace adit {
namespace {

constexpr int32_t kInf = int32_t{1} << 30;  // no site yet; kInf + a small square still fits
// Squared distances up to 3 * kMaxAxis^2 stay below kInf, and g + q^2 (<= 2^30) fits int32
// in the envelope. Larger grids are rejected by create().
constexpr int32_t kMaxAxis = 16384;
constexpr std::size_t kMaxVoxels = std::size_t{1} << 30;
// Columns per block. Wide blocks make the copy-in read whole rows (nx ints, contiguous in
// one page, which the hardware prefetcher follows) instead of one cache line per page.
// A multiple of the sweep's lanes.
constexpr int kBlock = 128;
static_assert(kBlock % (2 * esdt_detail::kSweepLanes) == 0, "blocks are whole lane groups");
static_assert(kInf == esdt_detail::kSweepInf, "one encoding of 'no site'");
// The sweep's reach (voxels): a column whose answer is farther than this somewhere gets the
// exact envelope instead. Such columns have few, far sites (open space, deep rock), which is
// where the envelope is cheap; measured on the frame kinds (bench BM_EsdtKind).
constexpr int32_t kSweepRadius = 64;
// Work units of the split form (prepare/run_chunk): about 1/25 of a 100^3 frame each, so
// two threads finish within one chunk of each other.
constexpr int32_t kSlicesPerChunk = 4;
constexpr int32_t kRowsPerChunk = 4;
constexpr uint32_t kMaxWorkers = 8;

// int32 between two z slices of h: a slice and one vector of 16-bit lanes of slack (what a
// block's pitch can exceed its width by), so that a sweep reading a slice's last row `pitch`
// wide (stages/esdt_sweep.h; the lanes past the row are masked off) stays in memory nobody
// writes, never in the next slice, which another worker may be writing (phase 0) then.
constexpr std::size_t kSliceSlack = 2 * esdt_detail::kSweepLanes;
std::size_t slice_stride(GridShape s) {
  return static_cast<std::size_t>(s.nx) * static_cast<std::size_t>(s.ny) + kSliceSlack;
}

template <class T>
std::unique_ptr<T[]> allocate(std::size_t n) {
  // Value-initialised so the pages are touched now, not on the first frame.
  return std::unique_ptr<T[]>(new (std::nothrow) T[n == 0 ? 1 : n]());
}

// Per worker: the buffers of one thread's line passes.
struct LineScratch {
  // kBlock columns of the longest axis as rows (element (i, x) at i * pitch + x): the pass's
  // output; the sweep's scratch (magnitudes and what it proves them with; it reads its
  // input from h in place).
  std::unique_ptr<int32_t[]> block_out;
  std::unique_ptr<int32_t[]> magnitudes;
  std::unique_ptr<uint8_t[]> needs_envelope;  // kBlock flags from the sweep
  std::unique_ptr<int32_t[]> column;          // one column for the envelope, contiguous
  std::unique_ptr<int32_t[]> rows;            // rows_x's scratch: 2 * nx * kSweepLanes
  // One envelope (the run plus its two boundary sites): site position q, f = site value +
  // q^2 (what the push compares), and the first integer where the site is the minimum.
  std::unique_ptr<int32_t[]> v;
  std::unique_ptr<int32_t[]> f;
  std::unique_ptr<int32_t[]> t;
};

}  // namespace

struct EsdtStage::Scratch {
  std::unique_ptr<int32_t[]> h;          // signed squared distances, z slices slice_stride() apart
  std::unique_ptr<LineScratch[]> lines;  // one per worker
};

namespace {

// Raw pointers into the scratch for one envelope (see Scratch).
struct Envelope {
  int32_t* v;
  int32_t* f;
  int32_t* t;
};

// Row pass along x: distance to the nearest voxel of the other class along the row.
// First index >= i whose class differs from `occupied`, or n. 16 voxels per step: the run
// scan was the x pass's main cost, one compare and branch per voxel.
int32_t run_end(const uint8_t* p, int32_t i, int32_t n, bool occupied) noexcept {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const int flip = occupied ? 0 : 0xFFFF;
  for (; i + 16 <= n; i += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i));
    const int differs = _mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)) ^ flip;  // bit set: free ^ flip
    if (differs != 0) return i + __builtin_ctz(static_cast<unsigned>(differs));
  }
#endif
  while (i < n && (p[i] != 0) == occupied) ++i;
  return i;
}

// Returns true when every voxel of these rows has the same class (then every value is
// +-kInf, which the y pass would leave as it is: solid rock above and below a tunnel).
// vector_rows false: every row by run lengths (EsdtKernel::kReference).
bool pass_x(const uint8_t* occ, int32_t* h, int32_t nx, std::size_t rows, int32_t* row_scratch,
            bool vector_rows) noexcept {
  bool uniform = true;
  // Cluttered rows wait here to go through rows_x kSweepLanes at a time.
  const uint8_t* group_in[esdt_detail::kSweepLanes];
  int32_t* group_out[esdt_detail::kSweepLanes];
  int32_t group = 0;
  const bool first_occupied = occ[0] != 0;
  for (std::size_t r = 0; r < rows; ++r) {
    const uint8_t* p = occ + r * static_cast<std::size_t>(nx);
    int32_t* o = h + r * static_cast<std::size_t>(nx);
    // Rows of three runs or more (clutter) take the branch-free vector pass (rows_x): the run
    // loop below mispredicts once a run, which on i.i.d. clutter was most of the frame's
    // time, and a scalar branch-free row still cost 3 ns a voxel.
    const int32_t end0 = run_end(p, 1, nx, p[0] != 0);
    if (vector_rows && end0 < nx && run_end(p, end0 + 1, nx, p[end0] != 0) < nx) {
      uniform = false;
      group_in[group] = p;
      group_out[group] = o;
      if (++group == esdt_detail::kSweepLanes) {
        esdt_detail::rows_x(group_in, group_out, group, nx, row_scratch);
        group = 0;
      }
      continue;
    }
    int32_t a = 0;
    while (a < nx) {
      const bool occupied = p[a] != 0;
      const int32_t b = run_end(p, a + 1, nx, occupied) - 1;
      const int32_t sign = occupied ? -1 : 1;
      if (a == 0 && b == nx - 1) {
        uniform = uniform && occupied == first_occupied;
        for (int32_t x = a; x <= b; ++x) o[x] = sign * kInf;
      } else if (a == 0) {
        uniform = false;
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
  if (group > 0) esdt_detail::rows_x(group_in, group_out, group, nx, row_scratch);
  return uniform;
}

// Lower envelope of the parabolas of one run on the integers: sites are added left to right,
// queries follow. Entry j is the minimum on the integers [t[j], t[j+1]); an entry that would
// own no integer is dropped at once, and the integer starts need one division per push.
// Entry 0 starts before the column (kBeforeColumn); the entry above the top is a sentinel at
// +infinity, so the query walk needs no bounds check.
class RunEnvelope {
 public:
  RunEnvelope(const Envelope& e, int32_t n) noexcept : e_(e), last_(n - 1) {}
  void clear() noexcept { k_ = -1; }
  bool empty() const noexcept { return k_ < 0; }

  // Adds the parabola (x - q)^2 + gq, q greater than every site added so far.
  void push(int32_t q, int32_t gq) noexcept {
    int32_t* const v = e_.v;
    int32_t* const f = e_.f;
    int32_t* const t = e_.t;
    // Every f = g + q^2 is in [0, 2^30], so differences fit int32 (see kMaxAxis).
    const int32_t fq = gq + q * q;
    int32_t k = k_;
    int32_t num = 0;
    int32_t den = 1;
    while (k >= 0) {
      num = fq - f[k];
      den = 2 * (q - v[k]);
      // The new parabola is lower for x > num/den, so from the integer ceil(num/den) on;
      // the top entry is hidden when that is <= its own start t[k], i.e. num <= t[k] * den.
      // Starts are >= kBeforeColumn (-1) and < 2^14, den <= 2^15: the product fits int32.
      if (num > t[k] * den) break;
      --k;
    }
    int32_t start = kBeforeColumn;
    if (k >= 0) {
      const int32_t quotient = num / den;  // rounds toward zero; den > 0
      start = quotient + (num - quotient * den > 0 ? 1 : 0);
      if (start > last_) return;  // the minimum nowhere in the column
    }
    ++k;
    v[k] = q;
    f[k] = fq;
    t[k] = start;
    t[k + 1] = kPlusInfinity;
    k_ = k;
  }

  // Writes sign * (squared distance) for u in [a, b] into c.
  template <class C>
  void query(C c, int32_t a, int32_t b, int32_t sign) const noexcept {
    const int32_t* const v = e_.v;
    const int32_t* const f = e_.f;
    const int32_t* const t = e_.t;
    int32_t j = 0;
    while (t[j + 1] <= a) ++j;
    // Entry by entry over the integers each one owns: inside one, sign * (g + d^2) changes
    // by sign * (2d + 1) a step, so a voxel costs two adds and a store instead of the entry
    // test and two multiplies. One step more than stored may be computed; it stays below
    // 2^31 in magnitude (see kMaxAxis).
    for (int32_t u = a;; ++j) {
      const int32_t end = std::min(b, t[j + 1] - 1);
      const int32_t d = u - v[j];
      int32_t value = sign * (f[j] + u * (u - 2 * v[j]));  // g + d^2 = f + u^2 - 2 u v
      int32_t step = sign * (2 * d + 1);
      const int32_t step_step = 2 * sign;
      for (; u <= end; ++u) {
        c[u] = value;
        value += step;
        step += step_step;
      }
      if (u > b) break;
    }
  }

 private:
  // Entry 0's start. Any start below the column's first integer (0) gives the same
  // minima there; -1 keeps every start * den within int32 (a start past an entry's start is
  // larger, so all are >= -1). An entry 0 that a new parabola hides from -1 on owns no
  // integer of the column and is dropped like any other.
  static constexpr int32_t kBeforeColumn = -1;
  static constexpr int32_t kPlusInfinity = std::numeric_limits<int32_t>::max();
  Envelope e_;
  int32_t last_;
  int32_t k_ = -1;
};

// First index >= i whose value differs from v, or n. Voxels with no site of the other class
// along the axes done so far (+-kInf) come in long runs: the rock above and below a tunnel.
inline int32_t same_until(const int32_t* c, int32_t i, int32_t n, int32_t v) noexcept {
#if defined(__SSE2__)
  const __m128i vv = _mm_set1_epi32(v);
  for (; i + 4 <= n; i += 4) {
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + i));
    const int same = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(x, vv)));
    if (same != 0xF) return i + __builtin_ctz(static_cast<unsigned>(~same));
  }
#elif defined(__aarch64__)
  const uint32x4_t vv = vdupq_n_u32(static_cast<uint32_t>(v));
  for (; i + 4 <= n; i += 4) {
    const uint32x4_t eq = vceqq_u32(vld1q_u32(reinterpret_cast<const uint32_t*>(c + i)), vv);
    if (vminvq_u32(eq) == 0) break;  // a lane differs: the loop below finds which
  }
#endif
  while (i < n && c[i] == v) ++i;
  return i;
}

// One column of length n, in place. Each run of one class is solved by its own envelope,
// built while the run is scanned: a run's voxels are sites with their own squared distance
// (if finite), and the voxels just outside it are sites at 0.
template <class C>
void column_pass(C c, int32_t n, const Envelope& e) noexcept {
  RunEnvelope env(e, n);
  env.clear();
  int32_t a = 0;
  bool occupied = c[0] < 0;
  for (int32_t q = 0; q < n; ++q) {
    const int32_t cq = c[q];
    if ((cq < 0) != occupied) {
      env.push(q, 0);
      env.query(c, a, q - 1, occupied ? -1 : 1);
      env.clear();
      env.push(q - 1, 0);
      a = q;
      occupied = !occupied;
    }
    const int32_t m = cq < 0 ? -cq : cq;
    if (m != kInf) {
      env.push(q, m);
    } else {
      q = same_until(c, q + 1, n, cq) - 1;  // a run of +-kInf adds no site
    }
  }
  const int32_t sign = occupied ? -1 : 1;
  if (env.empty()) {
    for (int32_t u = a; u < n; ++u) c[u] = sign * kInf;
  } else {
    env.query(c, a, n - 1, sign);
  }
}

// Signed squared distances (voxels^2) to signed metres; kInf to infinity.
void to_metres(const int32_t* h, float* out, std::size_t n, float resolution_m) noexcept {
  std::size_t i = 0;
#if defined(__SSE2__)
  // Vectorised by hand: the compiler keeps scalar sqrt calls while math-errno is on.
  const __m128i inf_bits = _mm_set1_epi32(kInf);
  const __m128i sign_bit = _mm_set1_epi32(std::numeric_limits<int32_t>::min());
  const __m128 res = _mm_set1_ps(resolution_m);
  const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
  for (; i + 4 <= n; i += 4) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h + i));
    const __m128i neg = _mm_srai_epi32(v, 31);
    const __m128i m = _mm_sub_epi32(_mm_xor_si128(v, neg), neg);
    __m128 d = _mm_mul_ps(_mm_sqrt_ps(_mm_cvtepi32_ps(m)), res);
    const __m128 is_inf = _mm_castsi128_ps(_mm_cmpeq_epi32(m, inf_bits));
    d = _mm_or_ps(_mm_andnot_ps(is_inf, d), _mm_and_ps(is_inf, inf));
    d = _mm_or_ps(d, _mm_castsi128_ps(_mm_and_si128(v, sign_bit)));
    _mm_storeu_ps(out + i, d);
  }
#endif
  for (; i < n; ++i) {
    const int32_t v = h[i];
    const int32_t m = v < 0 ? -v : v;
    const float d = m == kInf ? std::numeric_limits<float>::infinity()
                              : std::sqrt(static_cast<float>(m)) * resolution_m;
    out[i] = v < 0 ? -d : d;
  }
}

// Folds one axis into every column along it. Columns are indexed by x (adjacent in memory)
// and an outer index; element i of a column is at base + i * len_stride in h (and at
// base + i * out_len_stride in `out`). Up to kBlock adjacent columns are swept together
// from h (stages/esdt_sweep.h) into a row-major block, the few columns the sweep could not
// prove get the exact envelope, and the block goes back to h. With `out` set this is the
// last pass and writes metres there instead of h. sweep false: the envelope on every column
// (EsdtKernel::kReference).
void pass_axis(int32_t* h, int32_t nx, int32_t n_outer, std::size_t outer_stride, int32_t len,
               std::size_t len_stride, LineScratch& l, const Envelope& s, float* out,
               std::size_t out_len_stride, float resolution_m, bool narrow,
               bool sweep) noexcept {
  const int32_t lanes = narrow ? 2 * esdt_detail::kSweepLanes : esdt_detail::kSweepLanes;
  const std::size_t ulen = static_cast<std::size_t>(len);
  int32_t* const res = l.block_out.get();
  int32_t* const col = l.column.get();
  for (int32_t o = 0; o < n_outer; ++o) {
    const std::size_t base = static_cast<std::size_t>(o) * outer_stride;
    for (int32_t x0 = 0; x0 < nx; x0 += kBlock) {
      const int32_t w = std::min(kBlock, nx - x0);
      const int32_t pitch = (w + lanes - 1) / lanes * lanes;
      const std::size_t uw = static_cast<std::size_t>(w);
      const std::size_t up = static_cast<std::size_t>(pitch);
      const std::size_t bx = base + static_cast<std::size_t>(x0);
      // The sweep reads the grid's rows where they are (lanes past w masked off; every
      // slice of h has kSliceSlack int32 after it); only its results go through the block.
      const int32_t* const in = h + bx;
      if (!sweep) {
        std::memset(l.needs_envelope.get(), 1, uw);
      } else if (narrow) {
        esdt_detail::sweep_columns_narrow(in, len_stride, w, res, l.magnitudes.get(), len, pitch,
                                          kSweepRadius, l.needs_envelope.get());
      } else {
        esdt_detail::sweep_columns(in, len_stride, w, res, l.magnitudes.get(), len, pitch,
                                   kSweepRadius, l.needs_envelope.get());
      }
      for (std::size_t x = 0; x < uw; ++x) {
        if (l.needs_envelope[x] == 0) continue;
        for (std::size_t i = 0; i < ulen; ++i) col[i] = in[i * len_stride + x];
        column_pass(col, len, s);
        for (std::size_t i = 0; i < ulen; ++i) res[i * up + x] = col[i];
      }
      if (out != nullptr) {
        for (std::size_t i = 0; i < ulen; ++i) {
          to_metres(res + i * up, out + bx + i * out_len_stride, uw, resolution_m);
        }
      } else {
        esdt_detail::copy_rows(h + bx, len_stride, res, up, ulen, uw);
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
  if (config.kernel != EsdtKernel::kVector && config.kernel != EsdtKernel::kReference) {
    return make_error("esdt: kernel = " + std::to_string(static_cast<int>(config.kernel)) +
                      " is not an EsdtKernel");
  }
  if (config.workers < 1 || config.workers > kMaxWorkers) {
    return make_error("esdt: workers = " + std::to_string(config.workers) + ": must be in 1.." +
                      std::to_string(kMaxWorkers));
  }
  auto scratch = std::make_unique<Scratch>();
  const std::size_t axis = static_cast<std::size_t>(m.longest_axis());
  scratch->h = allocate<int32_t>(static_cast<std::size_t>(m.nz) * slice_stride(m));
  scratch->lines = std::make_unique<LineScratch[]>(config.workers);
  bool ok = scratch->h != nullptr;
  const std::size_t lanes = static_cast<std::size_t>(kBlock);
  const std::size_t block = axis * lanes;
  for (uint32_t w = 0; w < config.workers; ++w) {
    LineScratch& l = scratch->lines[w];
    l.block_out = allocate<int32_t>(block);
    l.magnitudes = allocate<int32_t>(
        esdt_detail::sweep_scratch_int32(static_cast<int32_t>(axis), kBlock));
    l.needs_envelope = allocate<uint8_t>(lanes);
    l.column = allocate<int32_t>(axis);
    l.rows = allocate<int32_t>(2 * static_cast<std::size_t>(m.nx) *
                               static_cast<std::size_t>(esdt_detail::kSweepLanes));
    l.v = allocate<int32_t>(axis + 3);
    l.f = allocate<int32_t>(axis + 3);
    l.t = allocate<int32_t>(axis + 3);
    ok = ok && l.block_out && l.magnitudes && l.needs_envelope && l.column && l.rows && l.v &&
         l.f && l.t;
  }
  if (!ok) {
    return make_error("esdt: cannot allocate scratch for max_shape " + shape_text);
  }
  return EsdtStage(config, std::move(scratch));
}

EsdtStatus EsdtStage::prepare(GridView<const uint8_t> occupied, double resolution_m,
                              GridView<float> esdf_m) noexcept {
  frame_ = Frame{};
  const GridShape sh = occupied.shape;
  if (sh != esdf_m.shape) return EsdtStatus::kShapeMismatch;
  if (sh.empty() || !sh.fits_in(config_.max_shape)) return EsdtStatus::kShapeTooLarge;
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) return EsdtStatus::kBadResolution;
  frame_.occupied = occupied;
  frame_.esdf_m = esdf_m;
  frame_.resolution_m = static_cast<float>(resolution_m);
  // 16-bit sweep lanes when every squared distance of the frame fits them (up to 115^3).
  const int64_t span2 = int64_t{sh.nx - 1} * (sh.nx - 1) + int64_t{sh.ny - 1} * (sh.ny - 1) +
                        int64_t{sh.nz - 1} * (sh.nz - 1);
  frame_.narrow = span2 < esdt_detail::kSweepNarrowLimit && sh.ny < 200 && sh.nz < 200;
  frame_.chunks[0] = (sh.nz + kSlicesPerChunk - 1) / kSlicesPerChunk;
  frame_.chunks[1] = sh.nz > 1 ? (sh.ny + kRowsPerChunk - 1) / kRowsPerChunk : 0;
  return EsdtStatus::kOk;
}

int EsdtStage::chunks(int phase) const noexcept {
  return phase >= 0 && phase < kPhases ? frame_.chunks[phase] : 0;
}

void EsdtStage::run_chunk(int phase, int chunk, uint32_t worker) noexcept {
  if (chunk < 0 || chunk >= chunks(phase) || worker >= config_.workers) return;
  const GridShape sh = frame_.occupied.shape;
  const float res = frame_.resolution_m;
  LineScratch& l = scratch_->lines[worker];
  int32_t* const h = scratch_->h.get();
  const std::size_t nx = static_cast<std::size_t>(sh.nx);
  const std::size_t slice = nx * static_cast<std::size_t>(sh.ny);
  const std::size_t h_slice = slice_stride(sh);
  const Envelope env{l.v.get(), l.f.get(), l.t.get()};
  const bool do_y = sh.ny > 1;
  const bool do_z = sh.nz > 1;
  const bool vector = config_.kernel == EsdtKernel::kVector;
  if (phase == 0) {
    // x then y one slice at a time, so the y pass finds the slice still in cache.
    const int32_t z0 = chunk * kSlicesPerChunk;
    const int32_t z1 = std::min(sh.nz, z0 + kSlicesPerChunk);
    for (std::size_t z = static_cast<std::size_t>(z0); z < static_cast<std::size_t>(z1); ++z) {
      int32_t* const hz = h + z * h_slice;
      float* const out = do_z ? nullptr : frame_.esdf_m.data + z * slice;
      const bool uniform =
          pass_x(frame_.occupied.data + z * slice, hz, sh.nx, static_cast<std::size_t>(sh.ny),
                 l.rows.get(), vector);
      if (do_y && !uniform) {
        pass_axis(hz, sh.nx, 1, slice, sh.ny, nx, l, env, out, nx, res, frame_.narrow, vector);
      } else if (out != nullptr) {
        to_metres(hz, out, slice, res);
      }
    }
  } else {
    // z pass over the y rows of this chunk: columns along z, kBlock x at a time.
    const int32_t y0 = chunk * kRowsPerChunk;
    const int32_t y1 = std::min(sh.ny, y0 + kRowsPerChunk);
    const std::size_t offset = static_cast<std::size_t>(y0) * nx;
    pass_axis(h + offset, sh.nx, y1 - y0, nx, sh.nz, h_slice, l, env, frame_.esdf_m.data + offset,
              slice, res, frame_.narrow, vector);
  }
}

EsdtStatus EsdtStage::step(GridView<const uint8_t> occupied, double resolution_m,
                           GridView<float> esdf_m) noexcept {
  const EsdtStatus status = prepare(occupied, resolution_m, esdf_m);
  if (status != EsdtStatus::kOk) return status;
  for (int phase = 0; phase < kPhases; ++phase) {
    for (int c = 0; c < chunks(phase); ++c) run_chunk(phase, c, 0);
  }
  return EsdtStatus::kOk;
}

}  // namespace adit
