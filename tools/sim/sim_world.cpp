#include "tools/sim/sim_world.h"

namespace adit::sim {

SimWorldConfig world_config_from_name(const std::string& name, uint64_t seed) {
  SimWorldConfig c;
  c.seed = seed;
  if (name == "small") {
    c.kind = WorldKind::kSmallMine;
  } else if (name == "subt") {
    c.kind = WorldKind::kSubt;
  } else if (name == "office") {
    c.kind = WorldKind::kOffice;
  } else if (name == "forest") {
    c.kind = WorldKind::kForest;
  } else {
    c.kind = WorldKind::kFile;
    c.path = name;
  }
  return c;
}

const char* world_kind_name(WorldKind kind) noexcept {
  switch (kind) {
    case WorldKind::kSmallMine: return "small";
    case WorldKind::kSubt: return "subt";
    case WorldKind::kOffice: return "office";
    case WorldKind::kForest: return "forest";
    case WorldKind::kFile: return "file";
  }
  return "unknown";
}

Expected<World> build_world(const SimWorldConfig& c) {
  switch (c.kind) {
    case WorldKind::kSmallMine:
    case WorldKind::kSubt: {
      MineWorldConfig m = c.mine;
      m.seed = c.seed;
      m.kind = c.kind == WorldKind::kSubt ? MineKind::kSubt : MineKind::kSmall;
      Expected<MineWorld> mine = build_mine_world(m);
      if (!mine) return mine.error();
      return std::move(mine->world);
    }
    case WorldKind::kOffice: {
      OfficeWorldConfig o = c.office;
      o.seed = c.seed;
      return build_office_world(o);
    }
    case WorldKind::kForest: {
      ForestWorldConfig f = c.forest;
      f.seed = c.seed;
      Expected<ForestWorld> forest = build_forest_world(f);
      if (!forest) return forest.error();
      return std::move(forest->world);
    }
    case WorldKind::kFile:
      return load_world(c.path, c.loaded);
  }
  return make_error("world: unknown kind");
}

}  // namespace adit::sim
