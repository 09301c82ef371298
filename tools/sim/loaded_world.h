#pragma once
// Worlds from map files (issue 5): a ROS map_server map (.yaml + image) or a Moving AI
// 2D map (.map) becomes a 2.5D World: cells above the occupancy threshold (and unknown
// cells, by default) are rock, the others free with one band [floor_m, ceiling_m).
// The start pose is the config's, or else the free cell farthest from rock (chessboard
// distance), facing +x. 3D .3dmap worlds are not supported (World is 2.5D).
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/pose.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct LoadedWorldConfig {
  int occupied_above = 50;            // occupancy 0-100 above this is rock
  bool unknown_is_rock = true;        // 255 (unknown) cells
  double floor_m = 0.0;               // band of free cells
  double ceiling_m = 2.5;
  double movingai_resolution_m = 0.1; // a .map has no resolution of its own
  bool use_start = false;             // true: `start` below, else automatic
  Pose start{};
};

// occupancy: nx * ny values (x fastest), 0-100 or 255. Errors: bad shape/resolution,
// band, a value in 101..254 (with its cell), no free cell, a given start in rock.
Expected<World> world_from_occupancy(const uint8_t* occupancy, int32_t nx, int32_t ny,
                                     double resolution_m, Eigen::Vector2d origin_m,
                                     const LoadedWorldConfig& config);

// By extension: .yaml (map_server), .map (Moving AI). Errors name the file.
Expected<World> load_world(const std::string& path, const LoadedWorldConfig& config);

}  // namespace adit::sim
