#include "tools/sim/sim_world.h"

#include <cmath>

namespace adit::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double map_start_turn_rad(uint64_t seed) noexcept {
  if (seed <= 1) return 0.0;
  constexpr double kGoldenAngleDeg = 137.5;
  const double turns = std::fmod(static_cast<double>(seed - 1) * kGoldenAngleDeg, 360.0);
  return turns * kPi / 180.0;
}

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
    case WorldKind::kFile: {
      Expected<World> world = load_world(c.path, c.loaded);
      if (!world) return world;
      const double turn_rad = map_start_turn_rad(c.seed);
      if (turn_rad != 0.0) {
        Pose start = world->start();
        start.yaw_rad = std::remainder(start.yaw_rad + turn_rad, 2.0 * kPi);
        world->set_start(start);
      }
      return world;
    }
  }
  return make_error("world: unknown kind");
}

}  // namespace adit::sim
