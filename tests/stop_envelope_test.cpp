// The closed loop's stopping envelope (tools/adit/stop_envelope.h): its clearance bound
// never exceeds the true distance to the walls the ESDF was made of, and a vehicle that
// stops where the envelope ends keeps its disc off them, a wall corner met diagonally
// included (the baseline's 3 mm contact on willow-full, 25 Dec).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "runtime/frame_slot.h"
#include "tools/adit/stop_envelope.h"

namespace adit::cli {
namespace {

constexpr int32_t kN = 40;          // voxels a side, one layer
constexpr double kResM = 0.1;
constexpr double kRadiusM = 0.175;  // the simulated vehicle's

// A 4 m x 4 m one-layer frame at 0.1 m whose occupied voxels are `rock`, with the ESDF of
// the transform's definition (centre to the nearest occupied centre, metres; 0 on rock).
struct Room {
  FrameSlot slot{GridShape{kN, kN, 1}, 16};
  std::vector<Index3> rock;

  explicit Room(std::vector<Index3> occupied) : rock(std::move(occupied)) {
    EXPECT_TRUE(slot.set_shape(GridShape{kN, kN, 1}));
    slot.frame.resolution_m = kResM;
    for (int32_t y = 0; y < kN; ++y) {
      for (int32_t x = 0; x < kN; ++x) {
        const Index3 v{x, y, 0};
        double best = std::numeric_limits<double>::infinity();
        for (const Index3& o : rock) {
          best = std::min(best, (slot.frame.center_of(v) - slot.frame.center_of(o)).norm());
        }
        slot.esdf_m.at(v) = static_cast<float>(best);
        slot.occupancy.at(v) = best == 0.0 ? 100 : 0;  // all observed: rock or free
        slot.occupied.at(v) = best == 0.0 ? 1 : 0;
      }
    }
    // A scan all round, so that no direction is in a blind sector.
    slot.scan.angle_min_rad = -3.14159265358979323846;
    slot.scan.angle_increment_rad = 2.0 * 3.14159265358979323846 / 1440.0;
    slot.scan.count = 1440;
  }
  // The true planar distance from q to the nearest rock voxel's square.
  double truth(const Eigen::Vector3d& q) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Index3& o : rock) {
      const Eigen::Vector3d c = slot.frame.center_of(o);
      const double dx = std::max(0.0, std::abs(q.x() - c.x()) - 0.5 * kResM);
      const double dy = std::max(0.0, std::abs(q.y() - c.y()) - 0.5 * kResM);
      best = std::min(best, std::hypot(dx, dy));
    }
    return best;
  }
};

// Rock where x >= 20 and y >= 20: a convex wall corner at (2.0 m, 2.0 m).
Room corner_room() {
  std::vector<Index3> rock;
  for (int32_t y = 20; y < kN; ++y) {
    for (int32_t x = 20; x < kN; ++x) rock.push_back(Index3{x, y, 0});
  }
  return Room(rock);
}

TEST(StopEnvelope, TheClearanceBoundNeverExceedsTheTrueDistance) {
  const Room room = corner_room();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(0.0, 2.0);
  int old_allowance_over = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d q(xy(rng), xy(rng), 0.05);
    const std::optional<double> bound = clearance_bound(room.slot, q);
    ASSERT_TRUE(bound.has_value());
    const double truth = room.truth(q);
    ASSERT_LE(*bound, truth + 1e-9) << "at (" << q.x() << ", " << q.y() << ")";
    const double esdf = room.slot.esdf_m.at(room.slot.frame.voxel_of(q));
    if (esdf - 0.125 > truth + 1e-9) ++old_allowance_over;
  }
  // The fixed 0.125 m allowance it replaced is over the truth somewhere near the corner.
  EXPECT_GT(old_allowance_over, 0);
  EXPECT_FALSE(clearance_bound(room.slot, Eigen::Vector3d(-0.05, 1.0, 0.05)).has_value());
}

TEST(StopEnvelope, StoppingWhereItEndsKeepsTheDiscOffTheWallsInEveryDirection) {
  Room room = corner_room();
  FrameSlot& slot = room.slot;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(0.6, 1.95);
  for (int i = 0; i < 120; ++i) {
    slot.pose.position_m = Eigen::Vector3d(xy(rng), xy(rng), 0.05);
    if (room.truth(slot.pose.position_m) < kRadiusM + 0.1) continue;
    const sim::StopEnvelope e = stop_envelope(slot, kRadiusM);
    ASSERT_TRUE(e.valid);
    for (uint32_t k = 0; k < sim::kStopDirections; ++k) {
      const Eigen::Vector2d d2 = sim::stop_direction(k);
      const Eigen::Vector3d dir(d2.x(), d2.y(), 0.0);
      // Every point up to where the envelope ends, not only its end.
      for (double s = 0.0; s <= static_cast<double>(e.free_m[k]); s += 0.01) {
        const Eigen::Vector3d q = slot.pose.position_m + s * dir;
        if (q.x() < 0.0 || q.y() < 0.0) break;  // off the frame: the envelope ends there too
        ASSERT_GE(room.truth(q), kRadiusM) << "direction " << k << " at " << s << " m";
      }
    }
  }
}

TEST(StopEnvelope, OpenSpaceIsFreeAsFarAsItLooksAndOutsideTheFrameIsInvalid) {
  Room room = corner_room();
  FrameSlot& slot = room.slot;
  slot.pose.position_m = Eigen::Vector3d(1.5, 1.5, 0.05);
  const sim::StopEnvelope e = stop_envelope(slot, kRadiusM);
  ASSERT_TRUE(e.valid);
  // Towards -x, -y (direction 20 of 32, 225 degrees) nothing but the frame's edge, 2.1 m off.
  EXPECT_GT(e.free_m[20], 1.9F);
  // Towards the corner (45 degrees) it ends before the disc reaches it: the corner is
  // 0.71 m off, so at most 0.71 - 0.175 m.
  EXPECT_LT(e.free_m[4], 0.71F - static_cast<float>(kRadiusM));
  EXPECT_GT(e.free_m[4], 0.2F);
  slot.pose.position_m = Eigen::Vector3d(5.0, 1.0, 0.05);
  EXPECT_FALSE(stop_envelope(slot, kRadiusM).valid);
}

TEST(StopEnvelope, ANearbyWallIsNeverCreptIntoAFrameAtATime) {
  // Straight at the corner room's wall face x = 2.0 m (y > 2 m), from 0.3 m off: each frame
  // the vehicle flies as far towards it as the envelope allows, and a new envelope is taken
  // there. The 2 cm granted below a near vehicle's own bound must not add up frame after
  // frame (willow-full seed 1, t 37.5 s, 25 Dec: 0.166 m at the end).
  Room room = corner_room();
  FrameSlot& slot = room.slot;
  slot.pose.position_m = Eigen::Vector3d(1.7, 3.0, 0.05);
  double nearest = room.truth(slot.pose.position_m);
  for (int frame = 0; frame < 100; ++frame) {
    const sim::StopEnvelope e = stop_envelope(slot, kRadiusM);
    ASSERT_TRUE(e.valid);
    slot.pose.position_m.x() += static_cast<double>(e.free_m[0]);  // direction 0: +x
    nearest = std::min(nearest, room.truth(slot.pose.position_m));
  }
  EXPECT_GE(nearest, kRadiusM);
  // Held there, it may still fly along the wall and away from it.
  const sim::StopEnvelope e = stop_envelope(slot, kRadiusM);
  EXPECT_EQ(e.free_m[0], 0.0F);
  EXPECT_GT(e.free_m[16], 0.5F);  // -x, away
  EXPECT_GT(e.free_m[8], 0.0F);   // +y, along
  EXPECT_GT(e.free_m[24], 0.0F);  // -y, along
}

// The scanner's 240 degrees from the pose's yaw (ROS convention: angle_min = -fov / 2).
void scan_forward_240(FrameSlot& slot) {
  constexpr double kFov = 240.0 * 3.14159265358979323846 / 180.0;
  slot.scan.count = 1440;
  slot.scan.angle_increment_rad = kFov / 1440.0;
  slot.scan.angle_min_rad = -0.5 * kFov;
}

TEST(StopEnvelope, TheScanLooksWithinItsBeamsTurnedByTheYaw) {
  Room room = corner_room();
  FrameSlot& slot = room.slot;
  scan_forward_240(slot);
  slot.pose.yaw_rad = 0.0;
  EXPECT_TRUE(scan_looked_along(slot, {1.0, 0.0}));
  EXPECT_TRUE(scan_looked_along(slot, {-0.48, 0.87}));   // 119 degrees, inside the edge
  EXPECT_FALSE(scan_looked_along(slot, {-0.52, 0.85}));  // 121 degrees, beyond it
  EXPECT_FALSE(scan_looked_along(slot, {0.0, 0.0}));     // no direction
  EXPECT_FALSE(scan_looked_along(slot, {-1.0, 0.0}));   // straight behind
  EXPECT_FALSE(scan_looked_along(slot, {-0.7, -0.7}));  // 225 degrees
  slot.pose.yaw_rad = 3.14159265358979323846;           // turned round: behind is ahead
  EXPECT_TRUE(scan_looked_along(slot, {-1.0, 0.0}));
  EXPECT_FALSE(scan_looked_along(slot, {1.0, 0.0}));
  slot.scan.count = 0;  // no beams: nothing was looked at
  EXPECT_FALSE(scan_looked_along(slot, {-1.0, 0.0}));
  slot.scan.count = 1440;
  slot.pose.yaw_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(scan_looked_along(slot, {-1.0, 0.0}));
}

TEST(StopEnvelope, NeverObservedSpaceEndsItInTheBlindSectorOnly) {
  // Free space all round the vehicle at (1.5, 1.5), facing +x, but only x >= 1.2 m was
  // ever observed: behind (the blind sector) the envelope ends before the disc reaches
  // the unobserved voxels; ahead it does not care, as far as the ESDF allows.
  Room room = corner_room();
  FrameSlot& slot = room.slot;
  scan_forward_240(slot);
  slot.pose.position_m = Eigen::Vector3d(1.5, 0.5, 0.05);
  slot.pose.yaw_rad = 0.0;
  const sim::StopEnvelope observed = stop_envelope(slot, kRadiusM);
  for (int32_t y = 0; y < kN; ++y) {
    for (int32_t x = 0; x < 12; ++x) slot.occupancy.at(Index3{x, y, 0}) = 255;
  }
  for (int32_t y = 0; y < kN; ++y) {
    for (int32_t x = 30; x < kN; ++x) {
      if (slot.occupancy.at(Index3{x, y, 0}) == 0) slot.occupancy.at(Index3{x, y, 0}) = 255;
    }
  }
  const sim::StopEnvelope e = stop_envelope(slot, kRadiusM);
  ASSERT_TRUE(e.valid);
  // Straight behind (direction 16, 180 degrees): the unobserved voxels begin at x = 1.2 m,
  // 0.3 m off; the disc's front must stay short of them.
  EXPECT_LE(static_cast<double>(e.free_m[16]), 0.3 - kRadiusM + 1e-6);
  EXPECT_GT(static_cast<double>(observed.free_m[16]), 1.0);
  // Ahead (0 degrees), unobserved space from x = 3.0 m counts as free as before.
  EXPECT_EQ(e.free_m[0], observed.free_m[0]);
  EXPECT_GT(static_cast<double>(e.free_m[0]), 1.0);
  for (uint32_t k = 0; k < sim::kStopDirections; ++k) {
    EXPECT_LE(e.free_m[k], observed.free_m[k]) << k;
    // Within 30 degrees of the yaw the whole disc, sides included, stays within the beams.
    if (sim::stop_direction(k).x() > std::cos(30.5 * 3.14159265358979323846 / 180.0)) {
      EXPECT_EQ(e.free_m[k], observed.free_m[k]) << k;
    }
  }
}

TEST(StopEnvelope, TheDiscsOuterSideAtTheScansEdgeCountsAsUnseen) {
  // Facing -20 degrees, so +y (direction 8) lies 10 degrees inside the beams' edge; never
  // observed: x < 1.4 m, just left of the vehicle at (1.5, 0.5). Flown along +y, the disc's
  // left side (x = 1.325 m) sweeps that space at bearings beyond the beams for the first
  // metre: the envelope must not count it free, whatever the direction's own bearing.
  Room room = corner_room();
  FrameSlot& slot = room.slot;
  scan_forward_240(slot);
  slot.pose.position_m = Eigen::Vector3d(1.5, 0.5, 0.05);
  slot.pose.yaw_rad = -20.0 * 3.14159265358979323846 / 180.0;
  ASSERT_TRUE(scan_looked_along(slot, sim::stop_direction(8)));
  const sim::StopEnvelope observed = stop_envelope(slot, kRadiusM);
  for (int32_t y = 0; y < kN; ++y) {
    for (int32_t x = 0; x < 14; ++x) slot.occupancy.at(Index3{x, y, 0}) = 255;
  }
  const sim::StopEnvelope e = stop_envelope(slot, kRadiusM);
  ASSERT_TRUE(e.valid);
  EXPECT_GT(static_cast<double>(observed.free_m[8]), 1.0);
  EXPECT_LT(static_cast<double>(e.free_m[8]), 0.1);
  // Straight ahead the disc never leaves the beams: as before.
  EXPECT_EQ(e.free_m[0], observed.free_m[0]);
}

TEST(StopEnvelope, AWallSeenButNotYetConfirmedEndsIt) {
  // Open space ahead of (1.0, 0.5) but for one voxel at (1.55, 0.55) hit more often than
  // missed (occupancy 60, under the planner's > 70: the ESDF calls it free). Flown along
  // +x the disc's front reaches it at 0.55 - 0.05 - 0.175 m; at 50 (as often missed as
  // hit) it is free.
  Room room = corner_room();
  FrameSlot& slot = room.slot;
  slot.pose.position_m = Eigen::Vector3d(1.0, 0.5, 0.05);
  const Index3 seen{15, 5, 0};
  slot.occupancy.at(seen) = 50;
  const sim::StopEnvelope even = stop_envelope(slot, kRadiusM);
  slot.occupancy.at(seen) = 60;
  const sim::StopEnvelope e = stop_envelope(slot, kRadiusM);
  ASSERT_TRUE(e.valid);
  EXPECT_GT(static_cast<double>(even.free_m[0]), 0.9);
  EXPECT_LE(static_cast<double>(e.free_m[0]), 0.5 - kRadiusM + 1e-6);
  EXPECT_GT(static_cast<double>(e.free_m[0]), 0.5 - kRadiusM - 0.06);
}

}  // namespace
}  // namespace adit::cli
