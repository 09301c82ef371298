#pragma once
// Procedural office world (the paper's office simulation): a straight corridor with rooms
// on both sides, each room opening on the corridor by one door. Walls are rock, floor at
// 0, one ceiling height. Seeded: room widths, door positions and a few closed rooms vary;
// identical for a seed. The start pose is at the corridor's west end, facing east.
#include <cstdint>

#include "memory/expected.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct OfficeWorldConfig {
  uint64_t seed = 1;
  double length_m = 40.0;           // corridor length (x), 10..200
  double corridor_width_m = 2.0;    // 1.2..4
  double room_depth_m = 5.0;        // rooms on each side (y), 2..15
  double min_room_width_m = 4.0;    // along x, 2..min(15, max)
  double max_room_width_m = 7.0;
  double door_width_m = 1.0;        // 0.6..min room width - 2 * wall
  double wall_thickness_m = 0.2;    // >= 2 cells
  double height_m = 2.5;            // ceiling, 1..10
  double resolution_m = 0.05;
};

// Errors name the field and value.
Expected<World> build_office_world(const OfficeWorldConfig& config);

}  // namespace adit::sim
