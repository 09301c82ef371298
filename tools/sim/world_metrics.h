#pragma once
// Ground-truth measurements for the closed loop (issue 5): how close the vehicle is to
// rock (collisions, min clearance) and which free space is reachable from the start
// (the denominator of explored_fraction). They read the World only.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "memory/expected.h"
#include "tools/sim/world.h"

namespace adit::sim {

// Distance (metres) from point p to the nearest rock: the nearest rock cell's square in
// the plane (cells within max_m searched), and the floor and ceiling of p's own cell
// vertically. 0 when p is in rock; max_m when nothing is nearer. noexcept, no allocation;
// cost ~ (2 max_m / resolution)^2 cell reads.
double clearance_m(const World& world, const Eigen::Vector3d& p, double max_m) noexcept;

// Distance (metres) from the plane point p to the nearest rock cell's square (outside the
// grid is rock), ignoring the bands; max_m when nothing is nearer, 0 when p is in rock.
// noexcept, no allocation; cost ~ (2 max_m / resolution)^2 cell reads.
double planar_clearance_m(const World& world, const Eigen::Vector2d& p, double max_m) noexcept;

// Whether a vehicle that keeps radius_m off every wall (A*'s astar.robot_radius_m) can
// fly from `start` at all: the map at least 2 radius_m across both ways, and a free disc
// of radius_m around the start. The error says which fails, with the figures.
Status check_flyable(const World& world, const Eigen::Vector2d& start, double radius_m);

// Free cells 4-connected to the cell of `from` (1 = reachable), x fastest, size nx * ny.
// Empty when `from` is in rock or outside. Allocates (start-up / end-of-run use only).
std::vector<uint8_t> reachable_cells(const World& world, const Eigen::Vector2d& from);

// The denominator of explored_fraction (issue 16): the free space the vehicle could ever
// see. Cells whose centre keeps disc_radius_m off rock (planar_clearance_m) and are
// 4-connected through such cells to the cell of `from` are where the vehicle's disc can
// go; from a sample of them (the first of each 1 m x 1 m block met in that flood) 720 rays
// out to range_m mark the free cells in sight, stopping at rock. Result: 1 = disc-reachable
// or seen from such a sample, x fastest, size nx * ny; empty when `from` is in rock.
// Sampled, so a pocket seen only from between two samples is left out (the fraction errs
// towards 1, never above it). Allocates (start-up use only).
std::vector<uint8_t> seeable_cells(const World& world, const Eigen::Vector2d& from, double disc_radius_m,
                                   double range_m);

}  // namespace adit::sim
