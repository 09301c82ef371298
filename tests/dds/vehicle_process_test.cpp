// `adit vehicle` as a process, against a throwaway planner played by this test: what it
// publishes (LaserScan, Odometry or PX4 VehicleOdometry: frames, stamps, geometry), that
// it flies the setpoints it is sent and exits 0 once the status says done and it hovers,
// its summary, PX4's offboard rule, the malformed samples of --malformed (each classified
// here with the product's input checks), untrusted setpoints and statuses, two namespaces
// on one domain, and bad options (exit 2). Each test has its own DDS domain (152..157) and
// namespace; waits are generous bounds, never asserted.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "platform/dds/transport.h"
#include "platform/dds/vehicle_topics.h"
#include "platform/vehicle/input_check.h"
#include "platform/vehicle/px4_frames.h"
#include "platform/rt/clock.h"
#include "tests/tests_support/test_support.h"

namespace adit::dds {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

void set_env(int domain) {
  unsetenv("CYCLONEDDS_URI");
  setenv("ADIT_DDS_SHM", "off", 1);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
}

struct Child {
  pid_t pid = -1;
  int status = -1;
  bool exited = false;  // reaped (status holds its wait status)
};

Child spawn(const std::vector<std::string>& args, const std::string& log) {
  Child c;
  c.pid = fork();
  if (c.pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (std::FILE* f = std::fopen(log.c_str(), "w")) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  return c;
}

// Waits up to `limit` for the child; kills it after that. The exit code, or -1.
bool child_running(Child& c) {
  if (!c.exited && waitpid(c.pid, &c.status, WNOHANG) == c.pid) c.exited = true;
  return !c.exited;
}

int wait_child(Child& c, std::chrono::seconds limit) {
  const auto until = Clock::now() + limit;
  while (child_running(c) && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!c.exited) {
    kill(c.pid, SIGKILL);
    waitpid(c.pid, &c.status, 0);
    return -1;
  }
  return WIFEXITED(c.status) ? WEXITSTATUS(c.status) : -1;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The test's planner: readers of what the vehicle publishes, writers of what it reads.
struct Peer {
  std::unique_ptr<DdsParticipant> participant;
  dds_entity_t scan = 0, odom = 0, px4_odom = 0;
  dds_entity_t setpoint = 0, status = 0, offboard = 0, trajectory = 0;

  void open(const std::string& ns) {
    auto p = DdsParticipant::open(DomainConfig{-1, ShmMode::kOff, false});
    ASSERT_TRUE(p) << p.error().message;
    participant = std::make_unique<DdsParticipant>(std::move(*p));
    const dds_entity_t pp = participant->handle();
    const auto make = [&](VehicleTopic t, bool reader, dds_entity_t& out) {
      auto e = reader ? create_vehicle_reader(pp, t, ns) : create_vehicle_writer(pp, t, ns);
      ASSERT_TRUE(e) << e.error().message;
      out = *e;
    };
    make(VehicleTopic::kScan, true, scan);
    make(VehicleTopic::kOdom, true, odom);
    make(VehicleTopic::kPx4Odometry, true, px4_odom);
    make(VehicleTopic::kSetpoint, false, setpoint);
    make(VehicleTopic::kStatus, false, status);
    make(VehicleTopic::kPx4OffboardMode, false, offboard);
    make(VehicleTopic::kPx4TrajectorySetpoint, false, trajectory);
  }

  void send_status(const char* state) const {
    adit_msg_dds__PlannerStatus_ s{};
    const int64_t now = rt::real_now_ns();
    s.header.stamp = {static_cast<int32_t>(now / 1000000000), static_cast<uint32_t>(now % 1000000000)};
    char odom_frame[] = "odom";
    s.header.frame_id = odom_frame;
    std::strncpy(s.state, state, sizeof(s.state) - 1);
    dds_write(status, &s);
  }
  void send_setpoint(const Eigen::Vector3d& p) const {
    geometry_msgs_msg_dds__PoseStamped_ s{};
    const int64_t now = rt::real_now_ns();
    s.header.stamp = {static_cast<int32_t>(now / 1000000000), static_cast<uint32_t>(now % 1000000000)};
    char odom_frame[] = "odom";
    s.header.frame_id = odom_frame;
    s.pose.position = {p.x(), p.y(), p.z()};
    s.pose.orientation = {0.0, 0.0, 0.0, 1.0};
    dds_write(setpoint, &s);
  }
  void send_offboard() const {
    px4_msgs_msg_dds__OffboardControlMode_ m{};
    m.timestamp = static_cast<uint64_t>(rt::real_now_ns() / 1000);
    m.position = true;
    dds_write(offboard, &m);
  }
  void send_trajectory(const Eigen::Vector3d& ned) const {
    px4_msgs_msg_dds__TrajectorySetpoint_ t{};
    t.timestamp = static_cast<uint64_t>(rt::real_now_ns() / 1000);
    for (int i = 0; i < 3; ++i) {
      t.position[i] = static_cast<float>(ned[i]);
      t.velocity[i] = t.acceleration[i] = t.jerk[i] = NAN;
    }
    t.yaw = NAN;
    t.yawspeed = NAN;
    dds_write(trajectory, &t);
  }
};

// What the peer saw of the vehicle's good stream.
struct Seen {
  uint64_t scans = 0, odometry = 0;
  bool scan_ok = true, odom_ok = true;
  std::string scan_problem, odom_problem;
  Eigen::Vector3d position = Eigen::Vector3d::Constant(NAN);  // ENU
  double yaw = 0.0;
};

void take_scans(const Peer& p, Seen& seen) {
  void* buf[8] = {};
  dds_sample_info_t info[8];
  const dds_return_t n = dds_take(p.scan, buf, info, 8, 8);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!info[i].valid_data) continue;
    const auto* s = static_cast<const sensor_msgs_msg_dds__LaserScan_*>(buf[i]);
    ++seen.scans;
    const vehicle::RejectReason r = vehicle::check_scan(s->angle_min, s->angle_max, s->angle_increment,
                                                        s->range_min, s->range_max, s->ranges._length);
    if (std::strcmp(s->header.frame_id, "base_link") != 0 || r != vehicle::RejectReason::kCount ||
        s->ranges._length != 1440 || std::abs(s->range_max - 20.0f) > 1e-6f ||
        std::abs(s->range_min - 0.05f) > 1e-6f || s->intensities._length != 0 ||
        std::abs(static_cast<double>(s->angle_increment) * 1440.0 - 240.0 * M_PI / 180.0) > 1e-4) {
      seen.scan_ok = false;
      seen.scan_problem = std::string("frame ") + s->header.frame_id + ", beams " + std::to_string(s->ranges._length);
    }
  }
  if (n > 0) dds_return_loan(p.scan, buf, n);
}

void take_odometry(const Peer& p, Seen& seen) {
  void* buf[8] = {};
  dds_sample_info_t info[8];
  const dds_return_t n = dds_take(p.odom, buf, info, 8, 8);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!info[i].valid_data) continue;
    const auto* o = static_cast<const nav_msgs_msg_dds__Odometry_*>(buf[i]);
    ++seen.odometry;
    const auto& q = o->pose.pose.orientation;
    const Eigen::Vector4d xyzw(q.x, q.y, q.z, q.w);
    const Eigen::Vector3d pos(o->pose.pose.position.x, o->pose.pose.position.y, o->pose.pose.position.z);
    if (std::strcmp(o->header.frame_id, "odom") != 0 || std::strcmp(o->child_frame_id, "base_link") != 0 ||
        vehicle::check_pose(pos, xyzw) != vehicle::RejectReason::kCount) {
      seen.odom_ok = false;
      seen.odom_problem = std::string("frames ") + o->header.frame_id + " / " + o->child_frame_id;
    }
    seen.position = pos;
    seen.yaw = vehicle::yaw_of(xyzw);
  }
  if (n > 0) dds_return_loan(p.odom, buf, n);
}

void take_px4_odometry(const Peer& p, Seen& seen) {
  void* buf[8] = {};
  dds_sample_info_t info[8];
  const dds_return_t n = dds_take(p.px4_odom, buf, info, 8, 8);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!info[i].valid_data) continue;
    const auto* o = static_cast<const px4_msgs_msg_dds__VehicleOdometry_*>(buf[i]);
    ++seen.odometry;
    const Eigen::Vector4d wxyz(o->q[0], o->q[1], o->q[2], o->q[3]);
    const Eigen::Vector3d ned(o->position[0], o->position[1], o->position[2]);
    const double age_s = (static_cast<double>(rt::real_now_ns()) * 1e-3 - static_cast<double>(o->timestamp)) * 1e-6;
    if (o->pose_frame != 1 || o->velocity_frame != 1 || o->timestamp == 0 ||
        o->timestamp != o->timestamp_sample || std::abs(age_s) > 60.0 || !ned.allFinite() ||
        std::abs(wxyz.norm() - 1.0) > 1e-3 || !(ned.z() < 0.0)) {
      seen.odom_ok = false;
      seen.odom_problem = "pose_frame " + std::to_string(o->pose_frame) + ", z " + std::to_string(ned.z());
    }
    seen.position = vehicle::ned_to_enu(ned);
    seen.yaw = vehicle::ned_yaw_to_enu(vehicle::ned_yaw_of(wxyz));
  }
  if (n > 0) dds_return_loan(p.px4_odom, buf, n);
}

class VehicleProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    bin_ = test::adit_binary();
    ASSERT_FALSE(bin_.empty());
    dir_ = test::make_temp_dir();
  }
  void TearDown() override {
    if (!dir_.empty()) test::run_command("rm -rf '" + dir_ + "'");
  }
  std::string bin_, dir_;
};

TEST_F(VehicleProcess, BadOptionsExit2NamingTheProblem) {
  struct Case {
    std::string args;
    std::string says;
  };
  const Case cases[] = {
      {"--scan-hz 0", "--scan-hz"},
      {"--scan-hz banana", "--scan-hz"},
      {"--max-time -3", "--max-time"},
      {"--namespace 9drone", "namespace"},
      {"--namespace 'a//b'", "namespace"},
      {"--world no_such_world.yaml", "no_such_world.yaml"},
      {"--frobnicate", "--frobnicate"},
      {"--seed", "--seed needs a value"},
      {"--malformed -1", "--malformed"},
      {"--malformed 5000", "--malformed"},
      {"--summary /no/such/dir/s.json", "/no/such/dir"},
  };
  for (const Case& c : cases) {
    const test::CommandResult r = test::run_command(bin_ + " vehicle " + c.args + " 2>&1");
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << ": " << r.output;
  }
  const test::CommandResult help = test::run_command(bin_ + " vehicle --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("rt/NS/scan"), std::string::npos);
}

// Flies towards a setpoint half a metre ahead, then hovers and is told "done": exits 0.
TEST_F(VehicleProcess, FliesSetpointsAndExitsOnDone) {
  set_env(152);
  Peer peer;
  ASSERT_NO_FATAL_FAILURE(peer.open("vt_ros"));
  const std::string summary = dir_ + "/s.json";
  Child child = spawn({bin_, "vehicle", "--namespace", "vt_ros", "--scan-hz", "40", "--max-time", "25",
                       "--summary", summary, "--picture", dir_ + "/p.png"},
                      dir_ + "/log.txt");
  Seen seen;
  Eigen::Vector3d start = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d goal = Eigen::Vector3d::Constant(NAN);
  bool done_sent = false;
  const auto until = Clock::now() + std::chrono::seconds(25);
  while (Clock::now() < until && child_running(child)) {
    take_scans(peer, seen);
    take_odometry(peer, seen);
    if (seen.odometry > 0 && seen.scans > 0 && !start.allFinite()) {
      start = seen.position;
      goal = start + 0.5 * Eigen::Vector3d(std::cos(seen.yaw), std::sin(seen.yaw), 0.0);
    }
    if (start.allFinite()) {
      const bool arrived = (seen.position - start).norm() > 0.3;
      peer.send_setpoint(arrived || done_sent ? seen.position : goal);
      if (arrived) done_sent = true;
      peer.send_status(done_sent ? "done" : "explore");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const int code = wait_child(child, std::chrono::seconds(5));
  ASSERT_EQ(code, 0) << read_file(dir_ + "/log.txt");
  EXPECT_TRUE(done_sent) << "the vehicle never moved 0.3 m towards its setpoint";
  EXPECT_GT(seen.scans, 0u);
  EXPECT_GT(seen.odometry, 0u);
  EXPECT_TRUE(seen.scan_ok) << seen.scan_problem;
  EXPECT_TRUE(seen.odom_ok) << seen.odom_problem;

  const Json s = Json::parse(read_file(summary));
  for (const char* key : {"world", "seed", "exploration_time_s", "distance_m", "avg_speed_mps", "collisions",
                          "min_clearance_m", "explored_fraction", "explored_fraction_vehicle_disc", "reach_radius_m",
                          "returned_home", "finished", "namespace",
                          "scans_published", "odometry_published", "setpoints_received", "statuses_received",
                          "last_state"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["finished"], true);
  EXPECT_EQ(s["interrupted"], false);
  EXPECT_EQ(s["last_state"], "done");
  EXPECT_EQ(s["namespace"], "vt_ros");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_EQ(s["returned_home"], true);  // half a metre from the start
  EXPECT_GT(s["distance_m"].get<double>(), 0.25);
  EXPECT_GT(s["explored_fraction"].get<double>(), 0.0);
  EXPECT_GE(s["scans_published"].get<uint64_t>(), seen.scans);
  EXPECT_GT(s["setpoints_received"].get<uint64_t>(), 0u);
  EXPECT_EQ(s["setpoints_rejected"], 0);
  EXPECT_GT(s["statuses_received"].get<uint64_t>(), 0u);
  EXPECT_FALSE(read_file(dir_ + "/p.png").empty());
}

// PX4: NED odometry; trajectory setpoints are flown only after the offboard stream.
TEST_F(VehicleProcess, Px4FliesTrajectorySetpointsAfterOffboard) {
  set_env(153);
  Peer peer;
  ASSERT_NO_FATAL_FAILURE(peer.open("vt_px4"));
  const std::string summary = dir_ + "/s.json";
  Child child = spawn({bin_, "vehicle", "--px4", "--namespace", "vt_px4", "--max-time", "25", "--summary", summary},
                      dir_ + "/log.txt");
  Seen seen;
  Eigen::Vector3d start = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d goal = Eigen::Vector3d::Constant(NAN);
  bool done_sent = false;
  bool moved_early = false;  // moved before the offboard stream could have lasted 1 s
  const auto until = Clock::now() + std::chrono::seconds(25);
  Clock::time_point first_offboard{};
  while (Clock::now() < until && child_running(child)) {
    take_scans(peer, seen);
    take_px4_odometry(peer, seen);
    if (seen.odometry > 0 && seen.scans > 0 && !start.allFinite()) {
      start = seen.position;
      goal = start + 0.5 * Eigen::Vector3d(std::cos(seen.yaw), std::sin(seen.yaw), 0.0);
      first_offboard = Clock::now();
    }
    if (start.allFinite()) {
      peer.send_offboard();
      // Setpoints from the first offboard sample on: the vehicle must wait for the stream.
      const bool arrived = (seen.position - start).norm() > 0.3;
      if (arrived && Clock::now() - first_offboard < std::chrono::milliseconds(900)) moved_early = true;
      peer.send_trajectory(vehicle::enu_to_ned(arrived || done_sent ? seen.position : goal));
      if (arrived) done_sent = true;
      peer.send_status(done_sent ? "done" : "explore");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const int code = wait_child(child, std::chrono::seconds(5));
  ASSERT_EQ(code, 0) << read_file(dir_ + "/log.txt");
  EXPECT_TRUE(done_sent);
  EXPECT_FALSE(moved_early) << "flew trajectory setpoints before the offboard stream lasted 1 s";
  EXPECT_TRUE(seen.scan_ok) << seen.scan_problem;
  EXPECT_TRUE(seen.odom_ok) << seen.odom_problem;
  const Json s = Json::parse(read_file(summary));
  ASSERT_TRUE(s.contains("px4"));
  EXPECT_GT(s["px4"]["offboard_samples"].get<uint64_t>(), 0u);
  EXPECT_GT(s["px4"]["trajectory_setpoints"].get<uint64_t>(), 0u);
  EXPECT_EQ(s["px4"]["offboard_before_first_setpoint"], true);
  EXPECT_EQ(s["px4"]["setpoint_z_negative"], true);
  EXPECT_EQ(s["finished"], true);
  EXPECT_EQ(s["collisions"], 0);
}

// Waits (bounded) until the writer has matched a reader: then reliable samples arrive.
bool matched(dds_entity_t writer) {
  const auto until = Clock::now() + std::chrono::seconds(10);
  dds_publication_matched_status_t pm{};
  while (Clock::now() < until) {
    dds_get_publication_matched_status(writer, &pm);
    if (pm.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Untrusted input: setpoints and statuses that are wrong in one way each are counted and
// ignored; the vehicle never moves on them.
TEST_F(VehicleProcess, RefusesBadSetpointsAndStatuses) {
  set_env(156);
  Peer peer;
  ASSERT_NO_FATAL_FAILURE(peer.open("vt_untrusted"));
  const std::string summary = dir_ + "/s.json";
  Child child = spawn({bin_, "vehicle", "--namespace", "vt_untrusted", "--max-time", "25", "--summary", summary,
                       "--quiet"},
                      dir_ + "/log.txt");
  ASSERT_TRUE(matched(peer.setpoint) && matched(peer.status)) << read_file(dir_ + "/log.txt");
  Seen seen;
  const auto until = Clock::now() + std::chrono::seconds(10);
  while (seen.odometry == 0 && Clock::now() < until) {
    take_odometry(peer, seen);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(seen.odometry, 0u);
  const Eigen::Vector3d ahead = seen.position + Eigen::Vector3d(std::cos(seen.yaw), std::sin(seen.yaw), 0.0);
  char odom_frame[] = "odom";
  char map_frame[] = "map";
  const int64_t now = rt::real_now_ns();
  const auto stamped = [&](const Eigen::Vector3d& p, char* frame, int32_t sec) {
    geometry_msgs_msg_dds__PoseStamped_ sp{};
    sp.header.stamp = {sec, static_cast<uint32_t>(now % 1000000000)};
    sp.header.frame_id = frame;
    sp.pose.position = {p.x(), p.y(), p.z()};
    sp.pose.orientation = {0.0, 0.0, 0.0, 1.0};
    return sp;
  };
  const auto sec = static_cast<int32_t>(now / 1000000000);
  const geometry_msgs_msg_dds__PoseStamped_ bad[] = {
      stamped(Eigen::Vector3d(NAN, ahead.y(), ahead.z()), odom_frame, sec),
      stamped(Eigen::Vector3d(ahead.x(), INFINITY, ahead.z()), odom_frame, sec),
      stamped(ahead, map_frame, sec),
      stamped(Eigen::Vector3d(1e9, 0.0, 1.0), odom_frame, sec),
      stamped(ahead, odom_frame, -5),
  };
  for (const auto& sp : bad) EXPECT_EQ(dds_write(peer.setpoint, &sp), DDS_RETCODE_OK);
  for (const char* state : {"bogus", "", "DONE", "done "}) peer.send_status(state);
  peer.send_status("done");  // the one good sample: ends the run, the vehicle never moved
  const int code = wait_child(child, std::chrono::seconds(20));
  ASSERT_EQ(code, 0) << read_file(dir_ + "/log.txt");
  const Json s = Json::parse(read_file(summary));
  EXPECT_EQ(s["setpoints_received"], 0);
  EXPECT_EQ(s["setpoints_rejected"], 5);
  EXPECT_EQ(s["statuses_rejected"], 4);
  EXPECT_EQ(s["statuses_received"], 1);
  EXPECT_LT(s["distance_m"].get<double>(), 0.01);
  EXPECT_EQ(s["finished"], true);
}

// Two vehicles on one domain under different namespaces: each hears its own planner only.
TEST_F(VehicleProcess, TwoNamespacesWithoutCrosstalk) {
  set_env(157);
  Peer a, b;
  ASSERT_NO_FATAL_FAILURE(a.open("vt_a"));
  ASSERT_NO_FATAL_FAILURE(b.open("fleet/vt_b"));
  Child va = spawn({bin_, "vehicle", "--namespace", "vt_a", "--max-time", "25", "--summary", dir_ + "/a.json",
                    "--quiet"},
                   dir_ + "/a.txt");
  Child vb = spawn({bin_, "vehicle", "--namespace", "/fleet/vt_b", "--max-time", "25", "--summary",
                    dir_ + "/b.json", "--quiet"},
                   dir_ + "/b.txt");
  Seen seen_a, seen_b;
  Eigen::Vector3d start = Eigen::Vector3d::Constant(NAN), goal = start;
  bool done_sent = false;
  const auto until = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < until && child_running(va)) {
    take_odometry(a, seen_a);
    take_odometry(b, seen_b);
    if (seen_a.odometry > 0 && !start.allFinite()) {
      start = seen_a.position;
      goal = start + 0.5 * Eigen::Vector3d(std::cos(seen_a.yaw), std::sin(seen_a.yaw), 0.0);
    }
    if (start.allFinite()) {
      const bool arrived = (seen_a.position - start).norm() > 0.3;
      a.send_setpoint(arrived || done_sent ? seen_a.position : goal);
      if (arrived) done_sent = true;
      a.send_status(done_sent ? "done" : "explore");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(wait_child(va, std::chrono::seconds(5)), 0) << read_file(dir_ + "/a.txt");
  EXPECT_TRUE(child_running(vb)) << "vehicle B stopped on A's status";
  ASSERT_TRUE(matched(b.status));
  b.send_status("done");
  ASSERT_EQ(wait_child(vb, std::chrono::seconds(15)), 0) << read_file(dir_ + "/b.txt");
  const Json sa = Json::parse(read_file(dir_ + "/a.json"));
  const Json sb = Json::parse(read_file(dir_ + "/b.json"));
  EXPECT_EQ(sa["namespace"], "vt_a");
  EXPECT_EQ(sb["namespace"], "fleet/vt_b");
  EXPECT_GT(sa["distance_m"].get<double>(), 0.25);
  EXPECT_GT(sa["setpoints_received"].get<uint64_t>(), 0u);
  EXPECT_EQ(sb["setpoints_received"], 0);
  EXPECT_EQ(sb["statuses_received"], 1);
  EXPECT_LT(sb["distance_m"].get<double>(), 0.01);
  EXPECT_GT(seen_b.odometry, 0u);
}

// The throwaway planner's checks (the product's input_check.h), per topic, keeping the last
// stamps of accepted samples only.
struct Classifier {
  int64_t last_scan_ns = 0, last_odom_ns = 0;
  std::map<std::string, uint64_t> rejected;
  std::map<dds_instance_handle_t, uint64_t> accepted_by_writer, rejected_by_writer;

  void count(vehicle::RejectReason r, dds_instance_handle_t writer) {
    if (r == vehicle::RejectReason::kCount) {
      ++accepted_by_writer[writer];
    } else {
      ++rejected[vehicle::reject_reason_name(r)];
      ++rejected_by_writer[writer];
    }
  }
  vehicle::RejectReason stamp(int32_t sec, uint32_t nsec, int64_t& last) const {
    int64_t ns = 0;
    if (!vehicle::stamp_to_ns(sec, nsec, ns)) return vehicle::RejectReason::kBadStamp;
    return vehicle::check_stamp(ns, last, rt::real_now_ns(), 1.0);
  }
  void scan(const sensor_msgs_msg_dds__LaserScan_& s, dds_instance_handle_t w) {
    int64_t ns = 0;
    vehicle::RejectReason r = vehicle::RejectReason::kCount;
    if (!vehicle::stamp_to_ns(s.header.stamp.sec, s.header.stamp.nanosec, ns)) r = vehicle::RejectReason::kBadStamp;
    if (r == vehicle::RejectReason::kCount && std::strcmp(s.header.frame_id, "base_link") != 0) {
      r = vehicle::RejectReason::kWrongFrame;
    }
    if (r == vehicle::RejectReason::kCount) {
      r = vehicle::check_scan(s.angle_min, s.angle_max, s.angle_increment, s.range_min, s.range_max, s.ranges._length);
    }
    if (r == vehicle::RejectReason::kCount) r = vehicle::check_stamp(ns, last_scan_ns, rt::real_now_ns(), 1.0);
    if (r == vehicle::RejectReason::kCount) last_scan_ns = ns;
    count(r, w);
  }
  void odom(const nav_msgs_msg_dds__Odometry_& o, dds_instance_handle_t w) {
    int64_t ns = 0;
    vehicle::RejectReason r = vehicle::RejectReason::kCount;
    if (!vehicle::stamp_to_ns(o.header.stamp.sec, o.header.stamp.nanosec, ns)) r = vehicle::RejectReason::kBadStamp;
    const auto& q = o.pose.pose.orientation;
    const auto& p = o.pose.pose.position;
    if (r == vehicle::RejectReason::kCount) {
      r = vehicle::check_pose(Eigen::Vector3d(p.x, p.y, p.z), Eigen::Vector4d(q.x, q.y, q.z, q.w));
    }
    if (r == vehicle::RejectReason::kCount &&
        (std::strcmp(o.header.frame_id, "odom") != 0 || std::strcmp(o.child_frame_id, "base_link") != 0)) {
      r = vehicle::RejectReason::kWrongFrame;
    }
    if (r == vehicle::RejectReason::kCount) r = vehicle::check_stamp(ns, last_odom_ns, rt::real_now_ns(), 1.0);
    if (r == vehicle::RejectReason::kCount) last_odom_ns = ns;
    count(r, w);
  }
  void px4_odom(const px4_msgs_msg_dds__VehicleOdometry_& o, dds_instance_handle_t w) {
    vehicle::RejectReason r = vehicle::RejectReason::kCount;
    const auto ns = static_cast<int64_t>(o.timestamp) * 1000;
    if (o.timestamp == 0) r = vehicle::RejectReason::kBadStamp;
    if (r == vehicle::RejectReason::kCount) {
      r = vehicle::check_pose(Eigen::Vector3d(o.position[0], o.position[1], o.position[2]),
                              Eigen::Vector4d(o.q[1], o.q[2], o.q[3], o.q[0]));
    }
    if (r == vehicle::RejectReason::kCount && o.pose_frame != 1) r = vehicle::RejectReason::kWrongFrame;
    if (r == vehicle::RejectReason::kCount) r = vehicle::check_stamp(ns, last_odom_ns, rt::real_now_ns(), 1.0);
    if (r == vehicle::RejectReason::kCount) last_odom_ns = ns;
    count(r, w);
  }
};

class VehicleMalformed : public VehicleProcess, public ::testing::WithParamInterface<bool> {};

TEST_P(VehicleMalformed, CycleThroughEveryReason) {
  const bool px4 = GetParam();
  set_env(px4 ? 155 : 154);
  Peer peer;
  ASSERT_NO_FATAL_FAILURE(peer.open("vt_bad"));
  const std::string summary = dir_ + "/s.json";
  std::vector<std::string> args = {bin_, "vehicle", "--namespace", "vt_bad", "--malformed", "40", "--max-time",
                                   "25", "--summary", summary, "--quiet"};
  if (px4) args.emplace_back("--px4");
  Child child = spawn(args, dir_ + "/log.txt");
  Classifier classify;
  const auto until = Clock::now() + std::chrono::seconds(25);
  uint64_t rejected_total = 0;
  while (Clock::now() < until && child_running(child)) {
    void* buf[16] = {};
    dds_sample_info_t info[16];
    dds_return_t n = dds_take(peer.scan, buf, info, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (info[i].valid_data) {
        classify.scan(*static_cast<const sensor_msgs_msg_dds__LaserScan_*>(buf[i]), info[i].publication_handle);
      }
    }
    if (n > 0) dds_return_loan(peer.scan, buf, n);
    for (auto& b : buf) b = nullptr;
    const dds_entity_t odom_reader = px4 ? peer.px4_odom : peer.odom;
    n = dds_take(odom_reader, buf, info, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      if (px4) {
        classify.px4_odom(*static_cast<const px4_msgs_msg_dds__VehicleOdometry_*>(buf[i]), info[i].publication_handle);
      } else {
        classify.odom(*static_cast<const nav_msgs_msg_dds__Odometry_*>(buf[i]), info[i].publication_handle);
      }
    }
    if (n > 0) dds_return_loan(odom_reader, buf, n);
    rejected_total = 0;
    for (const auto& [reason, count] : classify.rejected) rejected_total += count;
    // Enough for two cycles of the 15 faults; then "done" (the vehicle never moved).
    peer.send_status(rejected_total >= 30 ? "done" : "explore");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const int code = wait_child(child, std::chrono::seconds(5));
  ASSERT_EQ(code, 0) << read_file(dir_ + "/log.txt");
  const Json s = Json::parse(read_file(summary));
  ASSERT_TRUE(s.contains("malformed_sent")) << s.dump();
  const Json& sent = s["malformed_sent"];
  for (const char* reason : {"non_finite_pose", "non_unit_quaternion", "bad_stamp", "stamp_backwards",
                             "stamp_future", "wrong_frame", "bad_angle_increment", "bad_scan_geometry",
                             "ranges_length"}) {
    ASSERT_TRUE(sent.contains(reason)) << reason;
    EXPECT_GT(sent[reason].get<uint64_t>(), 0u) << reason;
    EXPECT_GT(classify.rejected[reason], 0u) << reason << " never seen here";
    EXPECT_LE(classify.rejected[reason], sent[reason].get<uint64_t>()) << reason;
  }
  // Exactly what was classified: every rejection has the reason the vehicle meant.
  for (const auto& [reason, count] : classify.rejected) {
    EXPECT_TRUE(sent.contains(reason)) << "rejected for " << reason << ", which was never sent";
  }
  // Two writers: the good stream, all accepted, and the malformed one, all rejected.
  uint64_t good_writers = 0, bad_writers = 0;
  for (const auto& [writer, accepted] : classify.accepted_by_writer) {
    if (classify.rejected_by_writer.count(writer) == 0) {
      ++good_writers;
    } else {
      ADD_FAILURE() << "a writer had " << accepted << " samples accepted and "
                    << classify.rejected_by_writer[writer] << " rejected";
    }
  }
  for (const auto& [writer, rejected] : classify.rejected_by_writer) {
    if (classify.accepted_by_writer.count(writer) == 0) ++bad_writers;
  }
  EXPECT_EQ(good_writers, 2u) << "scan and odometry of the good stream, never rejected";
  EXPECT_EQ(bad_writers, 2u) << "scan and odometry of the malformed stream, never accepted";
  EXPECT_GE(s["malformed_sent_total"].get<uint64_t>(), rejected_total);
}

INSTANTIATE_TEST_SUITE_P(RosAndPx4, VehicleMalformed, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Px4" : "Ros"; });

}  // namespace
}  // namespace adit::dds
