#pragma once
// Pictures of an exploration (issue 5's --picture and `adit replay`): the scan-built map
// (free white, occupied black, unknown grey, shaded by probability), cropped to its known
// part, with the trajectory, the end-points chosen, the dead ends and where each one sent
// the vehicle, the collisions and the start drawn on top, a legend of the marks used (top
// left) and a scale bar (bottom left), as an RGB PNG through libpng (platform/image_io).
// Tool use: allocates and writes a file.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "stages/occupancy_map.h"

namespace adit::sim {

struct PictureMarks {
  std::vector<Eigen::Vector2d> trajectory_m;  // drawn as a blue polyline
  std::vector<Eigen::Vector2d> endpoints_m;   // green dots
  std::vector<Eigen::Vector2d> dead_ends_m;   // red crosses
  std::vector<Eigen::Vector2d> collisions_m;  // magenta rings: where a contact began
  // Orange lines from a dead end to the target the explorer chose there (a frontier, or
  // home), with a diamond on the target.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> choices_m;
  Eigen::Vector2d start_m = Eigen::Vector2d::Constant(std::nan(""));  // orange square if set
};

struct PictureConfig {
  double margin_m = 1.0;        // around the known part of the map
  int32_t max_side_px = 4000;   // larger maps are shrunk by a whole factor (min of block)
};

// Errors: empty map (nothing known), bad config, or the PNG write's own error (names the file).
Status write_map_picture(const std::string& path, const OccupancyMap& map,
                         const PictureMarks& marks, const PictureConfig& config = {});

}  // namespace adit::sim
