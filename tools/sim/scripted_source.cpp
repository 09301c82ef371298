#include "tools/sim/scripted_source.h"

#include <cmath>

namespace adit::sim {

Expected<ScriptedSource> ScriptedSource::create(const ScriptedSourceConfig& config) {
  MineWorldConfig mc = config.mine;
  mc.seed = config.seed;
  mc.kind = config.world;
  Expected<MineWorld> mine = build_mine_world(mc);
  if (!mine) return mine.error();
  Expected<RouteFollower> route = RouteFollower::create(mine->route_m, config.speed_mps);
  if (!route) return route.error();
  Expected<Scanner> scanner = Scanner::create(config.scanner);
  if (!scanner) return scanner.error();
  Expected<FrameCutter> cutter =
      FrameCutter::create(FrameCutConfig{config.resolution_m, config.frame_size_m});
  if (!cutter) return cutter.error();
  return ScriptedSource(config, std::move(*mine), std::move(*route), std::move(*scanner),
                        std::move(*cutter));
}

bool ScriptedSource::next(double t_s, GridView<uint8_t> occupancy, VoxelFrame& frame,
                          LaserScan& scan, Pose& pose) noexcept {
  if (!std::isfinite(t_s) || t_s > route_.duration_s()) return false;
  if (occupancy.shape != cutter_.shape() || occupancy.data == nullptr) return false;
  const Pose p = route_.sample(t_s);
  if (cutter_.cut(mine_.world, p.position_m, occupancy, frame) != FrameCutStatus::kOk) {
    return false;
  }
  scanner_.scan(mine_.world, p, scan);
  pose = p;
  return true;
}

bool ScriptedSource::sample(double t_s, LaserScan& scan, Pose& pose) noexcept {
  if (!std::isfinite(t_s) || t_s > route_.duration_s()) return false;
  const Pose p = route_.sample(t_s);
  scanner_.scan(mine_.world, p, scan);
  pose = p;
  return true;
}

}  // namespace adit::sim
