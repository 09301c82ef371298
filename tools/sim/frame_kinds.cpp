// Frame kinds: geometry in metres relative to the cube's centre where the kind is a shape
// (tunnels, shaft, junction, forest), in voxels where it must be exact at every resolution
// (office walls one voxel thick, blob radius, i.i.d. clutter).
#include "tools/sim/frame_kinds.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "tools/sim/split_mix64.h"

namespace adit::sim {
namespace {

constexpr std::array<FrameKind, kFrameKindCount> kKinds = {
    FrameKind::kTunnelX, FrameKind::kTunnelY,  FrameKind::kTunnelZ,  FrameKind::kShaft,
    FrameKind::kJunction, FrameKind::kForest,  FrameKind::kOffice,   FrameKind::kBlobs1,
    FrameKind::kBlobs10, FrameKind::kBlobs40,  FrameKind::kRandom5,  FrameKind::kRandom20,
    FrameKind::kRandom50, FrameKind::kAllFree, FrameKind::kAllOccupied};

constexpr const char* kNames[kFrameKindCount] = {
    "tunnel_x", "tunnel_y", "tunnel_z", "shaft",    "junction", "forest",   "office",
    "blobs1",   "blobs10",  "blobs40",  "random5",  "random20", "random50", "all_free",
    "all_occupied"};

std::size_t voxels(int n) {
  const std::size_t s = static_cast<std::size_t>(n);
  return s * s * s;
}

// Voxel (ix, iy, iz) free when is_free(x, y, z) at its centre (metres from the cube's centre).
template <class IsFree>
std::vector<uint8_t> shape_frame(int n, IsFree is_free) {
  return cube_frame(n, kFrameKindSideM, is_free);
}

// The bench tunnel with its axis along a: 2 m high (b), 2.4 m wide (c), a branch to +c.
bool tunnel_free(double a, double c, double b) {
  const bool in_height = b > -0.8 && b < 1.2;
  const bool tunnel = c > -1.0 && c < 1.4;
  const bool branch = a > 0.4 && a < 2.4 && c > 0.2;
  return in_height && (tunnel || branch);
}

std::vector<uint8_t> forest(int n, uint64_t seed) {
  SplitMix64 rng(seed ^ 0xF0E5700000000001ULL);
  struct Trunk {
    double x, y, r;
  };
  // About one trunk per 1.5 m^2 over a margin around the cube, so the edges see trunks too.
  constexpr int kTrunks = 24;
  std::array<Trunk, kTrunks> trunks{};
  for (Trunk& t : trunks) t = {rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), rng.uniform(0.1, 0.3)};
  return shape_frame(n, [&](double x, double y, double z) {
    if (z < -1.5) return false;  // ground
    for (const Trunk& t : trunks) {
      if ((x - t.x) * (x - t.x) + (y - t.y) * (y - t.y) < t.r * t.r) return false;
    }
    return true;
  });
}

std::vector<uint8_t> office(int n, uint64_t seed) {
  SplitMix64 rng(seed ^ 0x0FF1CE0000000002ULL);
  const double res = kFrameKindSideM / n;
  const int period = std::max(4, static_cast<int>(std::lround(1.6 / res)));   // room pitch
  const int door = std::max(1, static_cast<int>(std::lround(0.8 / res)));     // door width
  const int door_h = std::max(1, static_cast<int>(std::lround(2.0 / res)));   // above the floor
  const int phase_x = static_cast<int>(rng.next() % static_cast<uint64_t>(period));
  const int phase_y = static_cast<int>(rng.next() % static_cast<uint64_t>(period));
  std::vector<uint8_t> occ(voxels(n));
  std::size_t i = 0;
  for (int iz = 0; iz < n; ++iz) {
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix, ++i) {
        const int px = (ix + phase_x) % period;
        const int py = (iy + phase_y) % period;
        const bool slab = iz == 0 || iz == n - 1;
        const bool in_door_height = iz >= 1 && iz <= door_h;
        // A wall across x (plane px == 0) has its door where py is in [period/3, +door).
        const bool wall_x = px == 0 && !(in_door_height && py >= period / 3 && py < period / 3 + door);
        const bool wall_y = py == 0 && !(in_door_height && px >= period / 3 && px < period / 3 + door);
        occ[i] = slab || wall_x || wall_y ? 1 : 0;
      }
    }
  }
  return occ;
}

// Bernoulli(p) from the top 53 bits.
bool draw(SplitMix64& rng, double p) { return rng.uniform(0.0, 1.0) < p; }

std::vector<uint8_t> iid(int n, double fraction, uint64_t seed) {
  SplitMix64 rng(seed ^ 0x11D0000000000003ULL);
  std::vector<uint8_t> occ(voxels(n));
  for (uint8_t& v : occ) v = draw(rng, fraction) ? 1 : 0;
  return occ;
}

// Seeds dilated by a ball of radius 2 voxels (33 voxels): the seed density that gives
// `fraction` occupied on average is 1 - (1 - fraction)^(1/33).
std::vector<uint8_t> blobs(int n, double fraction, uint64_t seed) {
  SplitMix64 rng(seed ^ 0xB10B000000000004ULL);
  constexpr int kR = 2;
  const double p = 1.0 - std::pow(1.0 - fraction, 1.0 / 33.0);
  std::vector<uint8_t> occ(voxels(n));
  const std::size_t sn = static_cast<std::size_t>(n);
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        if (!draw(rng, p)) continue;
        for (int dz = -kR; dz <= kR; ++dz) {
          for (int dy = -kR; dy <= kR; ++dy) {
            for (int dx = -kR; dx <= kR; ++dx) {
              const int bx = x + dx, by = y + dy, bz = z + dz;
              if (dx * dx + dy * dy + dz * dz > kR * kR) continue;
              if (bx < 0 || by < 0 || bz < 0 || bx >= n || by >= n || bz >= n) continue;
              occ[(static_cast<std::size_t>(bz) * sn + static_cast<std::size_t>(by)) * sn +
                  static_cast<std::size_t>(bx)] = 1;
            }
          }
        }
      }
    }
  }
  return occ;
}

}  // namespace

const FrameKind* all_frame_kinds() noexcept { return kKinds.data(); }

const char* frame_kind_name(FrameKind kind) noexcept {
  const auto i = static_cast<std::size_t>(kind);
  return i < kKinds.size() ? kNames[i] : "unknown";
}

bool parse_frame_kind(const std::string& name, FrameKind* kind) noexcept {
  for (std::size_t i = 0; i < kKinds.size(); ++i) {
    if (name == kNames[i]) {
      *kind = kKinds[i];
      return true;
    }
  }
  return false;
}

std::vector<uint8_t> make_kind_frame(FrameKind kind, int n, uint64_t seed) {
  if (n < 1) return {};
  switch (kind) {
    case FrameKind::kTunnelX:
      return shape_frame(n, [](double x, double y, double z) { return tunnel_free(x, y, z); });
    case FrameKind::kTunnelY:
      return shape_frame(n, [](double x, double y, double z) { return tunnel_free(y, x, z); });
    case FrameKind::kTunnelZ:
      return shape_frame(n, [](double x, double y, double z) { return tunnel_free(z, y, x); });
    case FrameKind::kShaft:
      return shape_frame(n, [](double x, double y, double) {
        return (x - 0.1) * (x - 0.1) + (y + 0.15) * (y + 0.15) < 1.2 * 1.2;
      });
    case FrameKind::kJunction:
      return shape_frame(n, [](double x, double y, double z) {
        const bool in_height = z > -0.8 && z < 1.2;
        const bool along_x = y > -1.0 && y < 1.4;
        const bool along_y = x > -1.1 && x < 0.9;
        const bool shaft = (x + 0.1) * (x + 0.1) + (y - 0.2) * (y - 0.2) < 0.8 * 0.8 && z >= 1.2;
        return (in_height && (along_x || along_y)) || shaft;
      });
    case FrameKind::kForest: return forest(n, seed);
    case FrameKind::kOffice: return office(n, seed);
    case FrameKind::kBlobs1: return blobs(n, 0.01, seed);
    case FrameKind::kBlobs10: return blobs(n, 0.10, seed);
    case FrameKind::kBlobs40: return blobs(n, 0.40, seed);
    case FrameKind::kRandom5: return iid(n, 0.05, seed);
    case FrameKind::kRandom20: return iid(n, 0.20, seed);
    case FrameKind::kRandom50: return iid(n, 0.50, seed);
    case FrameKind::kAllFree: return std::vector<uint8_t>(voxels(n), 0);
    case FrameKind::kAllOccupied: return std::vector<uint8_t>(voxels(n), 1);
  }
  return {};
}

}  // namespace adit::sim
