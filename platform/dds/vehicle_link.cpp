#include "platform/dds/vehicle_link.h"

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>

#include <dds/ddsc/dds_loan_api.h>  // dds_is_shared_memory_available

#include "platform/dds/vehicle_topics.h"
#include "platform/rt/clock.h"
#include "platform/vehicle/flight_choice.h"
#include "platform/vehicle/pose_history.h"
#include "platform/vehicle/px4_frames.h"
#include "platform/vehicle/scan_model.h"
#include "platform/vehicle/setpoint.h"

namespace adit::dds {
namespace {

using vehicle::RejectReason;

builtin_interfaces_msg_dds__Time_ ros_time(int64_t ns) noexcept {
  builtin_interfaces_msg_dds__Time_ t{};
  if (ns < 0) ns = 0;
  t.sec = static_cast<int32_t>(std::min<int64_t>(ns / 1000000000, std::numeric_limits<int32_t>::max()));
  t.nanosec = static_cast<uint32_t>(ns % 1000000000);
  return t;
}

// A C string from a DDS sample (Cyclone gives NULL for an absent string).
const char* str_or_empty(const char* s) noexcept { return s == nullptr ? "" : s; }

LinkPercentiles percentiles_of(std::vector<float> v) {
  LinkPercentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    // Nearest rank: the smallest value with at least q of the values at or below it.
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return static_cast<double>(v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)]);
  };
  p.p50 = at(0.5);
  p.p99 = at(0.99);
  p.p999 = at(0.999);
  p.max = static_cast<double>(v.back());
  return p;
}

}  // namespace

const char* planner_state_name(PlannerState state) noexcept {
  switch (state) {
    case PlannerState::kExplore: return "explore";
    case PlannerState::kReturn: return "return";
    case PlannerState::kHome: return "home";
    case PlannerState::kHold: return "hold";
    case PlannerState::kDone: return "done";
  }
  return "explore";
}

// ---------------------------------------------------------------------------------------
struct VehicleLink::Impl {
  // A scan with its pose, as the reader hands it over (trivially copyable for the queue).
  struct ScanRecord {
    int64_t stamp_ns = 0;          // the scan's stamp, CLOCK_REALTIME ns
    double pose[4] = {0, 0, 0, 0}; // x, y, z (m), yaw (rad): the laser's origin and heading
    float ranges[vehicle::kModelBeams] = {};
  };
  struct PoseRecord {
    int64_t stamp_ns = 0;
    Pose pose{};
  };
  struct PlanRecord {
    uint64_t frame = 0;
    int64_t release_ns = 0;
    int64_t stamp_ns = 0;
    bool usable = false;
    uint32_t count = 0;
    std::vector<Eigen::Vector3d> points;
    bool has_hold = false;            // where to hover if the plan failed
    Eigen::Vector3d hold = Eigen::Vector3d::Zero();
  };
  struct DecisionRecord {
    PlannerState state = PlannerState::kExplore;
    bool trail = false;
    uint32_t count = 0;
    std::vector<Eigen::Vector3d> points;
  };

  Impl(const VehicleLinkConfig& c, OccupancyGridSource* m)
      : config(c),
        map_source(m),
        backlog(c.backlog_capacity),
        newest_scan(ScanRecord{}),
        newest_pose(PoseRecord{}),
        plans(PlanRecord{0, 0, 0, false, 0, std::vector<Eigen::Vector3d>(c.max_path_points), false,
                         Eigen::Vector3d::Zero()}),
        decisions(DecisionRecord{PlannerState::kExplore, false, 0, std::vector<Eigen::Vector3d>(c.max_path_points)}) {
    fly.assign(c.max_path_points, Eigen::Vector3d::Zero());
    path_poses.assign(c.max_path_points, geometry_msgs_msg_dds__PoseStamped_{});
    setpoint_latency_ms.reserve(c.latency_capacity);
    scan_age_ms.reserve(c.latency_capacity);
    if (m != nullptr) grid.cells.assign(c.vehicle.map_max_cells, -1);
  }

  VehicleLinkConfig config;
  OccupancyGridSource* map_source;
  VehicleLink* link = nullptr;
  dds_entity_t scan_reader = 0, odom_reader = 0, waitset = 0;
  dds_entity_t path_writer = 0, setpoint_writer = 0, status_writer = 0, map_writer = 0;
  dds_entity_t offboard_writer = 0, trajectory_writer = 0;

  // adit-dds-in -> release / map / out.
  SpscQueue<ScanRecord> backlog;
  LatestValue<ScanRecord> newest_scan;
  LatestValue<PoseRecord> newest_pose;
  std::atomic<int64_t> last_odom_mono_ns{0};
  std::atomic<int64_t> last_scan_mono_ns{0};
  std::atomic<bool> has_first_odometry{false};
  Pose first_odometry{};  // written once before has_first_odometry
  // A* / explorer -> adit-dds-out.
  LatestValue<PlanRecord> plans;
  LatestValue<DecisionRecord> decisions;

  // adit-dds-in's own state.
  vehicle::PoseHistory history;
  LaserScan model_scan{};  // the scan model of the sample being converted
  int64_t last_odom_stamp_ns = 0;
  int64_t last_scan_stamp_ns = 0;

  // adit-dds-out's own state.
  std::vector<Eigen::Vector3d> fly;  // the path flown now
  uint32_t fly_count = 0;
  bool plan_usable = false;
  PlannerState state = PlannerState::kExplore;
  int64_t answered_stamp_ns = 0;     // stamp of the scan the current path answers
  bool holding = false;
  bool hold_valid = false;  // hold_pose is a pose the vehicle reported
  Pose hold_pose{};
  Pose vehicle_pose{};
  bool has_vehicle_pose = false;
  std::vector<geometry_msgs_msg_dds__PoseStamped_> path_poses;
  OccupancyGridBuffer grid;
  std::vector<float> setpoint_latency_ms;  // adit-dds-out

  std::vector<float> scan_age_ms;  // release thread
  int64_t mono_to_real_ns = 0;

  std::atomic<bool> running{false};
  rt::RtThread in_thread;
  rt::RtThread out_thread;

  bool stale(int64_t now_mono) const noexcept {
    const int64_t odom = last_odom_mono_ns.load(std::memory_order_acquire);
    const int64_t scan = last_scan_mono_ns.load(std::memory_order_acquire);
    return odom == 0 || scan == 0 ||
           static_cast<double>(now_mono - odom) > config.vehicle.odom_timeout_s * 1e9 ||
           static_cast<double>(now_mono - scan) > config.vehicle.scan_timeout_s * 1e9;
  }

  // --- adit-dds-in -----------------------------------------------------------------
  void in_loop() noexcept;
  void take_all(dds_entity_t reader, bool odometry) noexcept;
  void on_odometry(const nav_msgs_msg_dds__Odometry_& m) noexcept;
  void on_px4_odometry(const px4_msgs_msg_dds__VehicleOdometry_& m) noexcept;
  void accept_pose(int64_t stamp_ns, const Pose& pose) noexcept;
  void on_scan(const sensor_msgs_msg_dds__LaserScan_& m) noexcept;
  void reject(RejectReason r) noexcept { link->rejects_.count(r); }

  // --- adit-dds-out ----------------------------------------------------------------
  void out_loop() noexcept;
  void apply_inputs(int64_t now_mono) noexcept;
  void publish_path() noexcept;
  void publish_setpoint() noexcept;
  void publish_status() noexcept;
  void publish_offboard_mode() noexcept;
  void publish_map() noexcept;
  void write(dds_entity_t writer, const void* sample, std::atomic<uint64_t>& written) noexcept {
    if (dds_write(writer, sample) == DDS_RETCODE_OK) {
      written.fetch_add(1, std::memory_order_relaxed);
    } else {
      link->counters_.write_failures.fetch_add(1, std::memory_order_relaxed);
    }
  }
};

// ---------------------------------------------------------------------------------------
void VehicleLink::Impl::in_loop() noexcept {
  dds_attach_t triggered[2];
  while (running.load(std::memory_order_acquire)) {
    const dds_return_t n = dds_waitset_wait(waitset, triggered, 2, DDS_MSECS(10));
    if (n < 0) {
      link->counters_.take_errors.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    // Odometry first: a scan's pose is interpolated from the odometry around its stamp.
    take_all(odom_reader, true);
    take_all(scan_reader, false);
  }
}

void VehicleLink::Impl::take_all(dds_entity_t reader, bool odometry) noexcept {
  constexpr int kBatch = 16;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t got = dds_take(reader, samples, infos, kBatch, kBatch);
    if (got < 0) {
      link->counters_.take_errors.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    for (dds_return_t i = 0; i < got; ++i) {
      if (!infos[i].valid_data) continue;
      if (!odometry) {
        on_scan(*static_cast<const sensor_msgs_msg_dds__LaserScan_*>(samples[i]));
      } else if (config.px4) {
        on_px4_odometry(*static_cast<const px4_msgs_msg_dds__VehicleOdometry_*>(samples[i]));
      } else {
        on_odometry(*static_cast<const nav_msgs_msg_dds__Odometry_*>(samples[i]));
      }
    }
    if (got > 0) dds_return_loan(reader, samples, got);
    if (got < kBatch) return;
  }
}

void VehicleLink::Impl::on_odometry(const nav_msgs_msg_dds__Odometry_& m) noexcept {
  if (!vehicle::frame_is(str_or_empty(m.header.frame_id), config.vehicle.odom_frame) ||
      !vehicle::frame_is(str_or_empty(m.child_frame_id), config.vehicle.base_frame)) {
    return reject(RejectReason::kWrongFrame);
  }
  int64_t stamp = 0;
  if (!vehicle::stamp_to_ns(m.header.stamp.sec, m.header.stamp.nanosec, stamp)) return reject(RejectReason::kBadStamp);
  const auto& p = m.pose.pose;
  const Eigen::Vector3d position(p.position.x, p.position.y, p.position.z);
  const Eigen::Vector4d q(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
  if (RejectReason r = vehicle::check_pose(position, q); r != RejectReason::kCount) return reject(r);
  if (RejectReason r = vehicle::check_stamp(stamp, last_odom_stamp_ns, rt::real_now_ns(), config.vehicle.max_future_s);
      r != RejectReason::kCount) {
    return reject(r);
  }
  Pose pose;
  pose.position_m = position;
  pose.yaw_rad = vehicle::yaw_of(q);
  accept_pose(stamp, pose);
}

void VehicleLink::Impl::on_px4_odometry(const px4_msgs_msg_dds__VehicleOdometry_& m) noexcept {
  // pose_frame 1 NED or 2 FRD (a local frame with an arbitrary heading, converted alike).
  if (m.pose_frame != 1 && m.pose_frame != 2) return reject(RejectReason::kWrongFrame);
  const uint64_t us = m.timestamp_sample != 0 ? m.timestamp_sample : m.timestamp;
  if (us == 0 || us > static_cast<uint64_t>(std::numeric_limits<int64_t>::max() / 1000)) {
    return reject(RejectReason::kBadStamp);
  }
  const auto stamp = static_cast<int64_t>(us) * 1000;
  const Eigen::Vector3d ned(m.position[0], m.position[1], m.position[2]);
  const Eigen::Vector4d wxyz(m.q[0], m.q[1], m.q[2], m.q[3]);
  const Eigen::Vector4d xyzw(wxyz[1], wxyz[2], wxyz[3], wxyz[0]);
  // PX4 floats: a unit quaternion holds to ~1e-7, well inside the tolerance.
  if (RejectReason r = vehicle::check_pose(ned, xyzw); r != RejectReason::kCount) return reject(r);
  if (RejectReason r = vehicle::check_stamp(stamp, last_odom_stamp_ns, rt::real_now_ns(), config.vehicle.max_future_s);
      r != RejectReason::kCount) {
    return reject(r);
  }
  Pose pose;
  pose.position_m = vehicle::ned_to_enu(ned);
  pose.yaw_rad = vehicle::ned_yaw_to_enu(vehicle::ned_yaw_of(wxyz));
  accept_pose(stamp, pose);
}

void VehicleLink::Impl::accept_pose(int64_t stamp_ns, const Pose& pose) noexcept {
  last_odom_stamp_ns = stamp_ns;
  history.push(stamp_ns, pose);
  PoseRecord& r = newest_pose.back();
  r.stamp_ns = stamp_ns;
  r.pose = pose;
  newest_pose.publish();
  if (!has_first_odometry.load(std::memory_order_relaxed)) {
    first_odometry = pose;
    has_first_odometry.store(true, std::memory_order_release);
  }
  last_odom_mono_ns.store(rt::now_ns(), std::memory_order_release);
  link->counters_.odometry_accepted.fetch_add(1, std::memory_order_relaxed);
}

void VehicleLink::Impl::on_scan(const sensor_msgs_msg_dds__LaserScan_& m) noexcept {
  if (!vehicle::frame_is(str_or_empty(m.header.frame_id), config.vehicle.laser_frame)) {
    return reject(RejectReason::kWrongFrame);
  }
  int64_t stamp = 0;
  if (!vehicle::stamp_to_ns(m.header.stamp.sec, m.header.stamp.nanosec, stamp)) return reject(RejectReason::kBadStamp);
  const uint32_t n = m.ranges._length;
  if (n > 0 && m.ranges._buffer == nullptr) return reject(RejectReason::kRangesLength);
  if (RejectReason r = vehicle::check_scan(m.angle_min, m.angle_max, m.angle_increment, m.range_min,
                                           m.range_max, n);
      r != RejectReason::kCount) {
    return reject(r);
  }
  if (RejectReason r = vehicle::check_stamp(stamp, last_scan_stamp_ns, rt::real_now_ns(), config.vehicle.max_future_s);
      r != RejectReason::kCount) {
    return reject(r);
  }
  Pose odom;
  if (!history.at(stamp, static_cast<int64_t>(config.vehicle.odom_timeout_s * 1e9), odom)) {
    return reject(RejectReason::kNoPose);
  }
  last_scan_stamp_ns = stamp;
  // The laser's origin and heading in the odometry frame.
  const double c = std::cos(odom.yaw_rad), s = std::sin(odom.yaw_rad);
  const auto& off = config.vehicle.laser_offset_m;
  ScanRecord& rec = newest_scan.back();
  rec.stamp_ns = stamp;
  rec.pose[0] = odom.position_m.x() + c * off[0] - s * off[1];
  rec.pose[1] = odom.position_m.y() + s * off[0] + c * off[1];
  rec.pose[2] = odom.position_m.z() + off[2];
  rec.pose[3] = odom.yaw_rad;
  vehicle::ScanGeometry g;
  g.angle_min_rad = m.angle_min;
  g.angle_increment_rad = m.angle_increment;
  g.range_min_m = m.range_min;
  g.range_max_m = m.range_max;
  g.count = n;
  vehicle::resample_to_model(g, m.ranges._buffer, config.vehicle.laser_yaw_rad, model_scan);
  std::memcpy(rec.ranges, model_scan.ranges_m.data(), sizeof rec.ranges);
  if (!backlog.try_push(rec)) link->counters_.scans_backlog_lost.fetch_add(1, std::memory_order_relaxed);
  newest_scan.publish();
  last_scan_mono_ns.store(rt::now_ns(), std::memory_order_release);
  link->counters_.scans_accepted.fetch_add(1, std::memory_order_relaxed);
}

// ---------------------------------------------------------------------------------------
void VehicleLink::Impl::out_loop() noexcept {
  const auto period_ns = static_cast<int64_t>(1e9 / config.vehicle.setpoint_rate_hz);
  const auto map_period_ns = static_cast<int64_t>(1e9 / config.vehicle.map_rate_hz);
  int64_t next_stream = rt::now_ns();
  int64_t next_map = next_stream + map_period_ns;
  while (running.load(std::memory_order_acquire)) {
    const int64_t now = rt::now_ns();
    const bool new_plan = plans.take();
    if (newest_pose.take()) {
      vehicle_pose = newest_pose.front().pose;
      has_vehicle_pose = true;
    }
    // What to fly: the same rule as the simulator's closed loop (flight_choice.h).
    const bool over_home = has_vehicle_pose && has_first_odometry.load(std::memory_order_acquire) &&
                           (vehicle_pose.position_m - first_odometry.position_m).head<2>().norm() < vehicle::kOverHomeM;
    if (new_plan) {
      const PlanRecord& p = plans.front();
      plan_usable = p.usable;
      answered_stamp_ns = p.stamp_ns;
      const bool has_path = p.usable && p.count > 0;
      switch (vehicle::on_new_plan(state == PlannerState::kDone, over_home, has_path, p.has_hold)) {
        case vehicle::PlanMove::kFollow:
          fly_count = std::min<uint32_t>(p.count, static_cast<uint32_t>(fly.size()));
          std::copy(p.points.begin(), p.points.begin() + fly_count, fly.begin());
          break;
        case vehicle::PlanMove::kHold:
          fly[0] = p.hold;
          fly_count = 1;
          break;
        case vehicle::PlanMove::kHoverHere:
          if (has_vehicle_pose) {
            fly[0] = vehicle_pose.position_m;
            fly_count = 1;
          }
          break;
        case vehicle::PlanMove::kKeep: break;
      }
    }
    if (decisions.take()) {
      const DecisionRecord& d = decisions.front();
      state = d.state;
      if (vehicle::fly_trail(d.state == PlannerState::kDone, over_home, plan_usable, d.trail, d.count)) {
        fly_count = std::min<uint32_t>(d.count, static_cast<uint32_t>(fly.size()));
        std::copy(d.points.begin(), d.points.begin() + fly_count, fly.begin());
      }
    }
    const bool is_stale = stale(now);
    if (is_stale && !holding) {
      holding = true;
      hold_valid = has_vehicle_pose;
      hold_pose = vehicle_pose;
    } else if (!is_stale && holding) {
      holding = false;
    }
    if (holding && !hold_valid && has_vehicle_pose) {  // stale before any odometry: hold at the first
      hold_valid = true;
      hold_pose = vehicle_pose;
    }
    if (new_plan) {
      publish_path();
      publish_setpoint();
      const PlanRecord& p = plans.front();
      // A frame without a scan (stale inputs: stamp 0) answers nothing: not a latency.
      if (p.stamp_ns != 0 && setpoint_latency_ms.size() < setpoint_latency_ms.capacity()) {
        setpoint_latency_ms.push_back(static_cast<float>(static_cast<double>(rt::now_ns() - p.release_ns) * 1e-6));
      }
    }
    if (now >= next_stream) {
      next_stream += period_ns;
      if (next_stream < now) next_stream = now + period_ns;
      if (!new_plan) publish_setpoint();
      publish_status();
      if (config.px4) publish_offboard_mode();
    }
    if (map_source != nullptr && now >= next_map) {
      next_map = now + map_period_ns;
      publish_map();
    }
    rt::sleep_until_ns(now + 1000000);  // 1 ms: the setpoint leaves within ~1 ms of its plan
  }
}

void VehicleLink::Impl::publish_path() noexcept {
  nav_msgs_msg_dds__Path_ m{};
  m.header.stamp = ros_time(answered_stamp_ns);
  m.header.frame_id = const_cast<char*>(config.vehicle.odom_frame.c_str());
  for (uint32_t i = 0; i < fly_count; ++i) {
    geometry_msgs_msg_dds__PoseStamped_& p = path_poses[i];
    p.header = m.header;
    p.pose.position.x = fly[i].x();
    p.pose.position.y = fly[i].y();
    p.pose.position.z = fly[i].z();
    p.pose.orientation = geometry_msgs_msg_dds__Quaternion_{0.0, 0.0, 0.0, 1.0};
  }
  m.poses._buffer = path_poses.data();
  m.poses._length = fly_count;
  m.poses._maximum = static_cast<uint32_t>(path_poses.size());
  m.poses._release = false;
  write(path_writer, &m, link->counters_.paths_written);
}

void VehicleLink::Impl::publish_setpoint() noexcept {
  if (!has_vehicle_pose) return;  // no good odometry yet: nothing to hold or fly
  Pose sp;
  if (holding) {
    sp = hold_pose;
    link->counters_.hold_setpoints.fetch_add(1, std::memory_order_relaxed);
  } else if (fly_count == 0) {
    sp = vehicle_pose;  // no plan yet: hover where it is
  } else {
    sp = vehicle::setpoint_on_path(fly.data(), fly_count, vehicle_pose, config.vehicle.lookahead_m);
  }
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header.stamp = ros_time(holding || answered_stamp_ns == 0 ? rt::real_now_ns() : answered_stamp_ns);
  m.header.frame_id = const_cast<char*>(config.vehicle.odom_frame.c_str());
  m.pose.position.x = sp.position_m.x();
  m.pose.position.y = sp.position_m.y();
  m.pose.position.z = sp.position_m.z();
  m.pose.orientation.z = std::sin(0.5 * sp.yaw_rad);
  m.pose.orientation.w = std::cos(0.5 * sp.yaw_rad);
  write(setpoint_writer, &m, link->counters_.setpoints_written);
  if (config.px4) {
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    px4_msgs_msg_dds__TrajectorySetpoint_ t{};
    t.timestamp = static_cast<uint64_t>(rt::real_now_ns() / 1000);
    const Eigen::Vector3d ned = vehicle::enu_to_ned(sp.position_m);
    // Velocity feed-forward towards the setpoint, capped at setpoint.max_speed_mps (zero
    // while holding); acceleration, jerk and yaw rate are not controlled (NaN).
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (!holding) {
      const Eigen::Vector3d d = sp.position_m - vehicle_pose.position_m;
      const double dist = d.norm();
      if (dist > 1e-6) {
        const double speed = std::min(config.vehicle.max_speed_mps,
                                      dist * config.vehicle.max_speed_mps / config.vehicle.lookahead_m);
        v = d / dist * speed;
      }
    }
    const Eigen::Vector3d v_ned = vehicle::enu_to_ned(v);
    for (int k = 0; k < 3; ++k) {
      t.position[k] = static_cast<float>(ned[k]);
      t.velocity[k] = static_cast<float>(v_ned[k]);
      t.acceleration[k] = kNaN;
      t.jerk[k] = kNaN;
    }
    t.yaw = static_cast<float>(vehicle::enu_yaw_to_ned(sp.yaw_rad));
    t.yawspeed = kNaN;
    write(trajectory_writer, &t, link->counters_.px4_setpoints_written);
  }
}

void VehicleLink::Impl::publish_status() noexcept {
  // DONE stays DONE (the vehicle may well go quiet after it); before, stale inputs hold.
  const PlannerState shown = holding && state != PlannerState::kDone ? PlannerState::kHold : state;
  link->published_state_.store(static_cast<uint8_t>(shown), std::memory_order_relaxed);
  adit_msg_dds__PlannerStatus_ m{};
  m.header.stamp = ros_time(rt::real_now_ns());
  m.header.frame_id = const_cast<char*>(config.vehicle.odom_frame.c_str());
  std::snprintf(m.state, sizeof m.state, "%s", planner_state_name(shown));
  m.frame = link->frames_.load(std::memory_order_relaxed);
  m.stale_frames = link->counters_.stale_frames.load(std::memory_order_relaxed);
  m.rejected_samples = link->rejects_.total();
  const uint64_t accepted = link->counters_.scans_accepted.load(std::memory_order_relaxed);
  const uint64_t lost = link->counters_.scans_backlog_lost.load(std::memory_order_relaxed);
  m.scans_mapped = accepted >= lost ? accepted - lost : 0;
  write(status_writer, &m, link->counters_.statuses_written);
}

void VehicleLink::Impl::publish_offboard_mode() noexcept {
  px4_msgs_msg_dds__OffboardControlMode_ m{};
  m.timestamp = static_cast<uint64_t>(rt::real_now_ns() / 1000);
  m.position = true;  // position setpoints (velocity is feed-forward)
  write(offboard_writer, &m, link->counters_.px4_offboard_written);
}

void VehicleLink::Impl::publish_map() noexcept {
  if (!map_source->fill(grid) || grid.width == 0 || grid.height == 0) return;
  nav_msgs_msg_dds__OccupancyGrid_ m{};
  const int64_t now = rt::real_now_ns();
  m.header.stamp = ros_time(now);
  m.header.frame_id = const_cast<char*>(config.vehicle.odom_frame.c_str());
  m.info.map_load_time = ros_time(now);
  m.info.resolution = static_cast<float>(grid.resolution_m);
  m.info.width = grid.width;
  m.info.height = grid.height;
  m.info.origin.position.x = grid.origin_x_m;
  m.info.origin.position.y = grid.origin_y_m;
  m.info.origin.orientation.w = 1.0;
  m.data._buffer = grid.cells.data();
  m.data._length = grid.width * grid.height;
  m.data._maximum = static_cast<uint32_t>(grid.cells.size());
  m.data._release = false;
  write(map_writer, &m, link->counters_.maps_written);
}

// ---------------------------------------------------------------------------------------
Expected<std::unique_ptr<VehicleLink>> VehicleLink::create(const VehicleLinkConfig& config,
                                                           OccupancyGridSource* map) {
  if (Status v = config.vehicle.validate(); !v) return v.error();
  if (config.max_path_points == 0 || config.backlog_capacity == 0 || config.latency_capacity == 0) {
    return make_error("vehicle link: max_path_points, backlog_capacity and latency_capacity must be > 0");
  }
  Expected<DdsParticipant> participant = DdsParticipant::open(config.domain);
  if (!participant) return participant.error();
  auto impl = std::make_unique<Impl>(config, map);
  std::unique_ptr<VehicleLink> link(new VehicleLink(std::move(impl), std::move(*participant)));
  Impl& m = *link->impl_;
  m.link = link.get();
  const dds_entity_t pp = link->participant_.handle();
  const std::string& ns = config.ros_namespace;
  struct Endpoint {
    dds_entity_t* entity;
    VehicleTopic topic;
    bool reader;
    bool wanted;
  };
  const Endpoint endpoints[] = {
      {&m.scan_reader, VehicleTopic::kScan, true, true},
      {&m.odom_reader, config.px4 ? VehicleTopic::kPx4Odometry : VehicleTopic::kOdom, true, true},
      {&m.path_writer, VehicleTopic::kPath, false, true},
      {&m.setpoint_writer, VehicleTopic::kSetpoint, false, true},
      {&m.status_writer, VehicleTopic::kStatus, false, true},
      {&m.map_writer, VehicleTopic::kMap, false, map != nullptr},
      {&m.offboard_writer, VehicleTopic::kPx4OffboardMode, false, config.px4},
      {&m.trajectory_writer, VehicleTopic::kPx4TrajectorySetpoint, false, config.px4},
  };
  bool all_shm = true;
  for (const Endpoint& e : endpoints) {
    if (!e.wanted) continue;
    Expected<dds_entity_t> created = e.reader ? create_vehicle_reader(pp, e.topic, ns)
                                              : create_vehicle_writer(pp, e.topic, ns);
    if (!created) return created.error();
    *e.entity = *created;
    all_shm = all_shm && dds_is_shared_memory_available(*created);
  }
  link->shm_ = all_shm;
  m.waitset = dds_create_waitset(pp);
  if (m.waitset < 0) return make_error(std::string("DDS: dds_create_waitset failed: ") + dds_strretcode(m.waitset));
  for (dds_entity_t r : {m.odom_reader, m.scan_reader}) {
    const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
    if (cond < 0 || dds_waitset_attach(m.waitset, cond, r) != DDS_RETCODE_OK) {
      return make_error("DDS: cannot attach a read condition to the vehicle readers");
    }
  }
  return link;
}

VehicleLink::VehicleLink(std::unique_ptr<Impl> impl, DdsParticipant participant)
    : impl_(std::move(impl)), participant_(std::move(participant)) {}

VehicleLink::~VehicleLink() {
  stop();
  participant_.close();
}

Status VehicleLink::start() {
  if (impl_->running.exchange(true)) return {};
  impl_->mono_to_real_ns = rt::real_now_ns() - rt::now_ns();
  const int cpu = impl_->config.cpu_core;
  Status in = impl_->in_thread.start(rt::ThreadConfig{"adit-dds-in", cpu, rt::SchedPolicy::kOther, 0},
                                     [this] { impl_->in_loop(); });
  if (!in) {
    impl_->running.store(false);
    return in;
  }
  Status out = impl_->out_thread.start(rt::ThreadConfig{"adit-dds-out", cpu, rt::SchedPolicy::kOther, 0},
                                       [this] { impl_->out_loop(); });
  if (!out) {
    stop();
    return out;
  }
  return {};
}

void VehicleLink::stop() {
  if (!impl_->running.exchange(false)) return;
  impl_->in_thread.join();
  impl_->out_thread.join();
}

bool VehicleLink::wait_for_odometry(double timeout_s, Pose& first) const noexcept {
  const int64_t until = rt::now_ns() + static_cast<int64_t>(timeout_s * 1e9);
  while (!impl_->has_first_odometry.load(std::memory_order_acquire)) {
    if (rt::now_ns() >= until) return false;
    rt::sleep_until_ns(rt::now_ns() + 10000000);
  }
  first = impl_->first_odometry;
  return true;
}

bool VehicleLink::take_latest(int64_t release_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept {
  Impl& m = *impl_;
  m.newest_scan.take();
  if (m.stale(release_ns) || !m.newest_scan.has_value()) {
    counters_.stale_frames.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const Impl::ScanRecord& r = m.newest_scan.front();
  stamp_ns = r.stamp_ns;
  pose.position_m = Eigen::Vector3d(r.pose[0], r.pose[1], r.pose[2]);
  pose.yaw_rad = r.pose[3];
  scan.angle_min_rad = vehicle::kModelAngleMinRad;
  scan.angle_increment_rad = vehicle::kModelIncrementRad;
  scan.count = vehicle::kModelBeams;
  std::memcpy(scan.ranges_m.data(), r.ranges, sizeof r.ranges);
  if (m.scan_age_ms.size() < m.scan_age_ms.capacity()) {
    m.scan_age_ms.push_back(static_cast<float>(static_cast<double>(release_ns + m.mono_to_real_ns - r.stamp_ns) * 1e-6));
  }
  return true;
}

bool VehicleLink::take_unmapped(int64_t frame_stamp_ns, int64_t& stamp_ns, Pose& pose, LaserScan& scan) noexcept {
  Impl& m = *impl_;
  while (const Impl::ScanRecord* r = m.backlog.front()) {
    if (r->stamp_ns == frame_stamp_ns) {  // the frame's own scan: integrated by its frame
      m.backlog.pop();
      continue;
    }
    if (r->stamp_ns > frame_stamp_ns) return false;  // for a later frame
    stamp_ns = r->stamp_ns;
    pose.position_m = Eigen::Vector3d(r->pose[0], r->pose[1], r->pose[2]);
    pose.yaw_rad = r->pose[3];
    scan.angle_min_rad = vehicle::kModelAngleMinRad;
    scan.angle_increment_rad = vehicle::kModelIncrementRad;
    scan.count = vehicle::kModelBeams;
    std::memcpy(scan.ranges_m.data(), r->ranges, sizeof r->ranges);
    m.backlog.pop();
    return true;
  }
  return false;
}

void VehicleLink::set_plan(uint64_t frame, int64_t release_ns, int64_t stamp_ns, bool usable,
                           const Eigen::Vector3d* points, uint32_t count,
                           const Eigen::Vector3d* hold) noexcept {
  Impl::PlanRecord& r = impl_->plans.back();
  r.has_hold = hold != nullptr;
  if (hold != nullptr) r.hold = *hold;
  r.frame = frame;
  r.release_ns = release_ns;
  r.stamp_ns = stamp_ns;
  r.usable = usable;
  r.count = std::min<uint32_t>(count, static_cast<uint32_t>(r.points.size()));
  std::copy(points, points + r.count, r.points.begin());
  impl_->plans.publish();
}

void VehicleLink::set_decision(PlannerState state, bool trail, const Eigen::Vector3d* points,
                               uint32_t count) noexcept {
  Impl::DecisionRecord& r = impl_->decisions.back();
  r.state = state;
  r.trail = trail;
  r.count = std::min<uint32_t>(count, static_cast<uint32_t>(r.points.size()));
  std::copy(points, points + r.count, r.points.begin());
  impl_->decisions.publish();
}

uint64_t VehicleLink::samples_lost() const noexcept {
  uint64_t lost = 0;
  for (dds_entity_t r : {impl_->scan_reader, impl_->odom_reader}) {
    dds_sample_lost_status_t st{};
    if (dds_get_sample_lost_status(r, &st) == DDS_RETCODE_OK) lost += st.total_count;
  }
  return lost;
}

LinkPercentiles VehicleLink::setpoint_latency_ms() const { return percentiles_of(impl_->setpoint_latency_ms); }
LinkPercentiles VehicleLink::scan_age_ms() const { return percentiles_of(impl_->scan_age_ms); }

}  // namespace adit::dds
