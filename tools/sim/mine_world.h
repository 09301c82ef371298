#pragma once
// Procedural, seeded mine worlds (the paper's subterranean test): tunnels along a graph of
// centreline polylines, each segment a capsule of its own width (1.2-4 m) and height
// (1-3 m; floor at 0, ceiling = height). The same config and seed give the same world,
// bit for bit, on every platform (the generator uses its own SplitMix64, not <random>).
//
//   kSmall (the default of `adit run`): a ~80 m main tunnel with two bends and a four-way
//     junction whose two cross arms are dead-end branches (one of them bent); 110 m total,
//     explored and flown home in about 90 s.
//   kSubt: ~800 m: a meandering main tunnel with bends, three four-way junctions with
//     dead-end arms, a fork with one branch blocked by a rock plug, and a room of pillars.
// total_length_m scales the whole layout (0 = the kind's nominal length).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "tools/sim/world.h"

namespace adit::sim {

enum class MineKind : uint8_t { kSmall, kSubt };

struct MineWorldConfig {
  uint64_t seed = 1;
  MineKind kind = MineKind::kSmall;
  double total_length_m = 0.0;     // sum of all tunnel centrelines; 0 = nominal (110 / 800)
  double resolution_m = 0.05;      // ground-truth cell edge
  double min_width_m = 1.2;        // tunnel width range, per segment
  double max_width_m = 4.0;
  double min_height_m = 1.0;       // tunnel height range, per segment (floor at 0)
  double max_height_m = 3.0;
  double flight_height_m = 1.0;    // route height, lowered to half the local tunnel height
  double jitter_m = 2.0;           // random displacement of layout vertices
};

// One tunnel: a centreline polyline; segment i joins points i and i+1.
struct Tunnel {
  std::vector<Eigen::Vector2d> centreline_m;
  std::vector<double> width_m;   // per segment
  std::vector<double> height_m;  // per segment
};

struct MineFeatures {
  std::vector<Eigen::Vector2d> four_way_junctions_m;  // centre of each crossing
  std::vector<Eigen::Vector2d> dead_ends_m;           // last centreline point of a closed tunnel
  std::vector<Eigen::Vector2d> dead_end_dirs;         // unit direction into the dead end
  std::vector<Eigen::Vector2d> bends_m;               // centreline vertices turning > 20 deg
  std::vector<Eigen::Vector2d> blocked_plugs_m;       // centre of each rock plug in a fork branch
  std::vector<Eigen::Vector2d> pillars_m;             // centre of each pillar
};

struct MineWorld {
  World world;
  std::vector<Tunnel> tunnels;               // tunnels[0] is the main tunnel
  std::vector<Eigen::Vector3d> route_m;      // main-tunnel centreline at flight height
  MineFeatures features;
  double total_length_m = 0.0;               // sum of all centreline lengths
  double route_length_m = 0.0;
};

// Errors name the field and value: seed any; total_length_m 0 or in [50, 5000]; ranges
// with 0.3 <= min <= max (widths <= 10 m, heights in [0.5, 10] m); resolution in
// [0.01, 0.5] m; flight_height_m > 0; jitter_m in [0, 5].
Expected<MineWorld> build_mine_world(const MineWorldConfig& config);

}  // namespace adit::sim
