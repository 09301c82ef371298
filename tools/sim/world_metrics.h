#pragma once
// Ground-truth measurements for the closed loop (issue 5): how close the vehicle is to
// rock (collisions, min clearance) and which free space is reachable from the start
// (the denominator of explored_fraction). They read the World only.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tools/sim/world.h"

namespace adit::sim {

// Distance (metres) from point p to the nearest rock: the nearest rock cell's square in
// the plane (cells within max_m searched), and the floor and ceiling of p's own cell
// vertically. 0 when p is in rock; max_m when nothing is nearer. noexcept, no allocation;
// cost ~ (2 max_m / resolution)^2 cell reads.
double clearance_m(const World& world, const Eigen::Vector3d& p, double max_m) noexcept;

// Free cells 4-connected to the cell of `from` (1 = reachable), x fastest, size nx * ny.
// Empty when `from` is in rock or outside. Allocates (start-up / end-of-run use only).
std::vector<uint8_t> reachable_cells(const World& world, const Eigen::Vector2d& from);

}  // namespace adit::sim
