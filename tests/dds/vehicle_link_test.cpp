// The planner's side of the vehicle interface (platform/dds/vehicle_link.h) against a
// separate test publisher on the same DDS domain: good samples reach the frame and the
// map's backlog; every rejection reason is counted and nothing rejected is used; stale
// inputs give a hold setpoint at the last good pose and recovery; PX4 mode streams
// offboard_control_mode before its first trajectory setpoint, with NED signs; two
// namespaces on one domain do not see each other. Each test has its own domain id
// (140..149). Assertions are on behaviour; the waits are generous upper bounds.
#include <time.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/transport.h"
#include "platform/dds/vehicle_link.h"
#include "platform/dds/vehicle_topics.h"
#include "platform/rt/clock.h"

namespace adit::dds {
namespace {

using vehicle::RejectReason;
constexpr double kPi = 3.14159265358979323846;

DomainConfig domain(int id) {
  unsetenv("CYCLONEDDS_URI");
  DomainConfig d;
  d.domain_id = id;
  d.shm = ShmMode::kOff;
  d.log = false;
  return d;
}

// Polls `done` every 5 ms for up to timeout_s.
bool eventually(const std::function<bool()>& done, double timeout_s = 5.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

builtin_interfaces_msg_dds__Time_ ros_time(int64_t ns) {
  builtin_interfaces_msg_dds__Time_ t{};
  t.sec = static_cast<int32_t>(ns / 1000000000);
  t.nanosec = static_cast<uint32_t>(ns % 1000000000);
  return t;
}

// The vehicle side of a test: writers of odometry and scans, readers of what adit sends.
class TestVehicle {
 public:
  TestVehicle(int domain_id, const std::string& ns, bool px4 = false) : ns_(ns) {
    auto p = DdsParticipant::open(domain(domain_id));
    EXPECT_TRUE(p.has_value());
    participant_ = std::make_unique<DdsParticipant>(std::move(*p));
    const dds_entity_t pp = participant_->handle();
    scan_ = *create_vehicle_writer(pp, VehicleTopic::kScan, ns);
    odom_ = *create_vehicle_writer(pp, px4 ? VehicleTopic::kPx4Odometry : VehicleTopic::kOdom, ns);
    setpoint_ = *create_vehicle_reader(pp, VehicleTopic::kSetpoint, ns);
    status_ = *create_vehicle_reader(pp, VehicleTopic::kStatus, ns);
    if (px4) {
      offboard_ = *create_vehicle_reader(pp, VehicleTopic::kPx4OffboardMode, ns);
      trajectory_ = *create_vehicle_reader(pp, VehicleTopic::kPx4TrajectorySetpoint, ns);
    }
  }

  void odometry(int64_t stamp_ns, double x, double y, double z, double yaw, const char* frame = "odom",
                const char* child = "base_link", double qscale = 1.0) {
    nav_msgs_msg_dds__Odometry_ m{};
    m.header.stamp = ros_time(stamp_ns);
    m.header.frame_id = const_cast<char*>(frame);
    m.child_frame_id = const_cast<char*>(child);
    m.pose.pose.position = geometry_msgs_msg_dds__Point_{x, y, z};
    m.pose.pose.orientation.z = qscale * std::sin(0.5 * yaw);
    m.pose.pose.orientation.w = qscale * std::cos(0.5 * yaw);
    ASSERT_EQ(dds_write(odom_, &m), DDS_RETCODE_OK);
  }
  void raw_odometry(nav_msgs_msg_dds__Odometry_& m) { ASSERT_EQ(dds_write(odom_, &m), DDS_RETCODE_OK); }

  // A Hokuyo UST-20LX: 1081 beams over 270 deg, every range `range_m`.
  sensor_msgs_msg_dds__LaserScan_ scan_message(int64_t stamp_ns, float range_m) {
    ranges_.assign(1081, range_m);
    sensor_msgs_msg_dds__LaserScan_ m{};
    m.header.stamp = ros_time(stamp_ns);
    m.header.frame_id = const_cast<char*>("base_link");
    m.angle_min = static_cast<float>(-135.0 * kPi / 180.0);
    m.angle_increment = static_cast<float>(0.25 * kPi / 180.0);
    m.angle_max = m.angle_min + 1080.0f * m.angle_increment;
    m.range_min = 0.06f;
    m.range_max = 30.0f;
    m.ranges._buffer = ranges_.data();
    m.ranges._length = static_cast<uint32_t>(ranges_.size());
    m.ranges._maximum = m.ranges._length;
    return m;
  }
  void scan(sensor_msgs_msg_dds__LaserScan_& m) { ASSERT_EQ(dds_write(scan_, &m), DDS_RETCODE_OK); }
  void scan(int64_t stamp_ns, float range_m = 5.0f) {
    auto m = scan_message(stamp_ns, range_m);
    scan(m);
  }
  void px4_odometry(int64_t stamp_ns, double n, double e, double d, double yaw_ned) {
    px4_msgs_msg_dds__VehicleOdometry_ m{};
    m.timestamp = m.timestamp_sample = static_cast<uint64_t>(stamp_ns / 1000);
    m.pose_frame = 1;
    m.position[0] = static_cast<float>(n);
    m.position[1] = static_cast<float>(e);
    m.position[2] = static_cast<float>(d);
    m.q[0] = static_cast<float>(std::cos(0.5 * yaw_ned));
    m.q[3] = static_cast<float>(std::sin(0.5 * yaw_ned));
    ASSERT_EQ(dds_write(odom_, &m), DDS_RETCODE_OK);
  }

  // Newest samples received so far.
  bool take_setpoint(geometry_msgs_msg_dds__PoseStamped_& out) { return take_newest(setpoint_, &out, sizeof out); }
  bool take_status(std::string& state) {
    adit_msg_dds__PlannerStatus_ s{};
    if (!take_newest(status_, &s, sizeof s)) return false;
    state = s.state;
    return true;
  }
  int take_count(dds_entity_t reader, void* last, std::size_t size) {
    int n = 0;
    for (;;) {
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t got = dds_take(reader, samples, infos, 16, 16);
      if (got <= 0) return n;
      for (int i = 0; i < got; ++i) {
        if (!infos[i].valid_data) continue;
        ++n;
        std::memcpy(last, samples[i], size);
      }
      dds_return_loan(reader, samples, got);
    }
  }
  dds_entity_t offboard() const { return offboard_; }
  dds_entity_t trajectory() const { return trajectory_; }

 private:
  bool take_newest(dds_entity_t reader, void* out, std::size_t size) { return take_count(reader, out, size) > 0; }

  std::string ns_;
  std::unique_ptr<DdsParticipant> participant_;
  dds_entity_t scan_ = 0, odom_ = 0, setpoint_ = 0, status_ = 0, offboard_ = 0, trajectory_ = 0;
  std::vector<float> ranges_;
};

std::unique_ptr<VehicleLink> make_link(int domain_id, const std::string& ns, bool px4 = false) {
  VehicleLinkConfig c;
  c.domain = domain(domain_id);
  c.ros_namespace = ns;
  c.px4 = px4;
  c.cpu_core = -1;
  c.latency_capacity = 4096;
  auto link = VehicleLink::create(c, nullptr);
  EXPECT_TRUE(link.has_value()) << (link ? "" : link.error().message);
  if (!link) return nullptr;
  EXPECT_TRUE((*link)->start().has_value());
  return std::move(*link);
}

TEST(VehicleLink, GoodSamplesReachTheFrameAndEveryScanTheMap) {
  auto link = make_link(140, "good");
  ASSERT_TRUE(link);
  TestVehicle v(140, "good");
  const int64_t t0 = rt::real_now_ns() - 200000000;
  // Odometry at 50 Hz over 0.2 s, four scans (a 40 Hz scanner) in between.
  for (int i = 0; i <= 10; ++i) v.odometry(t0 + i * 20000000LL, 1.0 + 0.01 * i, 2.0, 1.5, 0.5);
  ASSERT_TRUE(eventually([&] { return link->counters().odometry_accepted.load() == 11; }));
  for (int k = 0; k < 4; ++k) v.scan(t0 + 25000000LL + k * 25000000LL, 5.0f);
  ASSERT_TRUE(eventually([&] { return link->counters().scans_accepted.load() == 4; }));
  EXPECT_EQ(link->rejects().total(), 0u);

  int64_t stamp = 0;
  Pose pose;
  auto scan = std::make_unique<LaserScan>();
  ASSERT_TRUE(link->take_latest(rt::now_ns(), stamp, pose, *scan));
  EXPECT_EQ(stamp, t0 + 100000000LL);  // the newest scan
  // Its pose interpolated at its stamp: odometry x = 1.0 + 0.01 * 5 at t0 + 100 ms.
  EXPECT_NEAR(pose.position_m.x(), 1.05, 1e-9);
  EXPECT_NEAR(pose.position_m.z(), 1.5, 1e-9);
  EXPECT_NEAR(pose.yaw_rad, 0.5, 1e-9);
  ASSERT_EQ(scan->count, 1440u);  // the paper's model
  EXPECT_FLOAT_EQ(scan->ranges_m[720], 5.0f);  // straight ahead
  // 240 deg of the model inside the scanner's 270: every model beam is covered.
  for (uint32_t i = 0; i < scan->count; ++i) ASSERT_FLOAT_EQ(scan->ranges_m[i], 5.0f) << i;
}

TEST(VehicleLink, BacklogGivesEveryEarlierScanOnce) {
  auto link = make_link(141, "backlog");
  ASSERT_TRUE(link);
  TestVehicle v(141, "backlog");
  const int64_t t0 = rt::real_now_ns() - 200000000;
  for (int i = 0; i <= 10; ++i) v.odometry(t0 + i * 20000000LL, 0.0, 0.0, 1.0, 0.0);
  ASSERT_TRUE(eventually([&] { return link->counters().odometry_accepted.load() == 11; }));
  for (int k = 0; k < 4; ++k) v.scan(t0 + 25000000LL * (k + 1));
  ASSERT_TRUE(eventually([&] { return link->counters().scans_accepted.load() == 4; }));
  int64_t frame_stamp = 0;
  Pose pose;
  auto scan = std::make_unique<LaserScan>();
  ASSERT_TRUE(link->take_latest(rt::now_ns(), frame_stamp, pose, *scan));
  std::vector<int64_t> mapped;
  int64_t s = 0;
  while (link->take_unmapped(frame_stamp, s, pose, *scan)) mapped.push_back(s);
  const std::vector<int64_t> expected{t0 + 25000000LL, t0 + 50000000LL, t0 + 75000000LL};
  EXPECT_EQ(mapped, expected);
  EXPECT_FALSE(link->take_unmapped(frame_stamp, s, pose, *scan));
  // A later scan stays queued for the next frame.
  v.odometry(t0 + 220000000LL, 0.0, 0.0, 1.0, 0.0);
  v.scan(t0 + 210000000LL);
  ASSERT_TRUE(eventually([&] { return link->counters().scans_accepted.load() == 5; }));
  EXPECT_FALSE(link->take_unmapped(frame_stamp, s, pose, *scan));
  EXPECT_TRUE(link->take_unmapped(t0 + 300000000LL, s, pose, *scan));
  EXPECT_EQ(s, t0 + 210000000LL);
}

TEST(VehicleLink, EveryRejectionReasonIsCountedAndNothingRejectedIsUsed) {
  auto link = make_link(142, "bad");
  ASSERT_TRUE(link);
  TestVehicle v(142, "bad");
  const int64_t t0 = rt::real_now_ns() - 500000000;
  auto expect_rejected = [&](RejectReason r) {
    EXPECT_TRUE(eventually([&] { return link->rejects().get(r) == 1; }, 3.0))
        << vehicle::reject_reason_name(r) << " counted " << link->rejects().get(r);
  };
  // A first scan long before any odometry: no pose for it.
  v.odometry(t0, 0.0, 0.0, 1.0, 0.0);
  ASSERT_TRUE(eventually([&] { return link->counters().odometry_accepted.load() == 1; }));
  v.scan(t0 - 5000000000LL);
  expect_rejected(RejectReason::kNoPose);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  v.odometry(t0 + 10000000, nan, 0.0, 1.0, 0.0);
  expect_rejected(RejectReason::kNonFinitePose);
  v.odometry(t0 + 20000000, 0.0, 0.0, 1.0, 0.0, "odom", "base_link", 2.0);
  expect_rejected(RejectReason::kNonUnitQuaternion);
  v.odometry(t0 + 30000000, 0.0, 0.0, 1.0, 0.0, "map");
  expect_rejected(RejectReason::kWrongFrame);
  v.odometry(t0 - 10000000, 0.0, 0.0, 1.0, 0.0);  // before the accepted one
  expect_rejected(RejectReason::kStampBackwards);
  v.odometry(rt::real_now_ns() + 10000000000LL, 0.0, 0.0, 1.0, 0.0);  // 10 s ahead
  expect_rejected(RejectReason::kStampFuture);
  nav_msgs_msg_dds__Odometry_ bad_stamp{};
  bad_stamp.header.stamp.sec = 1;
  bad_stamp.header.stamp.nanosec = 2000000000u;
  bad_stamp.header.frame_id = const_cast<char*>("odom");
  bad_stamp.child_frame_id = const_cast<char*>("base_link");
  bad_stamp.pose.pose.orientation.w = 1.0;
  v.raw_odometry(bad_stamp);
  expect_rejected(RejectReason::kBadStamp);

  v.odometry(t0 + 100000000, 0.0, 0.0, 1.0, 0.0);
  ASSERT_TRUE(eventually([&] { return link->counters().odometry_accepted.load() == 2; }));
  auto s = v.scan_message(t0 + 90000000, 5.0f);
  s.angle_increment = 0.0f;
  v.scan(s);
  expect_rejected(RejectReason::kBadAngleIncrement);
  s = v.scan_message(t0 + 90000000, 5.0f);
  s.range_max = 0.01f;  // below range_min
  v.scan(s);
  expect_rejected(RejectReason::kBadScanGeometry);
  s = v.scan_message(t0 + 90000000, 5.0f);
  s.ranges._length = 100;  // the angles say 1081
  v.scan(s);
  expect_rejected(RejectReason::kRangesLength);

  EXPECT_EQ(link->rejects().total(), 10u);
  EXPECT_EQ(link->counters().odometry_accepted.load(), 2u);
  EXPECT_EQ(link->counters().scans_accepted.load(), 0u);
  // Nothing rejected reached the frame: no scan was accepted, so the frame is refused.
  int64_t stamp = 0;
  Pose pose;
  auto scan = std::make_unique<LaserScan>();
  EXPECT_FALSE(link->take_latest(rt::now_ns(), stamp, pose, *scan));
}

// Streams odometry (50 Hz) and scans (10 Hz) at the vehicle's pose until stopped.
struct Streamer {
  TestVehicle& v;
  std::atomic<bool> run{true};
  std::atomic<double> x{0.0};
  std::thread thread;
  explicit Streamer(TestVehicle& vehicle) : v(vehicle) {
    thread = std::thread([this] {
      int i = 0;
      while (run.load()) {
        const int64_t now = rt::real_now_ns();
        v.odometry(now, x.load(), 0.0, 1.0, 0.0);
        if (i++ % 5 == 0) v.scan(now);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
  }
  void stop() {
    run.store(false);
    if (thread.joinable()) thread.join();
  }
  ~Streamer() { stop(); }
};

TEST(VehicleLink, StaleInputsHoldAtTheLastGoodPoseAndRecover) {
  auto link = make_link(143, "stale");
  ASSERT_TRUE(link);
  TestVehicle v(143, "stale");
  auto streamer = std::make_unique<Streamer>(v);
  streamer->x.store(2.0);
  Pose first;
  ASSERT_TRUE(link->wait_for_odometry(5.0, first));
  ASSERT_TRUE(eventually([&] { return link->counters().scans_accepted.load() >= 2; }));
  // A plan along +x: the setpoint lies ahead of the vehicle.
  const std::vector<Eigen::Vector3d> path{{2.0, 0.0, 1.0}, {3.0, 0.0, 1.0}, {4.0, 0.0, 1.0}};
  link->set_plan(1, rt::now_ns(), rt::real_now_ns(), true, path.data(), 3);
  geometry_msgs_msg_dds__PoseStamped_ sp{};
  ASSERT_TRUE(eventually([&] { return v.take_setpoint(sp) && sp.pose.position.x > 2.3; }));
  EXPECT_NEAR(sp.pose.position.x, 2.6, 0.05);  // lookahead 0.6 m
  std::string state;
  ASSERT_TRUE(eventually([&] { return v.take_status(state) && state == "explore"; }));

  streamer->stop();  // the vehicle goes silent
  ASSERT_TRUE(eventually([&] { return v.take_status(state) && state == "hold"; }));
  ASSERT_TRUE(eventually([&] { return v.take_setpoint(sp) && std::abs(sp.pose.position.x - 2.0) < 1e-6; }));
  EXPECT_GT(link->counters().hold_setpoints.load(), 0u);
  int64_t stamp = 0;
  Pose pose;
  auto scan = std::make_unique<LaserScan>();
  const uint64_t stale_before = link->counters().stale_frames.load();
  EXPECT_FALSE(link->take_latest(rt::now_ns(), stamp, pose, *scan));
  EXPECT_EQ(link->counters().stale_frames.load(), stale_before + 1);

  streamer = std::make_unique<Streamer>(v);  // inputs return
  streamer->x.store(2.0);
  ASSERT_TRUE(eventually([&] { return v.take_status(state) && state == "explore"; }));
  ASSERT_TRUE(eventually([&] { return link->take_latest(rt::now_ns(), stamp, pose, *scan); }));
  ASSERT_TRUE(eventually([&] { return v.take_setpoint(sp) && sp.pose.position.x > 2.3; }));
}

TEST(VehicleLink, Px4StreamsOffboardModeBeforeTheFirstSetpointInNed) {
  auto link = make_link(144, "px4", true);
  ASSERT_TRUE(link);
  TestVehicle v(144, "px4", true);
  px4_msgs_msg_dds__OffboardControlMode_ mode{};
  px4_msgs_msg_dds__TrajectorySetpoint_ traj{};
  int offboard = 0;
  // Offboard mode streams from start-up, with no odometry and no trajectory setpoint yet.
  ASSERT_TRUE(eventually([&] {
    offboard += v.take_count(v.offboard(), &mode, sizeof mode);
    return offboard >= 3;
  }));
  EXPECT_TRUE(mode.position);
  EXPECT_FALSE(mode.velocity);
  EXPECT_EQ(v.take_count(v.trajectory(), &traj, sizeof traj), 0);
  // PX4 odometry 1.5 m up (NED z = -1.5), 1 m north, heading east (yaw_ned = pi/2).
  v.px4_odometry(rt::real_now_ns(), 1.0, 0.0, -1.5, 0.5 * kPi);
  Pose first;
  ASSERT_TRUE(link->wait_for_odometry(5.0, first));
  EXPECT_NEAR(first.position_m.x(), 0.0, 1e-6);  // ENU: east
  EXPECT_NEAR(first.position_m.y(), 1.0, 1e-6);  // north
  EXPECT_NEAR(first.position_m.z(), 1.5, 1e-6);  // up
  EXPECT_NEAR(first.yaw_rad, 0.0, 1e-6);         // facing east = ENU yaw 0
  ASSERT_TRUE(eventually([&] { return v.take_count(v.trajectory(), &traj, sizeof traj) > 0; }));
  EXPECT_NEAR(traj.position[2], -1.5f, 1e-4f);  // up is negative z
  EXPECT_NEAR(traj.position[0], 1.0f, 1e-4f);
  EXPECT_NEAR(traj.yaw, 0.5 * kPi, 1e-4);
  EXPECT_TRUE(std::isnan(traj.acceleration[0]));
  EXPECT_TRUE(std::isnan(traj.yawspeed));
}

TEST(VehicleLink, TwoNamespacesOnOneDomainDoNotMix) {
  auto a = make_link(145, "alpha");
  auto b = make_link(145, "beta");
  ASSERT_TRUE(a && b);
  TestVehicle va(145, "alpha");
  const int64_t t = rt::real_now_ns();
  for (int i = 0; i < 5; ++i) va.odometry(t + i * 20000000LL, 1.0, 1.0, 1.0, 0.0);
  ASSERT_TRUE(eventually([&] { return a->counters().odometry_accepted.load() == 5; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(b->counters().odometry_accepted.load(), 0u);
  EXPECT_EQ(b->rejects().total(), 0u);
}

}  // namespace
}  // namespace adit::dds
