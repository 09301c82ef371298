#pragma once
// ROS map_server maps: a YAML file (image, resolution, origin, negate, occupied_thresh,
// free_thresh, optional mode) and its image (binary PGM P5, or PNG through libpng).
// Trinary rule: p = (255 - v) / 255 (negate 0) or v / 255 (negate 1); p > occupied_thresh
// -> 100, p < free_thresh -> 0, else unknown 255. Row 0 of the image is the top; the grid
// is stored with y growing upward (cell (i, j) = image row H - 1 - j), as OccupancyGrid.
// mode scale: alpha < 255 -> unknown, in between round(99 (p - free) / (occ - free)).
// mode raw: the grey value itself; a value in 101..254 is an error naming the pixel.
// Colour: the R, G, B average in double; trinary mode averages alpha in too (nav2 map_io;
// details in map_server.cpp). Errors name the file, the
// line and key (unknown keys are rejected), or the pixel. A non-zero origin yaw is rejected:
// adit grids are axis-aligned. Start-up only (allocates, reads files).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "memory/grid_shape.h"

namespace adit {

struct OccupancyMap2D {
  GridShape shape{};                 // nz == 1
  double resolution_m = 0.05;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // outer corner of cell (0, 0)
  std::vector<uint8_t> occupancy;    // 0-100, 255 unknown
};

Expected<OccupancyMap2D> load_map_server(const std::string& yaml_path);

}  // namespace adit
