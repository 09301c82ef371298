// A* on the ESDF grid. See stages/astar.h for the contract; this file explains the layout.
//
// Per voxel, indexed by the linear voxel index of the current shape, one 16-byte Node (kept
// together because a neighbour test reads all three fields: one cache miss, not three):
//   g        double   cost from the start (voxel units + f_dist)             8 B
//   heap_pos uint32   position in the open heap, or kClosed                    4 B
//   meta     uint32   generation stamp (27 bits) << 5 | parent direction (5)   4 B
// and, only when epsilon > 0, a separate depth array (uint32, steps from the start).
// A voxel whose stamp differs from the current query's is unvisited, so nothing is reset
// between queries: plan() touches only the voxels it reaches. The open list is a 4-ary
// min-heap of 16-byte entries with decrease-key through heap_pos.
//
// Heap key: f quantised to 2^-28 voxel units, ties broken by the smaller h. Without the
// quantisation, f values that are equal in exact arithmetic differ by rounding noise
// (~1e-13) and the tie-break would be random, which on open 3D maps expands most of the
// octile "diamond" between start and goal. The quantum bounds the extra length of the path
// returned with epsilon 0 and weight 0 by (a few) 3.7e-9 voxel units, far below the 1e-6
// of the Moving AI check.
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
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

namespace adit {
namespace {

constexpr uint32_t kClosed = 0xFFFFFFFFu;
constexpr uint32_t kDirBits = 5;
constexpr uint32_t kDirMask = (1u << kDirBits) - 1;
constexpr uint32_t kNoParent = kDirMask;
constexpr uint32_t kMaxStamp = (1u << (32 - kDirBits)) - 1;
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;
constexpr double kKeyScale = 268435456.0;  // 2^28 keys per voxel unit
constexpr double kMaxKeyF = 3.0e10;        // < 2^63 / 2^28: larger f saturate (absurd costs only)
constexpr double kStepLength[4] = {0.0, 1.0, kSqrt2, kSqrt3};

struct Node {
  double g;
  uint32_t heap_pos;
  uint32_t meta;
};

struct HeapEntry {
  int64_t key;
  float h;  // tie-break only
  uint32_t node;
};

inline bool before(const HeapEntry& a, const HeapEntry& b) noexcept {
  return a.key < b.key || (a.key == b.key && a.h < b.h);
}

inline int64_t make_key(double f) noexcept {
  return static_cast<int64_t>(std::min(f, kMaxKeyF) * kKeyScale);
}

// Bit of the 3x3x3 neighbourhood block for offset (dx, dy, dz), each in -1..1.
constexpr uint32_t block_bit(int dx, int dy, int dz) {
  return 1u << static_cast<uint32_t>((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1));
}

struct Dir {
  int dx = 0, dy = 0, dz = 0;
  uint32_t kind = 0;  // coordinates changed: 1, 2 or 3 (index into kStepLength)
  uint32_t box = 0;   // block bits of every voxel of the box spanned, except the centre
};

// The 26 moves, those with dz == 0 first so that 2D grids use the first 8.
struct DirTable {
  std::array<Dir, 26> dirs{};
  constexpr DirTable() {
    std::size_t n = 0;
    const int zs[3] = {0, -1, 1};
    for (int dz : zs) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          Dir d;
          d.dx = dx;
          d.dy = dy;
          d.dz = dz;
          d.kind = static_cast<uint32_t>((dx != 0) + (dy != 0) + (dz != 0));
          for (int ax = 0; ax <= 1; ++ax) {
            for (int ay = 0; ay <= 1; ++ay) {
              for (int az = 0; az <= 1; ++az) {
                if (ax + ay + az == 0) continue;
                d.box |= block_bit(ax * dx, ay * dy, az * dz);
              }
            }
          }
          dirs[n++] = d;
        }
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

}  // namespace

struct AstarStage::Nodes {
  std::size_t capacity = 0;
  CArray<Node> node;
  CArray<uint32_t> depth;  // null when epsilon == 0 (depth only feeds Pohl's weight)
  CArray<HeapEntry> heap;
  uint32_t heap_size = 0;
  uint32_t stamp = 0;

  void place(uint32_t i, const HeapEntry& e) noexcept {
    heap[i] = e;
    node[e.node].heap_pos = i;
  }
  void sift_up(uint32_t i, const HeapEntry& e) noexcept {
    while (i > 0) {
      const uint32_t parent = (i - 1) / 4;
      if (!before(e, heap[parent])) break;
      place(i, heap[parent]);
      i = parent;
    }
    place(i, e);
  }
  void sift_down(uint32_t i, const HeapEntry& e) noexcept {
    for (;;) {
      const uint32_t first = 4 * i + 1;
      if (first >= heap_size) break;
      const uint32_t last = std::min(first + 4, heap_size);
      uint32_t best = first;
      for (uint32_t c = first + 1; c < last; ++c) {
        if (before(heap[c], heap[best])) best = c;
      }
      if (!before(heap[best], e)) break;
      place(i, heap[best]);
      i = best;
    }
    place(i, e);
  }
  void push(const HeapEntry& e) noexcept { sift_up(heap_size++, e); }
  HeapEntry pop() noexcept {
    const HeapEntry top = heap[0];
    --heap_size;
    if (heap_size > 0) sift_down(0, heap[heap_size]);
    return top;
  }
  void update(uint32_t i, const HeapEntry& e) noexcept {
    if (before(e, heap[i])) {
      sift_up(i, e);
    } else {
      sift_down(i, e);
    }
  }
};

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
  // Voxel indices are uint32 and kClosed is reserved.
  if (!fits_voxels(s, static_cast<std::size_t>(kClosed) - 1)) {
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
  auto nodes = std::make_unique<Nodes>();
  nodes->capacity = n;
  nodes->node = calloc_array<Node>(n);
  nodes->heap = calloc_array<HeapEntry>(n);
  const bool with_depth = config.epsilon > 0.0;
  if (with_depth) nodes->depth = calloc_array<uint32_t>(n);
  if (!nodes->node || !nodes->heap ||
      (with_depth && !nodes->depth)) {
    const std::size_t bytes = n * (sizeof(Node) + sizeof(HeapEntry) +
                                   (with_depth ? sizeof(uint32_t) : 0));
    return make_error("astar: cannot allocate " + std::to_string(bytes) + " bytes of node arrays for " +
                      std::to_string(n) + " voxels");
  }
  if (config.prefault) {
    prefault(nodes->node.get(), n);
    prefault(nodes->heap.get(), n);
    if (with_depth) prefault(nodes->depth.get(), n);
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
  uint32_t start;
  uint32_t goal;
  Index3 goal_xyz;
  uint32_t max_expansions;  // 0 = none
  const AstarBudget* budget;
};

inline double octile(int dx, int dy, int dz) noexcept {
  int a = std::abs(dx), b = std::abs(dy), c = std::abs(dz);
  // sort so that a <= b <= c
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return a * kSqrt3 + (b - a) * kSqrt2 + (c - b);
}

}  // namespace

namespace {

// The search proper, templated on the dimension so that 2D runs the 8-move loop. Nodes is
// deduced (it is private to AstarStage).
template <int D, class NodesT>
AstarResult search(NodesT& nodes, const Query& q, PathView& path,
                          uint32_t (&off)[26]) noexcept {
  constexpr int kDirs = D == 2 ? 8 : 26;
  const GridShape s = q.shape;
  const uint32_t nx = static_cast<uint32_t>(s.nx);
  const uint32_t ny = static_cast<uint32_t>(s.ny);
  const int64_t plane = int64_t{s.nx} * s.ny;
  // Offsets as uint32: n + off wraps modulo 2^32 to the right index for in-grid moves.
  for (int d = 0; d < kDirs; ++d) {
    const Dir& dir = kDirTable.dirs[static_cast<std::size_t>(d)];
    off[d] = static_cast<uint32_t>(dir.dz * plane + int64_t{dir.dy} * s.nx + dir.dx);
  }
  uint32_t block_off[27];
  for (int bz = -1; bz <= 1; ++bz) {
    for (int by = -1; by <= 1; ++by) {
      for (int bx = -1; bx <= 1; ++bx) {
        block_off[(bz + 1) * 9 + (by + 1) * 3 + (bx + 1)] =
            static_cast<uint32_t>(bz * plane + int64_t{by} * s.nx + bx);
      }
    }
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
  uint32_t* depth = nodes.depth.get();  // null when epsilon == 0
  const uint32_t stamp_hi = nodes.stamp << kDirBits;

  const Index3 st = s.unindex(q.start);
  // N of Pohl's weighting: steps of an octile path, the largest coordinate difference.
  const int n_steps = std::max({std::abs(goal.x - st.x), std::abs(goal.y - st.y),
                                std::abs(goal.z - st.z)});
  const double inv_n = n_steps > 0 ? 1.0 / n_steps : 0.0;
  auto h_of = [&](int x, int y, int z) noexcept {
    return octile(goal.x - x, goal.y - y, D == 2 ? 0 : goal.z - z);
  };
  auto hweight = [&](uint32_t dep) noexcept {
    if (eps == 0.0 || dep >= static_cast<uint32_t>(n_steps)) return 1.0;
    return 1.0 + eps * (1.0 - static_cast<double>(dep) * inv_n);
  };

  const double h_start = h_of(st.x, st.y, st.z);
  node[q.start].g = 0.0;
  node[q.start].meta = stamp_hi | kNoParent;
  if (depth != nullptr) depth[q.start] = 0;
  nodes.push(HeapEntry{make_key(hweight(0) * h_start), static_cast<float>(h_start), q.start});

  uint32_t best_node = q.start;
  double best_h = h_start;
  uint32_t expansions = 0;
  const AstarBudget& budget = *q.budget;
  AstarStatus status = AstarStatus::kNoPath;
  uint32_t target = q.start;

  while (nodes.heap_size > 0) {
    if ((q.max_expansions != 0 && expansions >= q.max_expansions) ||
        (budget.deadline_ns != 0 && (expansions & 63u) == 0 &&
         budget.now_ns() >= budget.deadline_ns)) {
      status = AstarStatus::kPartial;
      target = best_node;
      break;
    }
    const HeapEntry top = nodes.pop();
    const uint32_t n = top.node;
    node[n].heap_pos = kClosed;
    if (n == q.goal) {
      status = AstarStatus::kFound;
      target = n;
      break;
    }
    ++expansions;
    const uint32_t row = n / nx;
    const int x = static_cast<int>(n % nx);
    const int y = static_cast<int>(row % ny);
    const int z = static_cast<int>(row / ny);
    const double hn = h_of(x, y, z);
    if (hn < best_h) {
      best_h = hn;
      best_node = n;
    }

    // Traversability of the 3x3(x3) block around n, one bit per voxel.
    uint32_t mask = 0;
    const bool interior = x > 0 && y > 0 && x + 1 < s.nx && y + 1 < s.ny &&
                          (D == 2 || (z > 0 && z + 1 < s.nz));
    constexpr int kZlo = D == 2 ? 0 : -1;
    constexpr int kZhi = D == 2 ? 0 : 1;
    if (interior) {
      for (int bz = kZlo; bz <= kZhi; ++bz) {
        for (int b = (bz + 1) * 9; b < (bz + 2) * 9; ++b) {
          if (esdf[n + block_off[b]] > radius_f) mask |= 1u << b;
        }
      }
    } else {
      for (int bz = kZlo; bz <= kZhi; ++bz) {
        if (z + bz < 0 || z + bz >= s.nz) continue;
        for (int by = -1; by <= 1; ++by) {
          if (y + by < 0 || y + by >= s.ny) continue;
          for (int bx = -1; bx <= 1; ++bx) {
            if (x + bx < 0 || x + bx >= s.nx) continue;
            const int b = (bz + 1) * 9 + (by + 1) * 3 + (bx + 1);
            if (esdf[n + block_off[b]] > radius_f) mask |= 1u << b;
          }
        }
      }
    }

    const double gn = node[n].g;
    const uint32_t child_depth = depth != nullptr ? depth[n] + 1 : 0;
    const double hw = hweight(child_depth);
    for (int d = 0; d < kDirs; ++d) {
      const Dir& dir = kDirTable.dirs[static_cast<std::size_t>(d)];
      if ((mask & dir.box) != dir.box) continue;
      const uint32_t nb = n + off[d];
      Node& nbn = node[nb];
      const bool seen = (nbn.meta & ~kDirMask) == stamp_hi;
      if (seen && nbn.heap_pos == kClosed) continue;
      double cost = kStepLength[dir.kind];
      if (weight > 0.0) {
        const double clearance = static_cast<double>(esdf[nb]);
        if (clearance < ref) {
          const double t = (ref - clearance) / ref;
          cost += weight * t * t;
        }
      }
      const double g_new = gn + cost;
      if (seen && !(g_new < nbn.g)) continue;
      nbn.g = g_new;
      nbn.meta = stamp_hi | static_cast<uint32_t>(d);
      if (depth != nullptr) depth[nb] = child_depth;
      const double h = h_of(x + dir.dx, y + dir.dy, z + dir.dz);
      const HeapEntry e{make_key(g_new + hw * h), static_cast<float>(h), nb};
      if (seen) {
        nodes.update(nbn.heap_pos, e);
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
    cur -= off[d];
    ++count;
  }
  result.cost = node[target].g;
  result.length = kinds[1] + kinds[2] * kSqrt2 + kinds[3] * kSqrt3;
  if (count > path.capacity) {
    result.status = AstarStatus::kPathTooLong;
    return result;
  }
  uint32_t cur = target;
  for (uint32_t i = count; i-- > 0;) {
    path.voxels[i] = s.unindex(cur);
    if (i > 0) cur -= off[node[cur].meta & kDirMask];
  }
  path.count = count;
  return result;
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
  if (nodes.stamp == kMaxStamp) {
    // Once every 134 M queries: forget all stamps so that they can be reused.
    std::memset(static_cast<void*>(nodes.node.get()), 0, nodes.capacity * sizeof(Node));
    nodes.stamp = 0;
  }
  ++nodes.stamp;
  nodes.heap_size = 0;

  Query q{esdf_m.data,
          shape,
          radius,
          config_.epsilon,
          config_.obstacle_weight,
          config_.clearance_ref_m,
          static_cast<uint32_t>(shape.index(start)),
          static_cast<uint32_t>(shape.index(goal)),
          goal,
          budget.max_expansions != 0 ? budget.max_expansions : config_.max_expansions,
          &budget};
  uint32_t off[26];
  AstarResult r = shape.nz == 1 ? search<2>(nodes, q, path, off) : search<3>(nodes, q, path, off);
  r.goal = goal;
  if (moved && r.status == AstarStatus::kFound) r.status = AstarStatus::kGoalMoved;
  return r;
}

}  // namespace adit
