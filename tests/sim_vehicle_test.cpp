// Vehicle: speed and acceleration limits, path following to a stop, braking on an empty
// path, and the ground-truth collision rule.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tools/sim/mine_world.h"
#include "tools/sim/vehicle.h"
#include "tools/sim/world_metrics.h"

namespace adit::sim {
namespace {

TEST(SimVehicle, FollowsAPathWithinItsLimitsAndStopsAtTheEnd) {
  VehicleConfig c;
  Pose start;
  start.position_m = {0.0, 0.0, 1.0};
  auto v = Vehicle::create(c, start);
  ASSERT_TRUE(v);
  const std::vector<Eigen::Vector3d> path = {{0, 0, 1}, {10, 0, 1}, {10, 6, 1.5}};
  ASSERT_TRUE(v->set_path(path.data(), static_cast<uint32_t>(path.size())));
  const double dt = 0.01;
  Eigen::Vector3d last_v = Eigen::Vector3d::Zero();
  double max_speed = 0.0;
  for (int i = 0; i < 2000; ++i) {
    v->step(dt);
    const Eigen::Vector3d vel = v->state().velocity_mps;
    max_speed = std::max(max_speed, vel.norm());
    ASSERT_LE(vel.norm(), c.max_speed_mps + 1e-9);
    ASSERT_LE((vel - last_v).norm() / dt, c.max_accel_mps2 + 1e-6);
    last_v = vel;
  }
  EXPECT_GT(max_speed, 1.9);  // it does reach cruise speed on the 10 m leg
  EXPECT_LT((v->state().position_m - path.back()).norm(), 0.05);
  EXPECT_LT(v->state().velocity_mps.norm(), 0.05);
  EXPECT_NEAR(v->pose().yaw_rad, 3.14159265358979 / 2, 0.4);  // last leg goes +y (after the corner overshoot)
}

TEST(SimVehicle, EmptyPathBrakesToAHover) {
  VehicleConfig c;
  auto v = Vehicle::create(c, Pose{});
  const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {50, 0, 0}};
  v->set_path(path.data(), 2);
  for (int i = 0; i < 200; ++i) v->step(0.01);
  ASSERT_GT(v->state().velocity_mps.norm(), 1.5);
  v->clear_path();
  for (int i = 0; i < 200; ++i) v->step(0.01);
  EXPECT_LT(v->state().velocity_mps.norm(), 1e-9);
}

// An envelope with a wall `wall_m` ahead along +x (and open everywhere else).
StopEnvelope wall_ahead(double wall_m) {
  StopEnvelope e;
  e.valid = true;
  for (uint32_t k = 0; k < kStopDirections; ++k) {
    const double cos_a = stop_direction(k).x();
    e.free_m[k] = cos_a > 0.5 ? static_cast<float>(wall_m / cos_a) : 50.0F;
  }
  return e;
}

TEST(SimVehicle, TheStopEnvelopeCapsTheSpeedTowardsAWallSoThatAPlanTurningBackStopsInTime) {
  // At cruise speed along +x; then the plan ahead turns back (as a new plan to a frontier
  // behind can) with a wall 1.0 m ahead of where that happens. Without an envelope the
  // vehicle coasts 1 m on (2 m/s, 2 m/s^2); with it, it has slowed so as to stop within
  // the free metre, measured from where the envelope was taken.
  for (bool with_envelope : {false, true}) {
    VehicleConfig c;
    auto v = Vehicle::create(c, Pose{});
    ASSERT_TRUE(v);
    const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {50, 0, 0}};
    v->set_path(path.data(), 2);
    for (int i = 0; i < 300; ++i) v->step(0.01);
    ASSERT_GT(v->state().velocity_mps.x(), 1.9);
    const double x0 = v->state().position_m.x();
    if (with_envelope) {
      StopEnvelope e = wall_ahead(1.0);
      e.origin_m = v->state().position_m.head<2>();
      v->set_stop_envelope(e);
    }
    for (int i = 0; i < 20; ++i) v->step(0.01);  // 0.2 s more towards the wall
    const std::vector<Eigen::Vector3d> back = {v->state().position_m, {x0 - 20.0, 0, 0}};
    v->set_path(back.data(), 2);
    double farthest = 0.0;
    for (int i = 0; i < 300; ++i) {
      v->step(0.01);
      farthest = std::max(farthest, v->state().position_m.x() - x0);
    }
    if (with_envelope) {
      EXPECT_LE(farthest, 1.0 + 0.03);  // within one 10 ms physics step at 2 m/s
    } else {
      EXPECT_GT(farthest, 1.0);  // the case the envelope is for
    }
  }
}

TEST(SimVehicle, BrakingForTheEnvelopeIsNotSharedWithATurn) {
  // At cruise speed along +x with a wall 1.0 m ahead, the braking distance at 2 m/s and
  // 2 m/s^2; the plan turns off 63 degrees towards +y (free). The envelope's cap assumes
  // the whole acceleration brakes: the vehicle must stop short of the wall even though it
  // wants to speed up across at the same time (pro rata it ran 1.43 m).
  VehicleConfig c;
  auto v = Vehicle::create(c, Pose{});
  ASSERT_TRUE(v);
  const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {50, 0, 0}};
  v->set_path(path.data(), 2);
  for (int i = 0; i < 300; ++i) v->step(0.01);
  ASSERT_GT(v->state().velocity_mps.x(), 1.99);
  const Eigen::Vector3d p0 = v->state().position_m;
  StopEnvelope e;  // a wall across x = 1.0 m in every direction that meets it
  e.valid = true;
  e.origin_m = p0.head<2>();
  for (uint32_t k = 0; k < kStopDirections; ++k) {
    const double cos_a = stop_direction(k).x();
    e.free_m[k] = cos_a > 0.02 ? static_cast<float>(std::min(50.0, 1.0 / cos_a)) : 50.0F;
  }
  v->set_stop_envelope(e);
  const std::vector<Eigen::Vector3d> turn = {p0, p0 + Eigen::Vector3d(10, 20, 0)};
  v->set_path(turn.data(), 2);
  double farthest = 0.0;
  for (int i = 0; i < 300; ++i) {
    v->step(0.01);
    farthest = std::max(farthest, v->state().position_m.x() - p0.x());
  }
  EXPECT_LE(farthest, 1.0 + 0.03) << farthest;
}

TEST(SimVehicle, TheStopEnvelopeLeavesOtherDirectionsFree) {
  VehicleConfig c;
  auto v = Vehicle::create(c, Pose{});
  ASSERT_TRUE(v);
  StopEnvelope e = wall_ahead(0.3);
  v->set_stop_envelope(e);
  EXPECT_NEAR(v->stop_speed_cap({1.0, 0.0}), std::sqrt(2.0 * c.max_accel_mps2 * 0.3), 0.05);
  EXPECT_DOUBLE_EQ(v->stop_speed_cap({-1.0, 0.0}), std::sqrt(2.0 * c.max_accel_mps2 * 50.0));
  // Along y, away from the wall: full speed is reached.
  const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {0, 20, 0}};
  v->set_path(path.data(), 2);
  double max_speed = 0.0;
  for (int i = 0; i < 300; ++i) {
    v->step(0.01);
    max_speed = std::max(max_speed, v->state().velocity_mps.norm());
  }
  EXPECT_GT(max_speed, 1.9);
  v->set_stop_envelope(StopEnvelope{});  // invalid: no cap
  EXPECT_DOUBLE_EQ(v->stop_speed_cap({1.0, 0.0}), c.max_speed_mps);
}

TEST(SimVehicle, HeldStillByItsEnvelopeItTurnsTowardsThePathInsteadOfWaiting) {
  // Facing +x with a path straight behind it and no room that way (the scanner's blind
  // sector, never observed): it must not move, and must turn to look along the path.
  VehicleConfig c;
  auto v = Vehicle::create(c, Pose{});
  ASSERT_TRUE(v);
  StopEnvelope e;
  e.valid = true;
  for (uint32_t k = 0; k < kStopDirections; ++k) e.free_m[k] = stop_direction(k).x() < 0.0 ? 0.0F : 5.0F;
  v->set_stop_envelope(e);
  const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {-10, 0.5, 0}};
  v->set_path(path.data(), 2);
  for (int i = 0; i < 200; ++i) v->step(0.01);  // 2 s at 2 rad/s: enough for half a turn
  EXPECT_LT(v->state().position_m.head<2>().norm(), 0.02);
  EXPECT_GT(std::abs(v->state().yaw_rad), 3.0);  // about pi: facing -x, along the path
}

TEST(SimVehicle, WithNoRoomTowardsItsTargetItSlidesAlongTheOpenSideOrHolds) {
  // Too near a wall at x = 0: the envelope, taken afresh every 0.1 s (a frame), forbids
  // every direction with a part towards it. A path off 45 degrees into the wall is flown
  // along it (-y), never towards it; a path straight into the wall leaves no open
  // direction within 90 degrees: it holds.
  VehicleConfig c;
  StopEnvelope e;
  e.valid = true;
  for (uint32_t k = 0; k < kStopDirections; ++k) e.free_m[k] = stop_direction(k).x() > 1e-9 ? 0.0F : 5.0F;
  for (const Eigen::Vector3d& goal : {Eigen::Vector3d(10, -10, 0), Eigen::Vector3d(10, 0, 0)}) {
    auto v = Vehicle::create(c, Pose{});
    ASSERT_TRUE(v);
    const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, goal};
    v->set_path(path.data(), 2);
    double max_x = 0.0;
    for (int i = 0; i < 200; ++i) {
      if (i % 10 == 0) {
        e.origin_m = v->state().position_m.head<2>();
        v->set_stop_envelope(e);
      }
      v->step(0.01);
      max_x = std::max(max_x, v->state().position_m.x());
    }
    EXPECT_LT(max_x, 1e-9) << goal.transpose();
    if (goal.y() < 0.0) {
      EXPECT_LT(v->state().position_m.y(), -0.5);
    } else {
      EXPECT_LT(v->state().position_m.head<2>().norm(), 1e-9);
    }
  }
}

TEST(SimVehicle, FliesTheSmallMineRouteWithoutCollision) {
  MineWorldConfig mc;
  mc.seed = 5;
  auto m = build_mine_world(mc);
  ASSERT_TRUE(m);
  auto v = Vehicle::create({}, m->world.start());
  ASSERT_TRUE(v->set_path(m->route_m.data(), static_cast<uint32_t>(m->route_m.size())));
  double min_clearance = 1e9;
  for (int i = 0; i < 20000; ++i) {
    v->step(0.01);
    ASSERT_FALSE(v->collides(m->world)) << v->state().position_m.transpose();
    min_clearance = std::min(min_clearance, v->clearance(m->world));
  }
  EXPECT_LT((v->state().position_m - m->route_m.back()).norm(), 0.1);
  EXPECT_GE(min_clearance, 0.175);
}

TEST(SimVehicle, CollisionMeansCloserThanTheRadiusToRock) {
  auto w = World::create({0.0, 0.0}, 40, 40, 0.05);  // 2 m x 2 m
  for (int32_t y = 0; y < 40; ++y)
    for (int32_t x = 0; x < 20; ++x) w->set_free(x, y, 0.0F, 2.0F);  // free for x < 1 m
  Pose p;
  p.position_m = {0.8, 1.0, 1.0};  // 0.2 m from the rock at x = 1
  auto far = Vehicle::create({}, p);
  EXPECT_FALSE(far->collides(*w));
  EXPECT_NEAR(far->clearance(*w), 0.2, 1e-9);
  p.position_m.x() = 0.85;  // 0.15 m < 0.175 m
  EXPECT_TRUE(Vehicle::create({}, p)->collides(*w));
  p.position_m = {0.5, 1.0, 0.1};  // 0.1 m above the floor
  EXPECT_TRUE(Vehicle::create({}, p)->collides(*w));
}

TEST(SimVehicle, RejectsBadConfig) {
  VehicleConfig c;
  c.max_accel_mps2 = 0.0;
  auto r = Vehicle::create(c, Pose{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("max_accel_mps2"), std::string::npos);
  Pose bad;
  bad.yaw_rad = std::nan("");
  EXPECT_FALSE(Vehicle::create({}, bad));
}

}  // namespace
}  // namespace adit::sim
