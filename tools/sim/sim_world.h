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

// Errors from the generator or loader, naming the field or file.
Expected<World> build_world(const SimWorldConfig& config);

}  // namespace adit::sim
