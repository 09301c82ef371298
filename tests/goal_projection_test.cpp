// Goal projection: end-points inside the frame map to their voxel; outside, to the last
// in-frame voxel on the ray from the vehicle, checked against a brute-force ray march.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "stages/goal_projection.h"

namespace adit {
namespace {

VoxelFrame cube_frame(const Eigen::Vector3d& centre, double side_m, double res) {
  VoxelFrame f;
  const int n = static_cast<int>(std::lround(side_m / res));
  f.resolution_m = res;
  f.shape = GridShape{n, n, n};
  f.origin_m = centre - Eigen::Vector3d::Constant(0.5 * side_m);
  return f;
}

// Independent reference: march the ray in tiny steps and keep the last in-frame voxel.
Index3 march(const VoxelFrame& f, const Eigen::Vector3d& v, const Eigen::Vector3d& e) {
  Index3 last = f.voxel_of(v);
  const int steps = 20000;
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d p = v + (e - v) * (static_cast<double>(i) / steps);
    const Index3 q = f.voxel_of(p);
    if (!f.shape.contains(q)) break;
    last = q;
  }
  return last;
}

TEST(GoalProjection, InsideEndPointIsItsOwnVoxel) {
  const VoxelFrame f = cube_frame({10.0, -3.0, 1.5}, 5.0, 0.1);
  const Eigen::Vector3d vehicle(10.0, -3.0, 1.5);
  const GoalProjection g = project_goal(f, vehicle, Eigen::Vector2d(11.23, -4.01));
  EXPECT_EQ(g.status, GoalProjectionStatus::kInside);
  EXPECT_EQ(g.voxel, f.voxel_of(Eigen::Vector3d(11.23, -4.01, 1.5)));
  EXPECT_EQ(g.voxel.z, f.voxel_of(vehicle).z);  // the end-point takes the vehicle's height
}

TEST(GoalProjection, StraightAheadLeavesThroughTheFace) {
  const VoxelFrame f = cube_frame({0.0, 0.0, 0.0}, 5.0, 0.1);  // 50^3, x in [-2.5, 2.5)
  const GoalProjection g = project_goal(f, Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector2d(5.05, 0.05));
  ASSERT_EQ(g.status, GoalProjectionStatus::kProjected);
  EXPECT_EQ(g.voxel, (Index3{49, 25, 25}));
  const GoalProjection back =
      project_goal(f, Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector2d(-4.95, 0.05));
  ASSERT_EQ(back.status, GoalProjectionStatus::kProjected);
  EXPECT_EQ(back.voxel, (Index3{0, 25, 25}));
}

TEST(GoalProjection, RandomRaysMatchABruteForceMarch) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ang(-M_PI, M_PI), dist(0.1, 7.0);
  for (double res : {0.1, 0.05}) {
    const VoxelFrame f = cube_frame({3.0, 4.0, 1.0}, 5.0, res);
    int projected = 0;
    int exact = 0;
    for (int k = 0; k < 300; ++k) {
      const Eigen::Vector3d vehicle(3.0 + 2.0 * u(rng), 4.0 + 2.0 * u(rng), 1.0 + 2.0 * u(rng));
      const double a = ang(rng), r = dist(rng);
      const Eigen::Vector2d end(vehicle.x() + r * std::cos(a), vehicle.y() + r * std::sin(a));
      const GoalProjection g = project_goal(f, vehicle, end);
      const Eigen::Vector3d end3(end.x(), end.y(), vehicle.z());
      const Index3 expected = march(f, vehicle, end3);
      ASSERT_TRUE(f.shape.contains(g.voxel));
      if (g.status == GoalProjectionStatus::kProjected) ++projected;
      // The march can stop one voxel early when the ray grazes an edge between steps:
      // allow one voxel per axis, and require the exact answer almost always.
      EXPECT_LE(std::abs(g.voxel.x - expected.x), 1) << k;
      EXPECT_LE(std::abs(g.voxel.y - expected.y), 1) << k;
      EXPECT_EQ(g.voxel.z, expected.z) << k;
      if (g.voxel == expected) ++exact;
    }
    EXPECT_GT(projected, 50);
    EXPECT_GE(exact, 290);
  }
}

TEST(GoalProjection, VehicleOutsideAndBadInput) {
  const VoxelFrame f = cube_frame({0.0, 0.0, 0.0}, 5.0, 0.1);
  EXPECT_EQ(project_goal(f, Eigen::Vector3d(10.0, 0.0, 0.0), Eigen::Vector2d(20.0, 0.0)).status,
            GoalProjectionStatus::kVehicleOutside);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(project_goal(f, Eigen::Vector3d(nan, 0.0, 0.0), Eigen::Vector2d(1.0, 0.0)).status,
            GoalProjectionStatus::kBadInput);
  EXPECT_EQ(project_goal(f, Eigen::Vector3d::Zero(), Eigen::Vector2d(nan, 0.0)).status,
            GoalProjectionStatus::kBadInput);
  VoxelFrame bad = f;
  bad.resolution_m = 0.0;
  EXPECT_EQ(project_goal(bad, Eigen::Vector3d::Zero(), Eigen::Vector2d(1.0, 0.0)).status,
            GoalProjectionStatus::kBadInput);
  bad = f;
  bad.shape = GridShape{0, 0, 0};
  EXPECT_EQ(project_goal(bad, Eigen::Vector3d::Zero(), Eigen::Vector2d(1.0, 0.0)).status,
            GoalProjectionStatus::kBadInput);
}

}  // namespace
}  // namespace adit
