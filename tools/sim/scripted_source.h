#pragma once
// ScriptedSource: the frame source of `adit run` (issue 2). A seeded mine world, a
// vehicle flying the main tunnel's centreline at constant speed, and at any time t the
// three inputs of the pipeline: the local-map frame cut from the ground truth, the 2D
// scan at the vehicle, and the vehicle's pose. Everything is allocated in create();
// next() is noexcept and allocation-free.
// Thread-safety: one thread calls next() (it owns the cutter's scratch and the noise RNG).
#include <cstdint>

#include "memory/expected.h"
#include "memory/grid.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"
#include "memory/voxel_frame.h"
#include "tools/sim/frame_cutter.h"
#include "tools/sim/mine_world.h"
#include "tools/sim/route_follower.h"
#include "tools/sim/scanner.h"

namespace adit::sim {

struct ScriptedSourceConfig {
  double resolution_m = 0.1;        // frame voxel edge: 0.1 (50^3) or 0.05 (100^3)
  double frame_size_m = 5.0;        // frame cube edge
  uint64_t seed = 1;                // world seed (overrides mine.seed)
  MineKind world = MineKind::kSmall;  // overrides mine.kind
  double speed_mps = 2.0;           // along the route
  MineWorldConfig mine{};           // the rest of the world's geometry
  ScannerConfig scanner{};          // 1440 beams, 240 deg, 20 m, no noise by default
};

class ScriptedSource {
 public:
  // Builds the world (a few hundred ms for subt), the route, scanner and cutter.
  // Errors from any of them, naming the field and value.
  static Expected<ScriptedSource> create(const ScriptedSourceConfig& config);

  // The frame at time t_s (seconds since start). Returns false, writing nothing, when
  // `occupancy` is not frame_shape(), t_s is not finite, or t_s is past duration_s().
  bool next(double t_s, GridView<uint8_t> occupancy, VoxelFrame& frame, LaserScan& scan,
            Pose& pose) noexcept;

  // The vehicle's pose and its scan at t_s only (no frame): what a real vehicle gives the
  // pipeline, whose mapping stage builds the frames. False past the route's end.
  bool sample(double t_s, LaserScan& scan, Pose& pose) noexcept;
  GridShape frame_shape() const noexcept { return cutter_.shape(); }
  double duration_s() const noexcept { return route_.duration_s(); }
  const MineWorld& mine() const noexcept { return mine_; }
  const World& world() const noexcept { return mine_.world; }
  const RouteFollower& route() const noexcept { return route_; }
  const ScriptedSourceConfig& config() const noexcept { return config_; }

 private:
  ScriptedSource(const ScriptedSourceConfig& c, MineWorld m, RouteFollower r, Scanner s,
                 FrameCutter f)
      : config_(c), mine_(std::move(m)), route_(std::move(r)), scanner_(std::move(s)),
        cutter_(std::move(f)) {}
  ScriptedSourceConfig config_;
  MineWorld mine_;
  RouteFollower route_;
  Scanner scanner_;
  FrameCutter cutter_;
};

}  // namespace adit::sim
