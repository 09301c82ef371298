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

}  // namespace adit::sim
