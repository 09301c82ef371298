#pragma once
// One entry point for every world of the simulator (issue 5's `--world subt|office|
// forest|FILE`): builds the ground truth and its start pose from a kind and a seed.
#include <cstdint>
#include <string>

#include "memory/expected.h"
#include "tools/sim/forest_world.h"
#include "tools/sim/loaded_world.h"
#include "tools/sim/mine_world.h"
#include "tools/sim/office_world.h"
#include "tools/sim/world.h"

namespace adit::sim {

enum class WorldKind : uint8_t { kSmallMine, kSubt, kOffice, kForest, kFile };

struct SimWorldConfig {
  WorldKind kind = WorldKind::kSmallMine;
  uint64_t seed = 1;          // overrides the seeds of the per-kind configs
  std::string path;           // kFile: .yaml (map_server) or .map (Moving AI)
  MineWorldConfig mine{};     // kSmallMine, kSubt (kind is set from `kind`)
  OfficeWorldConfig office{};
  ForestWorldConfig forest{};
  LoadedWorldConfig loaded{};
};

// "small", "subt", "office", "forest", anything else is a file path.
SimWorldConfig world_config_from_name(const std::string& name, uint64_t seed);
const char* world_kind_name(WorldKind kind) noexcept;

// A map file has no seed of its own, so the seed turns its start: seed s faces
// (s - 1) * 137.5 degrees (the golden angle, so no two seeds of 1..100 face the same way;
// 1..5 face 0, 137.5, 275, 52.5, 190) counter-clockwise from the map's start heading. What
// the 240-degree scanner first sees, and what lies in its blind sector behind, differ by
// seed. Radians in [0, 2 pi); 0 for seeds 0 and 1.
double map_start_turn_rad(uint64_t seed) noexcept;

// Errors from the generator or loader, naming the field or file. A map file's start is
// turned by map_start_turn_rad(seed).
Expected<World> build_world(const SimWorldConfig& config);

}  // namespace adit::sim
