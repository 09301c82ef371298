// The vehicle interface's middleware-free half (platform/vehicle/): input checks, the
// mapping of any LaserScan geometry onto the paper's scan model (REP 117 ranges), PX4's
// NED/FRD frames, the odometry history and the setpoint on a path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "platform/vehicle/input_check.h"
#include "platform/vehicle/pose_history.h"
#include "platform/vehicle/px4_frames.h"
#include "platform/vehicle/scan_model.h"
#include "platform/vehicle/setpoint.h"
#include "platform/vehicle/vehicle_interface_config.h"

namespace adit::vehicle {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(InputCheck, ScanGeometry) {
  const double inc = 0.25 * kPi / 180.0;
  const double amin = -135.0 * kPi / 180.0;
  const double amax = amin + 1080 * inc;
  EXPECT_EQ(check_scan(amin, amax, inc, 0.06, 30.0, 1081), RejectReason::kCount);  // a UST-20LX
  EXPECT_EQ(check_scan(amin, amax, inc, 0.06, 30.0, 1000), RejectReason::kRangesLength);
  EXPECT_EQ(check_scan(amin, amax, 0.0, 0.06, 30.0, 1081), RejectReason::kBadAngleIncrement);
  EXPECT_EQ(check_scan(amin, amax, -inc, 0.06, 30.0, 1081), RejectReason::kBadAngleIncrement);
  EXPECT_EQ(check_scan(amin, amax, std::nan(""), 0.06, 30.0, 1081), RejectReason::kBadAngleIncrement);
  EXPECT_EQ(check_scan(amin, amax, inc, 30.0, 0.06, 1081), RejectReason::kBadScanGeometry);
  EXPECT_EQ(check_scan(amin, amax, inc, -1.0, 30.0, 1081), RejectReason::kBadScanGeometry);
  EXPECT_EQ(check_scan(std::nan(""), amax, inc, 0.06, 30.0, 1081), RejectReason::kBadScanGeometry);
  EXPECT_EQ(check_scan(amin, amax, inc / 100, 0.06, 30.0, 108001), RejectReason::kBadScanGeometry);  // too many
}

TEST(InputCheck, PoseAndStamp) {
  EXPECT_EQ(check_pose({1, 2, 3}, {0, 0, 0, 1}), RejectReason::kCount);
  EXPECT_EQ(check_pose({1, std::nan(""), 3}, {0, 0, 0, 1}), RejectReason::kNonFinitePose);
  EXPECT_EQ(check_pose({1, 2, 3}, {0, 0, INFINITY, 1}), RejectReason::kNonFinitePose);
  EXPECT_EQ(check_pose({1, 2, 3}, {0, 0, 0, 1.01}), RejectReason::kNonUnitQuaternion);
  EXPECT_EQ(check_pose({1, 2, 3}, {0, 0, 0, 0}), RejectReason::kNonUnitQuaternion);
  const int64_t now = 1700000000LL * 1000000000LL;
  EXPECT_EQ(check_stamp(now, now - 1, now, 0.5), RejectReason::kCount);
  EXPECT_EQ(check_stamp(now, now, now, 0.5), RejectReason::kStampBackwards);
  EXPECT_EQ(check_stamp(now - 5, now, now, 0.5), RejectReason::kStampBackwards);
  EXPECT_EQ(check_stamp(now + 600000000LL, 0, now, 0.5), RejectReason::kStampFuture);
  EXPECT_EQ(check_stamp(0, 0, now, 0.5), RejectReason::kBadStamp);
  int64_t ns = 0;
  EXPECT_TRUE(stamp_to_ns(3, 5, ns));
  EXPECT_EQ(ns, 3000000005LL);
  EXPECT_FALSE(stamp_to_ns(-1, 0, ns));
  EXPECT_FALSE(stamp_to_ns(1, 1000000000u, ns));
  EXPECT_NEAR(yaw_of({0, 0, std::sin(0.4), std::cos(0.4)}), 0.8, 1e-12);
}

TEST(InputCheck, EveryReasonHasItsOwnName) {
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    for (std::size_t j = i + 1; j < kRejectReasonCount; ++j) {
      EXPECT_STRNE(reject_reason_name(static_cast<RejectReason>(i)), reject_reason_name(static_cast<RejectReason>(j)));
    }
  }
}

// A scanner of n beams from angle_min, every beam's range = its index (so the test sees
// which input beam each model beam took).
std::vector<float> indexed(uint32_t n) {
  std::vector<float> r(n);
  for (uint32_t i = 0; i < n; ++i) r[i] = 1.0f + 0.001f * static_cast<float>(i);
  return r;
}

TEST(ScanModel, NearestBeamOfAWiderScanner) {
  ScanGeometry g{-135.0 * kPi / 180.0, 0.25 * kPi / 180.0, 0.06, 30.0, 1081};
  const std::vector<float> r = indexed(1081);
  LaserScan out;
  resample_to_model(g, r.data(), 0.0, out);
  ASSERT_EQ(out.count, kModelBeams);
  EXPECT_DOUBLE_EQ(out.angle_min_rad, kModelAngleMinRad);
  // Model beam 0 at -120 deg is input beam (135 - 120) / 0.25 = 60; beam 720 (0 deg) is 540.
  EXPECT_FLOAT_EQ(out.ranges_m[0], r[60]);
  EXPECT_FLOAT_EQ(out.ranges_m[720], r[540]);
  EXPECT_FLOAT_EQ(out.ranges_m[1439], r[1019]);  // 119.833 deg: input beam 1019.33, nearest 1019
}

TEST(ScanModel, BeamsOutsideANarrowScannerAreInvalid) {
  // 180 deg scanner: the model's outer 30 deg on each side are not covered.
  ScanGeometry g{-0.5 * kPi, kPi / 360.0, 0.0, 10.0, 361};
  const std::vector<float> r(361, 4.0f);
  LaserScan out;
  resample_to_model(g, r.data(), 0.0, out);
  EXPECT_TRUE(std::isnan(out.ranges_m[0]));      // -120 deg
  EXPECT_TRUE(std::isnan(out.ranges_m[1439]));   // +120 deg
  EXPECT_FLOAT_EQ(out.ranges_m[720], 4.0f);
  // Covered: -90.25..+90.25 deg (half an input increment beyond the ends), at 1/6 deg.
  EXPECT_EQ(valid_beams(out), 1083u);
}

TEST(ScanModel, Rep117Ranges) {
  ScanGeometry g{kModelAngleMinRad, kModelIncrementRad, 0.1, 20.0, kModelBeams};
  std::vector<float> r(kModelBeams, 3.0f);
  r[0] = kInf;     // no return
  r[1] = -kInf;    // too close
  r[2] = kNaN;     // error
  r[3] = 0.05f;    // below range_min
  r[4] = 25.0f;    // above range_max
  LaserScan out;
  resample_to_model(g, r.data(), 0.0, out);
  EXPECT_TRUE(std::isinf(out.ranges_m[0]) && out.ranges_m[0] > 0);
  EXPECT_FLOAT_EQ(out.ranges_m[1], 0.1f);
  EXPECT_TRUE(std::isnan(out.ranges_m[2]));
  EXPECT_TRUE(std::isnan(out.ranges_m[3]));
  EXPECT_TRUE(std::isnan(out.ranges_m[4]));
  EXPECT_FLOAT_EQ(out.ranges_m[5], 3.0f);
}

TEST(ScanModel, FullCircleWrapsAndLaserYawShifts) {
  // 360 beams from -pi, mounted turned 90 deg left: the model's straight ahead (0 deg in the
  // vehicle) is the laser's -90 deg, input beam 90.
  ScanGeometry g{-kPi, kPi / 180.0, 0.0, 30.0, 360};
  const std::vector<float> r = indexed(360);
  LaserScan out;
  resample_to_model(g, r.data(), 0.5 * kPi, out);
  EXPECT_FLOAT_EQ(out.ranges_m[720], r[90]);
  EXPECT_EQ(valid_beams(out), kModelBeams);
}

TEST(Px4Frames, NedEnuAndYaw) {
  const Eigen::Vector3d enu(1.0, 2.0, 3.0);
  EXPECT_TRUE(ned_to_enu(enu_to_ned(enu)).isApprox(enu));
  EXPECT_EQ(enu_to_ned(enu), Eigen::Vector3d(2.0, 1.0, -3.0));  // up is negative z
  EXPECT_NEAR(enu_yaw_to_ned(0.0), 0.5 * kPi, 1e-12);           // east
  EXPECT_NEAR(ned_yaw_to_enu(0.0), 0.5 * kPi, 1e-12);           // north
  EXPECT_NEAR(ned_yaw_to_enu(enu_yaw_to_ned(2.5)), 2.5, 1e-12);
  EXPECT_NEAR(ned_yaw_of({std::cos(0.3), 0, 0, std::sin(0.3)}), 0.6, 1e-12);
}

TEST(PoseHistory, InterpolatesAtTheScanStamp) {
  PoseHistory h;
  Pose p;
  EXPECT_FALSE(h.at(5, 100, p));
  Pose a, b;
  a.position_m = {0, 0, 1};
  a.yaw_rad = 3.0;
  b.position_m = {1, 0, 1};
  b.yaw_rad = -3.0;  // across +-pi: the shorter arc
  h.push(1000, a);
  h.push(2000, b);
  ASSERT_TRUE(h.at(1500, 100, p));
  EXPECT_NEAR(p.position_m.x(), 0.5, 1e-12);
  EXPECT_NEAR(std::abs(p.yaw_rad), kPi, 1e-9);
  ASSERT_TRUE(h.at(2050, 100, p));  // just after the newest: the newest
  EXPECT_NEAR(p.position_m.x(), 1.0, 1e-12);
  EXPECT_FALSE(h.at(2200, 100, p));  // too far after
  EXPECT_FALSE(h.at(500, 100, p));   // before the oldest
  for (int i = 0; i < 300; ++i) h.push(3000 + i, b);  // the oldest fall out
  EXPECT_FALSE(h.at(1500, 100, p));
}

TEST(Setpoint, LookaheadAlongThePathFromItsNearestPoint) {
  const std::vector<Eigen::Vector3d> path{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}};
  Pose v;
  v.position_m = {0.5, 0.1, 1};
  Pose s = setpoint_on_path(path.data(), 3, v, 0.6);
  EXPECT_NEAR(s.position_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.position_m.y(), 0.1, 1e-12);
  EXPECT_NEAR(s.yaw_rad, 0.5 * kPi, 1e-12);  // along the second segment
  v.position_m = {1.0, 2.0, 1};              // beyond the end: the end
  s = setpoint_on_path(path.data(), 3, v, 0.6);
  EXPECT_TRUE(s.position_m.isApprox(Eigen::Vector3d(1, 1, 1)));
  v.yaw_rad = 0.3;
  s = setpoint_on_path(path.data(), 1, v, 0.6);  // one point: hover there, yaw kept
  EXPECT_TRUE(s.position_m.isApprox(path[0]));
  EXPECT_DOUBLE_EQ(s.yaw_rad, 0.3);
}

TEST(VehicleInterfaceConfig, RejectsBadValuesByName) {
  VehicleInterfaceConfig c;
  EXPECT_TRUE(c.validate().has_value());
  c.odom_frame = "with space";
  EXPECT_NE(c.validate().error().message.find("vehicle.odom_frame"), std::string::npos);
  c = VehicleInterfaceConfig{};
  c.setpoint_rate_hz = 1.0;
  EXPECT_NE(c.validate().error().message.find("setpoint.rate_hz"), std::string::npos);
}

}  // namespace
}  // namespace adit::vehicle
