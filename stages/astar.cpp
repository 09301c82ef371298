// A* on the ESDF grid. See stages/astar.h for the contract; this file explains the layout.
//
// Per voxel, indexed by the linear voxel index of the current shape, one 16-byte Node (kept
// together because a neighbour test reads all of it: one cache miss, not three):
//   g        double   cost from the start (voxel units + f_dist)                      8 B
//   meta     uint32   generation stamp (27 bits) << 5 | parent dir (5)                  4 B
//   heap_pos uint32   position in the open heap while open                            4 B
// and, only when epsilon > 0, a separate depth array (uint32, steps from the start).
// Beside it a uint32 closed stamp per voxel (== the query's stamp: expanded), kept apart so
// that the closed flags of 3 neighbours in a row are one 4-wide compare: the closed
// neighbours leave the move mask before the move loop, which therefore never tests closed.
// A voxel whose meta stamp differs from the current query's is unvisited, and one whose
// closed stamp differs is not closed, so nothing is reset between queries: plan() touches
// only the voxels it reaches.
//
// The open list is a 4-ary min-heap of 16-byte entries {key, node} with decrease-key
// through heap_pos (measured against lazy deletion, i.e. pushing a duplicate for a cheaper
// path and skipping stale entries when popped: on 8-connected Moving AI maps a third of the
// pushes are such improvements, and the extra pops cost more than heap_pos writes). The
// heap starts so that the 4 children of a slot share one cache line, and the smallest of
// them is chosen by selects, not branches. A pop descends bottom-up (the hole goes to a leaf,
// then the last entry sifts up), which saves the unpredictable stop test of each level.
// One entry is held out of the heap: a child whose key is no larger than the heap's top is
// the next voxel expanded anyway, so it waits in a single slot, never entering the heap (on
// open maps most expansions go straight on like this; in mazes few do).
//
// Heap key, one uint64 compared in one instruction: f quantised to a per-query power of two
// (the quantum is 2^-48 of a bound on every f of the query, e.g. 2^-29 voxel units on a
// 512 x 512 map with weight 0; any f of the query fits, none saturates) in the high 48 bits,
// ties broken by the smaller h (the larger g) in the low 16 bits (h quantised to 2^-16 of the
// largest h of the grid). Without the quantisation, f values that are equal in exact
// arithmetic differ by rounding noise (~1e-13) and the tie-break would be random, which on
// open 3D maps expands most of the octile "diamond" between start and goal. With weight 0
// distinct path lengths a + b sqrt2 (+ c sqrt3) differ by far more than one quantum, so the
// path returned with epsilon 0 and weight 0 is exactly shortest; with weight > 0 the
// quantisation can cost at most a few quanta of path cost.
//
// Traversability: per expansion the 8 (26) neighbours' ESDF values are compared once into a
// bit mask (branch-free, one 4-wide compare per row of 3), the legal moves are the
// directions whose whole box is in the mask (a 256-entry table in 2D), the parent's
// direction and, inside the grid, every closed neighbour are masked off without a branch
// each, and the loop runs over the set bits only. The rows of the neighbours' nodes are
// prefetched as soon as a voxel is popped: on a 512 x 512 map their first read was the
// costliest line of the search.
//
// f_dist(d) = obstacle_weight * max(0, (clearance_ref - d) / clearance_ref)^2, d the ESDF
// (metres) of the voxel entered: 0 at or beyond the reference clearance, rising smoothly to
// obstacle_weight at the obstacle surface. It is >= 0, so the octile heuristic stays
// admissible and consistent; nodes are therefore never reopened (with epsilon > 0 the result
// is a bounded-suboptimal path, the usual weighted-A* practice).
#include "stages/astar.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace adit {
namespace {

constexpr uint32_t kDirBits = 5;
constexpr uint32_t kDirMask = (1u << kDirBits) - 1;
constexpr uint32_t kNoParent = kDirMask;
constexpr uint32_t kStampShift = kDirBits;
constexpr uint32_t kSeenMask = ~kDirMask;  // meta & this == stamp_hi: seen by this query
constexpr uint32_t kMaxStamp = (1u << (32 - kStampShift)) - 1;
constexpr std::size_t kMaxVoxels = 0xFFFFFFFEu;  // uint32 indices, with room for n + offset
constexpr uint32_t kPrefetchMinVoxels = 16384;   // 256 KB of nodes: see search()
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;
constexpr double kStepLength[4] = {0.0, 1.0, kSqrt2, kSqrt3};
constexpr int kTieBits = 16;
constexpr double kTieMax = 65535.0;            // 2^16 - 1
constexpr int kKeyFBits = 64 - kTieBits;       // 48
constexpr double kKeyFMax = 281474976710655.0;  // 2^48 - 1

struct Node {
  double g;
  uint32_t meta;
  uint32_t heap_pos;  // position in the open heap while open
};

struct HeapEntry {
  uint64_t key;
  uint32_t node;
  uint32_t unused;  // pads the entry to 16 bytes: 4 entries to a cache line
};

struct PlaneEntry {  // the plane heuristic's Dijkstra heap (binary, decrease-key)
  double key;
  uint32_t cell;
  uint32_t unused;
};
constexpr uint32_t kPlaneNotOpen = 0xFFFFFFFFu;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Dir {
  int dx = 0, dy = 0, dz = 0;
  uint32_t kind = 0;      // coordinates changed: 1, 2 or 3 (index into kStepLength)
  uint32_t box = 0;       // direction bits of every voxel of the box spanned (the moved-to
                          // voxel included, the centre not): all must be traversable
};

// The 26 moves, those with dz == 0 first so that 2D grids use the first 8. Bit d of a
// neighbourhood mask stands for the voxel one move d away.
struct DirTable {
  std::array<Dir, 26> dirs{};
  std::array<uint8_t, 256> moves2{};  // 2D: legal moves for each 8-bit neighbourhood mask
  // 2D: successors of n not worth generating when n was reached by move d from its parent p,
  // for each 8-bit neighbourhood mask of n: those next to p too, with p -> v a legal move.
  // p, expanded before n and never again, generated v then with g(p) + step(p, v), and the
  // triangle inequality of the steps (with f_dist >= 0 of the voxel n) gives
  // g(p) + step(p, v) < g(n) + step(n, v) by at least 2 - sqrt(2): the search would skip v
  // (seen, g not lower) anyway. The box of p -> v lies in n's neighbourhood, so n's mask
  // tells whether the move was legal.
  std::array<std::array<uint8_t, 256>, 8> dominated2{};
  // 2D with uniform step costs (obstacle weight 0, epsilon 0): dominated2 and, in addition,
  // the successors that another shortest path reaches as well, the canonical ordering of
  // Sturtevant and Rabin ("Canonical Orderings on Grids", IJCAI 2016) with no corner cutting.
  // n reached by the diagonal d = (dx, dy): v = n + (-dx, dy) = p + (0, 2 dy) costs
  // 2 sqrt2 through n and 2 through p + (0, dy) = n - (dx, 0), which p -> n being legal
  // leaves free (the same for n + (dx, -dy)): never on a shortest path. n reached by the
  // straight d, with s a unit perpendicular to it: v = n + d + s costs 1 + sqrt2 through n,
  // and as much through n + s (the diagonal d + s from p, then d), a path that is kept
  // (diagonal first) whenever that diagonal is legal, i.e. when n - d + s is free (n + s is,
  // if n -> v is legal). With f_dist > 0 the detours enter other voxels and can cost more,
  // so only uniform costs use this table. Checked against Dijkstra on 1.6 M random queries
  // (AstarOracle tests; each wrong entry tried fails them).
  std::array<std::array<uint8_t, 256>, 8> canonical2{};

  constexpr uint32_t find(int dx, int dy, int dz) const {
    for (uint32_t i = 0; i < 26; ++i) {
      if (dirs[i].dx == dx && dirs[i].dy == dy && dirs[i].dz == dz) return i;
    }
    return 26;
  }
  constexpr DirTable() {
    std::size_t n = 0;
    const int zs[3] = {0, -1, 1};
    for (int dz : zs) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          dirs[n].dx = dx;
          dirs[n].dy = dy;
          dirs[n].dz = dz;
          dirs[n].kind = static_cast<uint32_t>((dx != 0) + (dy != 0) + (dz != 0));
          ++n;
        }
      }
    }
    for (Dir& d : dirs) {
      for (int ax = 0; ax <= 1; ++ax) {
        for (int ay = 0; ay <= 1; ++ay) {
          for (int az = 0; az <= 1; ++az) {
            if (ax + ay + az == 0) continue;
            const uint32_t i = find(ax * d.dx, ay * d.dy, az * d.dz);
            if (i < 26) d.box |= 1u << i;  // i == 26 is the centre (a zero component)
          }
        }
      }
    }
    for (uint32_t m = 0; m < 256; ++m) {
      uint32_t legal = 0;
      for (uint32_t d = 0; d < 8; ++d) {
        if ((m & dirs[d].box) == dirs[d].box) legal |= 1u << d;
      }
      moves2[m] = static_cast<uint8_t>(legal);
    }
    for (uint32_t d = 0; d < 8; ++d) {
      const Dir& in = dirs[d];  // n = p + in
      uint32_t candidate[8] = {};  // bit e: v = n + dirs[e] is a candidate
      uint32_t box[8] = {};        // the box of p -> v but p, as directions from n
      for (uint32_t e = 0; e < 8; ++e) {
        // v relative to p: a neighbour of p, or p itself.
        const int ex = dirs[e].dx + in.dx, ey = dirs[e].dy + in.dy;
        if (ex < -1 || ex > 1 || ey < -1 || ey > 1 || (ex == 0 && ey == 0)) continue;
        candidate[e] = 1u << e;
        for (int ax = 0; ax <= 1; ++ax) {
          for (int ay = 0; ay <= 1; ++ay) {
            if (ax * ex == 0 && ay * ey == 0) continue;  // p itself
            const uint32_t i = find(ax * ex - in.dx, ay * ey - in.dy, 0);
            if (i < 26) box[e] |= 1u << i;  // i == 26: n itself, traversable
          }
        }
      }
      for (uint32_t m = 0; m < 256; ++m) {
        uint32_t pruned = 0;
        for (uint32_t e = 0; e < 8; ++e) {
          if ((m & box[e]) == box[e]) pruned |= candidate[e];
        }
        dominated2[d][m] = static_cast<uint8_t>(pruned);
      }
    }
    for (uint32_t d = 0; d < 8; ++d) {
      const Dir& in = dirs[d];
      for (uint32_t m = 0; m < 256; ++m) {
        uint32_t pruned = dominated2[d][m];
        if (in.kind == 2) {
          pruned |= 1u << find(-in.dx, in.dy, 0) | 1u << find(in.dx, -in.dy, 0);
        } else {
          for (int sign = -1; sign <= 1; sign += 2) {
            const int sx = sign * in.dy, sy = sign * in.dx;  // perpendicular to (dx, dy)
            if ((m >> find(sx - in.dx, sy - in.dy, 0) & 1u) != 0) {
              pruned |= 1u << find(in.dx + sx, in.dy + sy, 0);
            }
          }
        }
        canonical2[d][m] = static_cast<uint8_t>(pruned);
      }
    }
  }
};
constexpr DirTable kDirTable{};

template <class T>
struct FreeDeleter {
  void operator()(T* p) const noexcept { std::free(p); }
};
template <class T>
using CArray = std::unique_ptr<T[], FreeDeleter<T>>;

// calloc: zeroed, and for large sizes lazily mapped, so untouched parts cost no memory.
template <class T>
CArray<T> calloc_array(std::size_t n) {
  return CArray<T>(static_cast<T*>(std::calloc(n, sizeof(T))));
}

// nx * ny * nz <= limit for a non-empty shape, without the wrap-around of a plain product.
bool fits_voxels(GridShape s, std::size_t limit) noexcept {
  const auto nx = static_cast<std::size_t>(s.nx), ny = static_cast<std::size_t>(s.ny),
             nz = static_cast<std::size_t>(s.nz);
  return nx <= limit && ny <= limit / nx && nx * ny <= limit / nz;
}

template <class T>
void prefault(T* p, std::size_t n) {
  std::memset(static_cast<void*>(p), 0, n * sizeof(T));
}

// a / d for 32-bit a by one 64 x 64 -> 128-bit multiply instead of a division (20-40 cycles
// of latency on the critical path of every expansion): with M = floor((2^64 - 1) / d) + 1,
// a / d == (M * a) >> 64 exactly for every a, d < 2^32, d >= 2 (Lemire, Kaser and Kurz,
// "Faster remainder by direct computation", 2019). d == 1 gives M == 0: divide() handles it.
__extension__ typedef unsigned __int128 Uint128;  // GCC and Clang on 64-bit targets

class ExactDivider {
 public:
  explicit ExactDivider(uint32_t d) noexcept
      : m_(d > 1 ? ~uint64_t{0} / d + 1 : 0), one_(d == 1) {}
  uint32_t divide(uint32_t a) const noexcept {
    if (one_) return a;
    return static_cast<uint32_t>((static_cast<Uint128>(m_) * a) >> 64);
  }

 private:
  uint64_t m_;
  bool one_;
};

// Row tests for the neighbourhood masks: 3 bits, bit k for voxel p[k] (k = 0, 1, 2), in one
// 4-wide compare where the target has one. above3 may read p[3], above3_back p[-1]: the
// caller picks the one that stays inside the array.
inline uint32_t above3(const float* p, float r) noexcept {
#if defined(__SSE2__)
  return static_cast<uint32_t>(_mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(p), _mm_set1_ps(r)))) &
         7u;
#elif defined(__aarch64__)
  const uint32x4_t bit = {1, 2, 4, 8};
  return vaddvq_u32(vandq_u32(vcgtq_f32(vld1q_f32(p), vdupq_n_f32(r)), bit)) & 7u;
#else
  return static_cast<uint32_t>(p[0] > r) | static_cast<uint32_t>(p[1] > r) << 1 |
         static_cast<uint32_t>(p[2] > r) << 2;
#endif
}
inline uint32_t above3_back(const float* p, float r) noexcept {
#if defined(__SSE2__)
  return static_cast<uint32_t>(
             _mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(p - 1), _mm_set1_ps(r)))) >> 1 & 7u;
#elif defined(__aarch64__)
  const uint32x4_t bit = {0, 1, 2, 4};
  return vaddvq_u32(vandq_u32(vcgtq_f32(vld1q_f32(p - 1), vdupq_n_f32(r)), bit));
#else
  return above3(p, r);
#endif
}
// Bits of p[0..2] == v; may read p[3] (the closed-stamp array is padded).
inline uint32_t equal3(const uint32_t* p, uint32_t v) noexcept {
#if defined(__SSE2__)
  const __m128i eq = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                                     _mm_set1_epi32(static_cast<int>(v)));
  return static_cast<uint32_t>(_mm_movemask_ps(_mm_castsi128_ps(eq))) & 7u;
#elif defined(__aarch64__)
  const uint32x4_t bit = {1, 2, 4, 8};
  return vaddvq_u32(vandq_u32(vceqq_u32(vld1q_u32(p), vdupq_n_u32(v)), bit)) & 7u;
#else
  return static_cast<uint32_t>(p[0] == v) | static_cast<uint32_t>(p[1] == v) << 1 |
         static_cast<uint32_t>(p[2] == v) << 2;
#endif
}

// The neighbourhood mask of interior voxel n in DirTable order (bits 0-7 the plane of n,
// 8-16 the plane below, 17-25 the plane above) from row tests: front(i) gives the bits of
// voxels i-1, i, i+1 and may read i+2; back(i) the same bits and may read i-2. Rows at
// dy = +1 use back(), so no read passes the last voxel; the others use front(), so none
// passes the first (an interior voxel has y >= 1).
template <int D, class Front, class Back>
inline uint32_t neighbour_bits(int64_t n, int64_t nx, int64_t plane, Front front,
                               Back back) noexcept {
  const uint32_t mid = front(n);
  uint32_t bits = front(n - nx) | (mid & 1u) << 3 | (mid >> 2) << 4 | back(n + nx) << 5;
  if (D == 3) {
    bits |= (front(n - plane - nx) | front(n - plane) << 3 | back(n - plane + nx) << 6) << 8;
    bits |= (front(n + plane - nx) | front(n + plane) << 3 | back(n + plane + nx) << 6) << 17;
  }
  return bits;
}

// Index (0..3) of the smallest key of the 4 children c[0..3] (the key into `key`), by selects
// and masks, not branches: which child wins is data-dependent (unpredictable).
inline uint32_t smallest_of_four(const HeapEntry* c, uint64_t& key) noexcept {
  const bool b1 = c[1].key < c[0].key;
  const uint32_t i01 = b1 ? 1 : 0;
  const uint64_t k01 = b1 ? c[1].key : c[0].key;
  const bool b3 = c[3].key < c[2].key;
  const uint32_t i23 = b3 ? 3 : 2;
  const uint64_t k23 = b3 ? c[3].key : c[2].key;
  const uint32_t m23 = 0u - static_cast<uint32_t>(k23 < k01);
  key = std::min(k01, k23);
  return (i23 & m23) | (i01 & ~m23);
}

}  // namespace

struct AstarStage::Nodes {
  std::size_t capacity = 0;
  CArray<Node> node;
  CArray<uint32_t> depth;  // null when epsilon == 0 (depth only feeds Pohl's weight)
  // closed[v] == stamp: voxel v was expanded by the current query. Apart from the nodes so
  // that the 3 closed flags of a row are one 4-wide compare; kClosedPad spare entries on
  // each side let that compare read one past either end.
  static constexpr std::size_t kClosedPad = 4;
  CArray<uint32_t> closed_storage;
  uint32_t* closed = nullptr;
  // The heap's storage starts 3 entries before a 64-byte boundary, so that the 4 children
  // 4i+1..4i+4 of every heap slot i share one cache line.
  CArray<HeapEntry> heap_storage;
  HeapEntry* heap = nullptr;
  uint32_t heap_size = 0;
  uint32_t stamp = 0;
  // The plane heuristic's per-query arrays, one entry per (x, y) column: allocated when
  // config.plane_heuristic and max_shape is 3D, for max_shape.nx * max_shape.ny columns.
  std::size_t plane_capacity = 0;
  CArray<float> column_max;      // the largest ESDF of the column (m)
  CArray<double> plane_h;        // cost-to-go of the column (voxel units); +inf: none
  CArray<uint32_t> plane_pos;    // heap position while open, else kPlaneNotOpen
  CArray<PlaneEntry> plane_heap;

  void place(uint32_t i, const HeapEntry& e) noexcept {
    heap[i] = e;
    node[e.node].heap_pos = i;
  }
  void sift_up(uint32_t i, const HeapEntry& e) noexcept {
    while (i > 0) {
      const uint32_t parent = (i - 1) / 4;
      if (heap[parent].key <= e.key) break;
      place(i, heap[parent]);
      i = parent;
    }
    place(i, e);
  }
  // The slot of the smallest key among heap[first .. heap_size), a partial last group.
  uint32_t smallest_from(uint32_t first) const noexcept {
    uint32_t best = first;
    for (uint32_t c = first + 1; c < heap_size; ++c) {
      if (heap[c].key < heap[best].key) best = c;
    }
    return best;
  }
  void sift_down(uint32_t i, const HeapEntry& e) noexcept {
    for (;;) {
      const uint32_t first = 4 * i + 1;
      if (first + 4 <= heap_size) {  // a full group: the smallest of 4 by selects
        const HeapEntry* c = heap + first;
        uint64_t key = 0;
        const uint32_t best = smallest_of_four(c, key);
        if (key >= e.key) break;
        place(i, c[best]);
        i = first + best;
        continue;
      }
      // The last, partial group: its entries are leaves.
      if (first >= heap_size) break;
      const uint32_t best = smallest_from(first);
      if (heap[best].key < e.key) {
        place(i, heap[best]);
        i = best;
      }
      break;
    }
    place(i, e);
  }
  // Removes the minimum. Bottom-up: the hole at the root descends along the smaller children
  // to a leaf without comparing against the entry that fills it (the old last one, which
  // nearly always belongs near the bottom), then that entry sifts up from there. The descent
  // runs a predictable number of levels; the classic sift-down mispredicts where it stops.
  HeapEntry pop() noexcept {
    const HeapEntry top = heap[0];
    --heap_size;
    if (heap_size == 0) return top;
    const HeapEntry last = heap[heap_size];
    uint32_t i = 0;
    for (;;) {
      const uint32_t first = 4 * i + 1;
      if (first + 4 <= heap_size) {
        const HeapEntry* c = heap + first;
        uint64_t key = 0;
        const uint32_t best = smallest_of_four(c, key);
        place(i, c[best]);
        i = first + best;
        continue;
      }
      if (first < heap_size) {  // the last, partial group: leaves
        const uint32_t best = smallest_from(first);
        place(i, heap[best]);
        i = best;
      }
      break;
    }
    sift_up(i, last);
    return top;
  }
  // Capacity: one entry per voxel, and a voxel is at most once on the heap.
  void push(const HeapEntry& e) noexcept { sift_up(heap_size++, e); }
  // A new key for the entry at i: smaller with epsilon 0 (a smaller g, the same h); with
  // Pohl's weight a larger depth lowers the weight of h, so it can also grow.
  void update(uint32_t i, const HeapEntry& e) noexcept {
    if (e.key < heap[i].key) {
      sift_up(i, e);
    } else {
      sift_down(i, e);
    }
  }
};

const char* astar_status_name(AstarStatus status) noexcept {
  switch (status) {
    case AstarStatus::kFound: return "found";
    case AstarStatus::kGoalMoved: return "goal_moved";
    case AstarStatus::kPartial: return "partial";
    case AstarStatus::kStartBlocked: return "start_blocked";
    case AstarStatus::kGoalBlocked: return "goal_blocked";
    case AstarStatus::kNoPath: return "no_path";
    case AstarStatus::kPathTooLong: return "path_too_long";
    case AstarStatus::kBadInput: return "bad_input";
  }
  return "unknown";
}

AstarStage::AstarStage(const AstarConfig& config, std::unique_ptr<Nodes> nodes)
    : config_(config), nodes_(std::move(nodes)) {}
AstarStage::AstarStage(AstarStage&&) noexcept = default;
AstarStage& AstarStage::operator=(AstarStage&&) noexcept = default;
AstarStage::~AstarStage() = default;

Expected<AstarStage> AstarStage::create(const AstarConfig& config) {
  auto bad = [](const char* field, double value, const char* why) {
    return make_error(std::string("astar config: ") + field + " = " + std::to_string(value) +
                      ": " + why);
  };
  const GridShape& s = config.max_shape;
  if (s.empty()) {
    return make_error("astar config: max_shape " + std::to_string(s.nx) + "x" +
                      std::to_string(s.ny) + "x" + std::to_string(s.nz) +
                      ": every axis must be >= 1");
  }
  if (!fits_voxels(s, kMaxVoxels)) {
    return make_error("astar config: max_shape " + std::to_string(s.nx) + "x" +
                      std::to_string(s.ny) + "x" + std::to_string(s.nz) +
                      " has more than the 4294967294 voxels a uint32 index allows");
  }
  if (!std::isfinite(config.robot_radius_m) || config.robot_radius_m < 0.0) {
    return bad("robot_radius_m", config.robot_radius_m, "must be finite and >= 0");
  }
  if (!std::isfinite(config.epsilon) || config.epsilon < 0.0) {
    return bad("epsilon", config.epsilon, "must be finite and >= 0");
  }
  if (!std::isfinite(config.obstacle_weight) || config.obstacle_weight < 0.0) {
    return bad("obstacle_weight", config.obstacle_weight, "must be finite and >= 0");
  }
  if (!std::isfinite(config.clearance_ref_m) || config.clearance_ref_m <= 0.0) {
    return bad("clearance_ref_m", config.clearance_ref_m, "must be finite and > 0");
  }
  if (!std::isfinite(config.goal_search_radius_m) || config.goal_search_radius_m < 0.0) {
    return bad("goal_search_radius_m", config.goal_search_radius_m, "must be finite and >= 0");
  }

  const std::size_t n = s.voxels();
  const std::size_t entries = n;
  auto nodes = std::make_unique<Nodes>();
  nodes->capacity = n;
  nodes->node = calloc_array<Node>(n);
  nodes->heap_storage = calloc_array<HeapEntry>(entries + 7);  // + room for the alignment
  nodes->closed_storage = calloc_array<uint32_t>(n + 2 * Nodes::kClosedPad);
  const bool with_depth = config.epsilon > 0.0;
  if (with_depth) nodes->depth = calloc_array<uint32_t>(n);
  const bool with_plane = config.plane_heuristic && s.nz > 1;
  const std::size_t columns = with_plane ? static_cast<std::size_t>(s.nx) * static_cast<std::size_t>(s.ny) : 0;
  if (with_plane) {
    nodes->column_max = calloc_array<float>(columns);
    nodes->plane_h = calloc_array<double>(columns);
    nodes->plane_pos = calloc_array<uint32_t>(columns);
    nodes->plane_heap = calloc_array<PlaneEntry>(columns);
    if (!nodes->column_max || !nodes->plane_h || !nodes->plane_pos || !nodes->plane_heap) {
      return make_error("astar: cannot allocate the plane heuristic's arrays for " +
                        std::to_string(columns) + " columns");
    }
    nodes->plane_capacity = columns;
  }
  if (!nodes->node || !nodes->heap_storage || !nodes->closed_storage ||
      (with_depth && !nodes->depth)) {
    const std::size_t bytes = n * (sizeof(Node) + (with_depth ? 8 : 4)) +
                              entries * sizeof(HeapEntry);
    return make_error("astar: cannot allocate " + std::to_string(bytes) +
                      " bytes of node arrays for " + std::to_string(n) + " voxels");
  }
  // calloc aligns to 16 bytes: step 0..3 entries to a 64-byte boundary, then 3 more.
  const auto addr = reinterpret_cast<std::uintptr_t>(nodes->heap_storage.get());
  const std::size_t skip = ((64 - addr % 64) % 64) / sizeof(HeapEntry);
  nodes->heap = nodes->heap_storage.get() + skip + 3;  // heap[1] starts a cache line
  nodes->closed = nodes->closed_storage.get() + Nodes::kClosedPad;
  if (config.prefault) {
    prefault(nodes->node.get(), n);
    prefault(nodes->heap_storage.get(), entries + 7);
    prefault(nodes->closed_storage.get(), n + 2 * Nodes::kClosedPad);
    if (with_depth) prefault(nodes->depth.get(), n);
    if (with_plane) {
      prefault(nodes->column_max.get(), columns);
      prefault(nodes->plane_h.get(), columns);
      prefault(nodes->plane_pos.get(), columns);
      prefault(nodes->plane_heap.get(), columns);
    }
  }
  return AstarStage(config, std::move(nodes));
}

namespace {

struct Query {
  const float* esdf;
  GridShape shape;
  double radius;
  double epsilon;
  double weight;
  double ref;
  double f_scale;    // heap key units per unit of f (a power of two)
  double tie_scale;  // tie-break units per unit of h
  uint32_t start;
  uint32_t goal;
  uint32_t voxels;
  Index3 goal_xyz;
  uint32_t max_expansions;  // 0 = none
  const AstarBudget* budget;
  const double* plane_h;    // the plane heuristic's cost-to-go per column, or null (octile)
};

// Octile distances, without a branch: which axis is the longest changes from one neighbour
// to the next, and GCC turns std::min/std::max of the two into a compare and jump that then
// mispredicts. min(a, b) = b + ((a - b) & ((a - b) >> 31)) for a, b >= 0 (an arithmetic
// shift: all ones when a < b), and in 2D hi - lo = |a - b|, lo = (a + b - |a - b|) / 2.
inline int min_nonneg(int a, int b) noexcept {
  const int d = a - b;
  return b + (d & (d >> 31));
}

inline double octile(int dx, int dy, int dz) noexcept {
  const int a = std::abs(dx), b = std::abs(dy), c = std::abs(dz);
  const int lo = min_nonneg(a, min_nonneg(b, c));
  const int hi = a + b + c - min_nonneg(a + b, min_nonneg(b + c, a + c));  // the largest
  const int mid = a + b + c - lo - hi;
  return lo * kSqrt3 + (mid - lo) * kSqrt2 + (hi - mid);
}

inline double octile2(int dx, int dy) noexcept {
  const int a = std::abs(dx), b = std::abs(dy);
  const int spread = std::abs(a - b);  // hi - lo
  return ((a + b - spread) >> 1) * kSqrt2 + spread;
}

inline uint64_t make_key(double f, double h, const Query& q) noexcept {
  double fs = f * q.f_scale;
  if (!(fs < kKeyFMax)) fs = kKeyFMax;  // never with the query's bound; guards NaN too
  const double ts = std::min(h * q.tie_scale, kTieMax);
  return (static_cast<uint64_t>(static_cast<int64_t>(fs)) << kTieBits) |
         static_cast<uint64_t>(static_cast<int64_t>(ts));
}

// The search proper, templated on the dimension so that 2D runs the 8-move loop. Nodes is
// deduced (it is private to AstarStage).
// kWeighted: obstacle_weight > 0 (f_dist is added per step); kPohl: epsilon > 0 (h is scaled
// by Pohl's weight, and the depth array exists). Fixed per stage, so they are template
// parameters: the move loop carries no test of either.
template <int D, bool kWeighted, bool kPohl, class NodesT>
AstarResult search(NodesT& nodes, const Query& q, PathView& path) noexcept {
  constexpr int kDirs = D == 2 ? 8 : 26;
  constexpr std::size_t kDirsZ = D == 2 ? 8 : 26;
  const GridShape s = q.shape;
  const uint32_t nx = static_cast<uint32_t>(s.nx);
  const uint32_t ny = static_cast<uint32_t>(s.ny);
  const ExactDivider by_nx(nx), by_ny(ny);
  const int64_t plane = int64_t{s.nx} * s.ny;
  // What the move loop needs of direction d, together in one local array (one base
  // register for all of it). Offsets as uint32: n + off wraps modulo 2^32 to the right index
  // for in-grid moves.
  struct Move {
    double step;  // length (voxels)
    uint32_t off;
    int32_t dx, dy, dz;
  };
  Move mv[kDirsZ];
  uint32_t box[kDirsZ];
  for (int d = 0; d < kDirs; ++d) {
    const Dir& dir = kDirTable.dirs[static_cast<std::size_t>(d)];
    const auto off = static_cast<uint32_t>(dir.dz * plane + int64_t{dir.dy} * s.nx + dir.dx);
    mv[d] = Move{kStepLength[dir.kind], off, dir.dx, dir.dy, dir.dz};
    box[d] = dir.box;
  }
  const float* esdf = q.esdf;
  // A float threshold with exactly the double test's outcome (e > radius): the largest
  // float <= radius. No float lies strictly between it and radius, so e > it <=> e > radius.
  float radius_f = static_cast<float>(q.radius);
  if (static_cast<double>(radius_f) > q.radius) {
    radius_f = std::nextafter(radius_f, -std::numeric_limits<float>::infinity());
  }
  const Index3 goal = q.goal_xyz;
  const double eps = q.epsilon;
  const double weight = q.weight;
  const double ref = q.ref;
  Node* node = nodes.node.get();
  uint32_t* closed_at = nodes.closed;
  uint32_t* depth = nodes.depth.get();  // null when epsilon == 0
  const uint32_t stamp_hi = nodes.stamp << kStampShift;

  const Index3 st = s.unindex(q.start);
  // N of Pohl's weighting: steps of an octile path, the largest coordinate difference.
  const int n_steps = std::max({std::abs(goal.x - st.x), std::abs(goal.y - st.y),
                                std::abs(goal.z - st.z)});
  const double inv_n = n_steps > 0 ? 1.0 / n_steps : 0.0;
  const double* plane_h = q.plane_h;
  auto h_of = [&](int x, int y, int z) noexcept {
    if (D == 2) return octile2(goal.x - x, goal.y - y);
    const double h = octile(goal.x - x, goal.y - y, goal.z - z);
    if (plane_h == nullptr) return h;
    return std::max(h, plane_h[static_cast<std::size_t>(y) * nx + static_cast<std::size_t>(x)]);
  };
  auto hweight = [&](uint32_t dep) noexcept {
    if (!kPohl || dep >= static_cast<uint32_t>(n_steps)) return 1.0;
    return 1.0 + eps * (1.0 - static_cast<double>(dep) * inv_n);
  };

  const double h_start = h_of(st.x, st.y, st.z);
  node[q.start].g = 0.0;
  node[q.start].meta = stamp_hi | kNoParent;
  if (kPohl) depth[q.start] = 0;
  nodes.push(HeapEntry{make_key(hweight(0) * h_start, h_start, q), q.start, 0});

  uint32_t best_node = q.start;
  double best_h = h_start;
  uint32_t expansions = 0;
  const AstarBudget& budget = *q.budget;
  const bool budgeted = q.max_expansions != 0 || budget.deadline_ns != 0;
  AstarStatus status = AstarStatus::kNoPath;
  uint32_t target = q.start;
  HeapEntry next{};
  bool has_next = false;
  // Below kPrefetchMinVoxels the node array (16 B a voxel) stays in a 256 KB L2 and the
  // prefetches below only cost instructions.
  const bool prefetch_rows = q.voxels >= kPrefetchMinVoxels;

  for (;;) {
    if (budgeted && ((q.max_expansions != 0 && expansions >= q.max_expansions) ||
                     (budget.deadline_ns != 0 && (expansions & 63u) == 0 &&
                      budget.now_ns() >= budget.deadline_ns))) {
      status = AstarStatus::kPartial;
      target = best_node;
      break;
    }
    uint32_t n;
    if (has_next) {
      n = next.node;
      has_next = false;
    } else {
      if (nodes.heap_size == 0) break;  // kNoPath
      n = nodes.pop().node;
    }
    closed_at[n] = nodes.stamp;
    if (n == q.goal) {
      status = AstarStatus::kFound;
      target = n;
      break;
    }
    ++expansions;
    if (prefetch_rows && n > nx && uint64_t{n} + nx + 1 < q.voxels) {
      // The neighbours' nodes are read only in the move loop below: start loading their rows
      // now, so that the masks and the heuristic overlap the misses.
      for (const Node* r : {node + (n - nx), node + (n + nx)}) {
        __builtin_prefetch(r - 1);
        __builtin_prefetch(r + 1);
      }
    }
    const uint32_t row = by_nx.divide(n);
    const int x = static_cast<int>(n - row * nx);
    const uint32_t zz = D == 2 ? 0 : by_ny.divide(row);
    const int y = static_cast<int>(row - zz * ny);
    const int z = static_cast<int>(zz);
    if (budgeted) {  // the node closest to the goal is needed only for a kPartial result
      const double hn = h_of(x, y, z);
      if (hn < best_h) {
        best_h = hn;
        best_node = n;
      }
    }

    // Traversability and closedness of the 8 (26) neighbours, one bit per direction each,
    // without a branch per neighbour inside the grid (whether one is closed is the least
    // predictable test there is); then the legal moves: those whose whole box is
    // traversable, less the closed neighbours (the parent among them). Unsigned compares:
    // 1 <= x <= nx - 2 is x - 1 < nx - 2.
    uint32_t nbr = 0;
    uint32_t closed = 0;
    const bool interior =
        static_cast<uint32_t>(x - 1) < nx - 2 && static_cast<uint32_t>(y - 1) < ny - 2 &&
        (D == 2 || static_cast<uint32_t>(z - 1) < static_cast<uint32_t>(s.nz) - 2);
    if (interior) {
      nbr = neighbour_bits<D>(
          n, nx, plane, [&](int64_t i) noexcept { return above3(esdf + i - 1, radius_f); },
          [&](int64_t i) noexcept { return above3_back(esdf + i - 1, radius_f); });
      auto closed_row = [&](int64_t i) noexcept {
        return equal3(closed_at + i - 1, nodes.stamp);
      };
      closed = neighbour_bits<D>(n, nx, plane, closed_row, closed_row);
    } else {
      for (int d = 0; d < kDirs; ++d) {
        const Move& move = mv[d];
        if (x + move.dx < 0 || x + move.dx >= s.nx || y + move.dy < 0 || y + move.dy >= s.ny ||
            z + move.dz < 0 || z + move.dz >= s.nz) {
          continue;
        }
        const uint32_t nb = n + move.off;
        nbr |= static_cast<uint32_t>(esdf[nb] > radius_f) << d;
        closed |= static_cast<uint32_t>(closed_at[nb] == nodes.stamp) << d;
      }
    }
    uint32_t moves = 0;
    if (D == 2) {
      moves = kDirTable.moves2[nbr];
    } else {
#pragma GCC unroll 26
      for (int d = 0; d < kDirs; ++d) {
        moves |= static_cast<uint32_t>((nbr & box[d]) == box[d]) << d;
      }
    }
    moves &= ~closed;
    if (D == 2) {
      // Less the successors that n's parent offered a lower g (DirTable::dominated2), and
      // with uniform costs those another shortest path reaches too (canonical2). In 3D
      // the 16 box tests a face parent needs cost more than the skipped successors did
      // (callgrind, BM_AstarPillar: 3 % more instructions), so only 2D prunes.
      constexpr bool kUniform = !kWeighted && !kPohl;
      const auto& pruning = kUniform ? kDirTable.canonical2 : kDirTable.dominated2;
      const uint32_t in_dir = node[n].meta & kDirMask;
      if (in_dir != kNoParent) moves &= ~uint32_t{pruning[in_dir][nbr]};
    }

    const double gn = node[n].g;
    const uint32_t child_depth = kPohl ? depth[n] + 1 : 0;
    const double hw = hweight(child_depth);
    for (; moves != 0; moves &= moves - 1) {
      const int d = __builtin_ctz(moves);
      const Move& move = mv[d];
      const uint32_t nb = n + move.off;
      Node& v = node[nb];
      const uint32_t m = v.meta;
      const bool seen = (m & kSeenMask) == stamp_hi;  // open: closed ones left the mask
      double cost = move.step;
      if (kWeighted) {
        const double clearance = static_cast<double>(esdf[nb]);
        if (clearance < ref) {
          const double t = (ref - clearance) / ref;
          cost += weight * t * t;
        }
      }
      const double g_new = gn + cost;
      if (seen && !(g_new < v.g)) continue;
      const double h = h_of(x + move.dx, y + move.dy, z + move.dz);
      if (!(h < kInfinity)) continue;  // plane heuristic: no column path to the goal
      v.g = g_new;
      v.meta = stamp_hi | static_cast<uint32_t>(d);
      if (kPohl) depth[nb] = child_depth;
      const HeapEntry e{make_key(g_new + hw * h, h, q), nb, 0};
      if (seen) {
        nodes.update(v.heap_pos, e);
        if (has_next && nodes.heap[0].key < next.key) {  // the update undercut the held one
          nodes.push(next);
          has_next = false;
        }
      } else if (!has_next) {
        if (nodes.heap_size == 0 || e.key <= nodes.heap[0].key) {
          next = e;
          has_next = true;
        } else {
          nodes.push(e);
        }
      } else if (e.key < next.key) {
        nodes.push(next);
        next = e;
      } else {
        nodes.push(e);
      }
    }
  }

  AstarResult result;
  result.status = status;
  result.expansions = expansions;
  if (status == AstarStatus::kNoPath) return result;

  // Walk the parent directions back to the start: count first, then write start-first.
  uint32_t count = 1;
  uint32_t kinds[4] = {0, 0, 0, 0};
  for (uint32_t cur = target; (node[cur].meta & kDirMask) != kNoParent;) {
    const uint32_t d = node[cur].meta & kDirMask;
    ++kinds[kDirTable.dirs[d].kind];
    cur -= mv[d].off;
    ++count;
  }
  result.cost = node[target].g;
  result.length = kinds[1] + kinds[2] * kSqrt2 + kinds[3] * kSqrt3;
  if (count > path.capacity) {
    result.status = AstarStatus::kPathTooLong;
    return result;
  }
  // Coordinates step back with the directions: one division for the whole path, not two a
  // voxel (a 64-bit division is 40-90 cycles, and a path has hundreds of voxels).
  uint32_t cur = target;
  Index3 p = s.unindex(target);
  for (uint32_t i = count; i-- > 0;) {
    path.voxels[i] = p;
    if (i > 0) {
      const Move& back = mv[node[cur].meta & kDirMask];
      cur -= back.off;
      p = Index3{p.x - back.dx, p.y - back.dy, p.z - back.dz};
    }
  }
  path.count = count;
  return result;
}

}  // namespace

namespace {

// Flood fill from the goal over traversable voxels, 26-connected, marking closed[] with the
// current stamp and queueing voxel indices in the heap's storage (free before the search).
// Every A* move joins two 26-neighbours that are both traversable, so a path from the start
// would be found by this fill from its other end: when the fill runs out of voxels within
// `limit` without meeting the start, there is none. True: sealed (unreachable). False: the
// start was met, or the pocket is larger than `limit` (then the search decides).
// Cost: at most limit * 26 voxel tests.
template <class NodesT>
bool goal_sealed(NodesT& nodes, const float* esdf, GridShape s, double radius, std::size_t goal,
                 std::size_t start, uint32_t limit) noexcept {
  uint32_t* const closed = nodes.closed;
  HeapEntry* const queue = nodes.heap;
  const uint32_t stamp = nodes.stamp;
  const std::size_t nx = static_cast<std::size_t>(s.nx);
  const std::size_t plane = nx * static_cast<std::size_t>(s.ny);
  std::size_t head = 0, tail = 0;
  closed[goal] = stamp;
  queue[tail++].node = static_cast<uint32_t>(goal);
  while (head < tail) {
    const std::size_t n = queue[head++].node;
    const int z = static_cast<int>(n / plane);
    const int y = static_cast<int>((n - static_cast<std::size_t>(z) * plane) / nx);
    const int x = static_cast<int>(n - static_cast<std::size_t>(z) * plane - static_cast<std::size_t>(y) * nx);
    for (int dz = -1; dz <= 1; ++dz) {
      const int vz = z + dz;
      if (vz < 0 || vz >= s.nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int vy = y + dy;
        if (vy < 0 || vy >= s.ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int vx = x + dx;
          if (vx < 0 || vx >= s.nx) continue;
          const std::size_t v = static_cast<std::size_t>(vz) * plane +
                                static_cast<std::size_t>(vy) * nx + static_cast<std::size_t>(vx);
          if (closed[v] == stamp || !(static_cast<double>(esdf[v]) > radius)) continue;
          if (v == start) return false;
          if (tail >= limit) return false;  // larger than a pocket: let the search decide
          closed[v] = stamp;
          queue[tail++].node = static_cast<uint32_t>(v);
        }
      }
    }
  }
  return true;
}

// The plane heuristic. Project the 3D search onto the (x, y) plane: column c is passable
// when one of its voxels is traversable (its largest ESDF, column_max, > radius), and
// entering it costs f_dist(column_max), the least any of its voxels costs. Every 3D move
// projects onto a move of this plane that costs no more: its length does not grow (a
// vertical move projects onto staying put), f_dist of the voxel entered is >= that of its
// column (f_dist falls as the clearance grows), and the box of a 3D diagonal projects onto
// passable columns (no corner cutting in the plane either). So the cost-to-go of a column
// in the plane, an exact 8-connected Dijkstra from the goal's column, is a lower bound of
// the 3D cost-to-go of each of its voxels, and a consistent one (it is an exact distance of
// a graph whose edges cost no more than the 3D ones). A column it does not reach can reach
// the goal in no way. On a frame extruded from a 2.5D map over a height band the bound is
// nearly tight: the search follows the cheapest plane instead of flooding the tunnel's
// cross-section, whose voxels octile alone cannot tell apart.
// Fills plane_h (+inf where unreached); returns the settled columns and the largest finite
// cost-to-go (for the heap key's scale). Cost: nx * ny columns, each settled once and
// relaxing 8 neighbours; a binary heap with decrease-key (at most one entry per column).
// cmax[c] = max(cmax[c], layer[c]), 4 columns a step where the target has SIMD (the
// scalar loop does not vectorise: GCC must assume the arrays overlap, and std::max's NaN
// rule is not MAXPS's). The ESDF holds no NaN, so both give the same values.
inline void column_max_into(float* __restrict cmax, const float* __restrict layer, std::size_t n) noexcept {
  std::size_t c = 0;
#if defined(__SSE2__)
  for (; c + 4 <= n; c += 4) {
    _mm_storeu_ps(cmax + c, _mm_max_ps(_mm_loadu_ps(layer + c), _mm_loadu_ps(cmax + c)));
  }
#elif defined(__aarch64__)
  for (; c + 4 <= n; c += 4) vst1q_f32(cmax + c, vmaxq_f32(vld1q_f32(layer + c), vld1q_f32(cmax + c)));
#endif
  for (; c < n; ++c) cmax[c] = layer[c] > cmax[c] ? layer[c] : cmax[c];
}

struct PlaneSearch {
  uint32_t settled = 0;
  double max_h = 0.0;
};

template <class NodesT>
PlaneSearch plane_cost_to_go(NodesT& nodes, const float* esdf, GridShape s, float radius_f,
                             double weight, double ref, int goal_x, int goal_y) noexcept {
  const std::size_t nx = static_cast<std::size_t>(s.nx);
  const std::size_t columns = nx * static_cast<std::size_t>(s.ny);
  float* const cmax = nodes.column_max.get();
  double* const h = nodes.plane_h.get();
  uint32_t* const pos = nodes.plane_pos.get();
  PlaneEntry* const heap = nodes.plane_heap.get();
  std::memcpy(cmax, esdf, columns * sizeof(float));
  for (int z = 1; z < s.nz; ++z) {
    column_max_into(cmax, esdf + static_cast<std::size_t>(z) * columns, columns);
  }
  for (std::size_t c = 0; c < columns; ++c) {
    h[c] = kInfinity;
    pos[c] = kPlaneNotOpen;
  }
  uint32_t size = 0;
  auto place = [&](uint32_t i, const PlaneEntry& e) noexcept {
    heap[i] = e;
    pos[e.cell] = i;
  };
  auto sift_up = [&](uint32_t i, const PlaneEntry& e) noexcept {
    while (i > 0) {
      const uint32_t parent = (i - 1) / 2;
      if (heap[parent].key <= e.key) break;
      place(i, heap[parent]);
      i = parent;
    }
    place(i, e);
  };
  auto pop = [&]() noexcept {
    const PlaneEntry top = heap[0];
    pos[top.cell] = kPlaneNotOpen;
    const PlaneEntry last = heap[--size];
    if (size == 0) return top;
    uint32_t i = 0;
    for (;;) {
      uint32_t c = 2 * i + 1;
      if (c >= size) break;
      if (c + 1 < size && heap[c + 1].key < heap[c].key) ++c;
      if (!(heap[c].key < last.key)) break;
      place(i, heap[c]);
      i = c;
    }
    place(i, last);
    return top;
  };
  auto passable = [&](int x, int y) noexcept {
    return x >= 0 && y >= 0 && x < s.nx && y < s.ny &&
           cmax[static_cast<std::size_t>(y) * nx + static_cast<std::size_t>(x)] > radius_f;
  };
  PlaneSearch out;
  const auto goal_cell = static_cast<uint32_t>(static_cast<std::size_t>(goal_y) * nx + static_cast<std::size_t>(goal_x));
  h[goal_cell] = 0.0;
  place(size++, PlaneEntry{0.0, goal_cell, 0});
  while (size > 0) {
    const PlaneEntry m = pop();
    ++out.settled;
    out.max_h = m.key;  // settled in increasing order
    const int mx = static_cast<int>(m.cell % nx), my = static_cast<int>(m.cell / nx);
    double enter = 0.0;  // what entering m costs beyond the step (its column's f_dist)
    if (weight > 0.0) {
      const double clearance = static_cast<double>(cmax[m.cell]);
      if (clearance < ref) {
        const double t = (ref - clearance) / ref;
        enter = weight * t * t;
      }
    }
    for (uint32_t d = 0; d < 8; ++d) {
      const Dir& dir = kDirTable.dirs[d];
      const int vx = mx + dir.dx, vy = my + dir.dy;
      if (!passable(vx, vy)) continue;
      if (dir.kind == 2 && !(passable(vx, my) && passable(mx, vy))) continue;
      const auto v = static_cast<uint32_t>(static_cast<std::size_t>(vy) * nx + static_cast<std::size_t>(vx));
      const double cand = m.key + kStepLength[dir.kind] + enter;
      if (!(cand < h[v])) continue;  // settled ones are never improved (costs >= 0)
      h[v] = cand;
      const PlaneEntry e{cand, v, 0};
      sift_up(pos[v] == kPlaneNotOpen ? size++ : pos[v], e);
    }
  }
  return out;
}

}  // namespace

AstarResult AstarStage::plan(GridView<const float> esdf_m, double resolution_m, Index3 start,
                             Index3 goal, const AstarBudget& budget, PathView& path) noexcept {
  path.count = 0;
  AstarResult result;
  result.status = AstarStatus::kBadInput;
  result.goal = goal;
  const GridShape shape = esdf_m.shape;
  if (esdf_m.data == nullptr || shape.empty() || !fits_voxels(shape, nodes_->capacity) ||
      !std::isfinite(resolution_m) || resolution_m <= 0.0 ||
      (path.capacity > 0 && path.voxels == nullptr) ||
      (budget.deadline_ns != 0 && budget.now_ns == nullptr)) {
    return result;
  }
  const double radius = config_.robot_radius_m;
  auto traversable = [&](Index3 p) {
    return shape.contains(p) && static_cast<double>(esdf_m.data[shape.index(p)]) > radius;
  };
  if (!traversable(start)) {
    result.status = AstarStatus::kStartBlocked;
    return result;
  }
  if (!shape.contains(goal)) {
    result.status = AstarStatus::kGoalBlocked;
    return result;
  }
  bool moved = false;
  if (!traversable(goal)) {
    // Nearest traversable voxel by Euclidean distance within the radius; ties go to the
    // smallest linear index (z, then y, then x), so the choice is deterministic.
    const double r_vox = config_.goal_search_radius_m / resolution_m;
    const int r = static_cast<int>(std::min(std::floor(r_vox), 1.0e6));
    const double r2 = r_vox * r_vox;
    int64_t best_d2 = std::numeric_limits<int64_t>::max();
    Index3 best{};
    // The search box is clipped to the grid, so a huge radius costs at most one pass.
    for (int dz = std::max(-r, -goal.z); dz <= std::min(r, shape.nz - 1 - goal.z); ++dz) {
      for (int dy = std::max(-r, -goal.y); dy <= std::min(r, shape.ny - 1 - goal.y); ++dy) {
        for (int dx = std::max(-r, -goal.x); dx <= std::min(r, shape.nx - 1 - goal.x); ++dx) {
          const int64_t d2 = int64_t{dx} * dx + int64_t{dy} * dy + int64_t{dz} * dz;
          if (static_cast<double>(d2) > r2 || d2 >= best_d2) continue;
          const Index3 p{goal.x + dx, goal.y + dy, goal.z + dz};
          if (traversable(p)) {
            best_d2 = d2;
            best = p;
          }
        }
      }
    }
    if (best_d2 == std::numeric_limits<int64_t>::max()) {
      result.status = AstarStatus::kGoalBlocked;
      return result;
    }
    goal = best;
    moved = true;
  }
  result.goal = goal;

  Nodes& nodes = *nodes_;
  // Two stamps a query: the goal-side flood's, then the search's.
  if (nodes.stamp >= kMaxStamp - 1) {
    // Once every 33 M queries: forget all stamps so that they can be reused.
    std::memset(static_cast<void*>(nodes.node.get()), 0, nodes.capacity * sizeof(Node));
    std::memset(nodes.closed, 0, nodes.capacity * sizeof(uint32_t));
    nodes.stamp = 0;
  }
  if (config_.goal_pocket_voxels > 0 && goal != start) {
    ++nodes.stamp;
    if (goal_sealed(nodes, esdf_m.data, shape, radius, shape.index(goal), shape.index(start),
                    config_.goal_pocket_voxels)) {
      result.status = AstarStatus::kNoPath;
      result.goal = goal;
      result.goal_sealed = true;
      return result;
    }
  }
  ++nodes.stamp;
  nodes.heap_size = 0;

  // Key scales: a bound on every f of the query (a parent tree's path has at most voxels - 1
  // steps, each <= sqrt3 + weight; h <= its value across the whole grid) maps to < 2^48.
  // The plane heuristic, when the stage has it and the frame is 3D with columns that fit.
  const double* plane_h = nullptr;
  double plane_max_h = 0.0;
  uint32_t plane_cells = 0;
  if (shape.nz > 1 && nodes.plane_capacity > 0 &&
      static_cast<std::size_t>(shape.nx) * static_cast<std::size_t>(shape.ny) <= nodes.plane_capacity) {
    float radius_f = static_cast<float>(radius);  // as search(): e > radius_f <=> e > radius
    if (static_cast<double>(radius_f) > radius) {
      radius_f = std::nextafter(radius_f, -std::numeric_limits<float>::infinity());
    }
    const PlaneSearch ps = plane_cost_to_go(nodes, esdf_m.data, shape, radius_f, config_.obstacle_weight,
                                            config_.clearance_ref_m, goal.x, goal.y);
    plane_cells = ps.settled;
    plane_max_h = ps.max_h;
    plane_h = nodes.plane_h.get();
    const std::size_t start_column = static_cast<std::size_t>(start.y) * static_cast<std::size_t>(shape.nx) +
                                     static_cast<std::size_t>(start.x);
    if (!(plane_h[start_column] < kInfinity)) {
      result.status = AstarStatus::kNoPath;
      result.goal_sealed = true;
      result.plane_cells = plane_cells;
      return result;
    }
  }

  const double h_max = std::max(octile(shape.nx - 1, shape.ny - 1, shape.nz - 1), plane_max_h);
  const double f_bound = static_cast<double>(shape.voxels() - 1) *
                             (kSqrt3 + config_.obstacle_weight) +
                         (1.0 + config_.epsilon) * h_max + 1.0;
  int f_exp = 0;
  std::frexp(f_bound, &f_exp);  // f_bound < 2^f_exp
  const double f_scale = std::isfinite(f_bound) ? std::ldexp(1.0, kKeyFBits - f_exp) : 0.0;
  const double tie_scale = h_max > 0.0 ? kTieMax / h_max : 0.0;

  Query q{esdf_m.data,
          shape,
          radius,
          config_.epsilon,
          config_.obstacle_weight,
          config_.clearance_ref_m,
          f_scale,
          tie_scale,
          static_cast<uint32_t>(shape.index(start)),
          static_cast<uint32_t>(shape.index(goal)),
          static_cast<uint32_t>(shape.voxels()),
          goal,
          budget.max_expansions != 0 ? budget.max_expansions : config_.max_expansions,
          &budget,
          plane_h};
  const bool weighted = config_.obstacle_weight > 0.0;
  const bool pohl = nodes.depth != nullptr;  // allocated exactly when epsilon > 0
  AstarResult r;
  if (shape.nz == 1) {
    r = weighted ? (pohl ? search<2, true, true>(nodes, q, path)
                         : search<2, true, false>(nodes, q, path))
                 : (pohl ? search<2, false, true>(nodes, q, path)
                         : search<2, false, false>(nodes, q, path));
  } else {
    r = weighted ? (pohl ? search<3, true, true>(nodes, q, path)
                         : search<3, true, false>(nodes, q, path))
                 : (pohl ? search<3, false, true>(nodes, q, path)
                         : search<3, false, false>(nodes, q, path));
  }
  r.goal = goal;
  r.plane_cells = plane_cells;
  if (moved && r.status == AstarStatus::kFound) r.status = AstarStatus::kGoalMoved;
  return r;
}

}  // namespace adit
