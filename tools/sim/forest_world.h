#pragma once
// Procedural forest world (the paper's forest simulation): a fenced rectangle of open
// ground with tree trunks of varied diameter (discs of rock), at least a minimum gap
// apart so the vehicle can pass between any two. Seeded; identical for a seed. The start
// is at the middle of the west edge facing east, kept clear of trunks.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "tools/sim/world.h"

namespace adit::sim {

struct ForestWorldConfig {
  uint64_t seed = 1;
  double size_x_m = 40.0;             // 10..200
  double size_y_m = 40.0;             // 10..200
  double density_per_100m2 = 4.0;     // trunks per 100 m^2 (attempted), 0..20
  double min_trunk_diameter_m = 0.2;  // 0.1..max
  double max_trunk_diameter_m = 0.8;  // <= 2
  double min_gap_m = 1.2;             // free distance between trunk surfaces, 0.5..10
  double height_m = 3.0;              // free band [0, height), 1..10
  double resolution_m = 0.05;
};

struct ForestWorld {
  World world;
  std::vector<Eigen::Vector3d> trunks_m;  // (x, y, diameter)
};

// Errors name the field and value.
Expected<ForestWorld> build_forest_world(const ForestWorldConfig& config);

}  // namespace adit::sim
