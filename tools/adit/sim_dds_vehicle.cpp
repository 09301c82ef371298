#include "tools/adit/sim_dds_vehicle.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "platform/dds/transport.h"
#include "platform/dds/vehicle_topics.h"
#include "platform/vehicle/input_check.h"
#include "platform/vehicle/px4_frames.h"

namespace adit::cli {
namespace {

using dds::VehicleTopic;

constexpr char kOdomFrame[] = "odom";
constexpr char kBodyFrame[] = "base_link";
// Setpoints farther than this from the origin are refused as absurd (m); the sim worlds
// are a few hundred metres across.
constexpr double kMaxSetpointM = 1e5;
// PX4's offboard rule: the mode's stream must have lasted this long, with no gap longer
// than kOffboardMaxGapS (>= 2 Hz), before setpoints are flown.
constexpr double kOffboardWarmupS = 1.0;
constexpr double kOffboardMaxGapS = 0.5;
constexpr int kTakeBatch = 16;

void to_ros_time(int64_t ns, builtin_interfaces_msg_dds__Time_& t) noexcept {
  t.sec = static_cast<int32_t>(ns / 1000000000);
  t.nanosec = static_cast<uint32_t>(ns % 1000000000);
}

// A received C string compared within a bound: Cyclone's deserializer already guarantees
// the terminating NUL (it refuses strings without one), this is the second fence.
bool string_is(const char* got, const char* expected) noexcept {
  if (got == nullptr) return false;
  const std::size_t n = std::strlen(expected);
  return std::strncmp(got, expected, n + 1) == 0;
}

bool state_ok(const char (&state)[16]) noexcept {
  if (std::memchr(state, '\0', sizeof(state)) == nullptr) return false;
  for (const char* s : {"explore", "return", "home", "hold", "done"}) {
    if (std::strcmp(state, s) == 0) return true;
  }
  return false;
}

}  // namespace

struct SimDdsVehicle::Impl {
  SimDdsVehicleConfig config;
  dds::DdsParticipant participant;
  dds_entity_t scan_writer = 0;
  dds_entity_t odom_writer = 0;      // ROS odometry or PX4 vehicle_odometry
  dds_entity_t setpoint_reader = 0;  // ROS PoseStamped or PX4 TrajectorySetpoint
  dds_entity_t offboard_reader = 0;  // PX4 only
  dds_entity_t status_reader = 0;
  std::vector<float> ranges;         // the scan sample's buffer (max_beams)
  sensor_msgs_msg_dds__LaserScan_ scan{};
  nav_msgs_msg_dds__Odometry_ odom{};
  px4_msgs_msg_dds__VehicleOdometry_ px4_odom{};
  // PX4 offboard stream (CLOCK_MONOTONIC s; < 0: none).
  double offboard_first_s = -1.0;
  double offboard_last_s = -1.0;

  explicit Impl(dds::DdsParticipant p) : participant(std::move(p)) {}
};

SimDdsVehicle::SimDdsVehicle(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SimDdsVehicle::~SimDdsVehicle() = default;

Expected<std::unique_ptr<SimDdsVehicle>> SimDdsVehicle::open(const SimDdsVehicleConfig& config) {
  if (config.max_beams == 0 || config.max_beams > kMaxScanBeams) {
    return make_error("vehicle: max_beams = " + std::to_string(config.max_beams) + " must be in [1, " +
                      std::to_string(kMaxScanBeams) + "]");
  }
  auto participant = dds::DdsParticipant::open(config.domain);
  if (!participant) return participant.error();
  auto impl = std::make_unique<Impl>(std::move(*participant));
  impl->config = config;
  const dds_entity_t pp = impl->participant.handle();
  const auto endpoint = [&](VehicleTopic topic, bool reader, dds_entity_t& out) -> Status {
    auto e = reader ? dds::create_vehicle_reader(pp, topic, config.ns)
                    : dds::create_vehicle_writer(pp, topic, config.ns);
    if (!e) return e.error();
    out = *e;
    return {};
  };
  Status s = endpoint(VehicleTopic::kScan, false, impl->scan_writer);
  if (s) s = endpoint(config.px4 ? VehicleTopic::kPx4Odometry : VehicleTopic::kOdom, false, impl->odom_writer);
  if (s) s = endpoint(config.px4 ? VehicleTopic::kPx4TrajectorySetpoint : VehicleTopic::kSetpoint, true,
                      impl->setpoint_reader);
  if (s && config.px4) s = endpoint(VehicleTopic::kPx4OffboardMode, true, impl->offboard_reader);
  if (s) s = endpoint(VehicleTopic::kStatus, true, impl->status_reader);
  if (!s) return s.error();

  impl->ranges.assign(config.max_beams, 0.0f);
  auto& scan = impl->scan;
  scan.header.frame_id = const_cast<char*>(kBodyFrame);
  scan.time_increment = 0.0f;
  scan.scan_time = static_cast<float>(config.scan_period_s);
  scan.range_min = static_cast<float>(config.range_min_m);
  scan.range_max = static_cast<float>(config.range_max_m);
  scan.ranges._buffer = impl->ranges.data();
  scan.ranges._maximum = config.max_beams;
  scan.ranges._release = false;
  scan.intensities = {0, 0, nullptr, false};
  auto& odom = impl->odom;
  odom.header.frame_id = const_cast<char*>(kOdomFrame);
  odom.child_frame_id = const_cast<char*>(kBodyFrame);
  for (int i = 0; i < 36; i += 7) {  // a small diagonal: the simulator's odometry is exact
    odom.pose.covariance[i] = 1e-4;
    odom.twist.covariance[i] = 1e-4;
  }
  auto& px4 = impl->px4_odom;
  px4.pose_frame = 1;      // NED
  px4.velocity_frame = 1;  // NED
  for (int i = 0; i < 3; ++i) {
    px4.position_variance[i] = 1e-4f;
    px4.orientation_variance[i] = 1e-4f;
    px4.velocity_variance[i] = 1e-4f;
  }
  px4.reset_counter = 0;
  px4.quality = 100;
  return std::unique_ptr<SimDdsVehicle>(new SimDdsVehicle(std::move(impl)));
}

std::string SimDdsVehicle::transport_description() const {
  const dds::DdsParticipant& p = impl_->participant;
  return std::string("domain ") + std::to_string(p.domain_id()) + ", " + dds::config_source_name(p.source()) +
         " config" + (p.shm_configured() ? ", shared memory" : ", UDP");
}

bool SimDdsVehicle::planner_matched() const noexcept {
  for (dds_entity_t w : {impl_->scan_writer, impl_->odom_writer}) {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(w, &st) != DDS_RETCODE_OK || st.current_count == 0) return false;
  }
  return true;
}

void SimDdsVehicle::publish_scan(const LaserScan& in, int64_t stamp_real_ns) noexcept {
  Impl& m = *impl_;
  auto& s = m.scan;
  const uint32_t n = std::min(in.count, m.config.max_beams);
  to_ros_time(stamp_real_ns, s.header.stamp);
  s.angle_min = static_cast<float>(in.angle_min_rad);
  s.angle_increment = static_cast<float>(in.angle_increment_rad);
  s.angle_max = static_cast<float>(in.angle_min_rad + in.angle_increment_rad * (n > 0 ? n - 1 : 0));
  for (uint32_t i = 0; i < n; ++i) m.ranges[i] = in.ranges_m[i];
  s.ranges._length = n;
  if (dds_write(m.scan_writer, &s) < 0) {
    ++counters_.write_errors;
  } else {
    ++counters_.scans_published;
  }
}

void SimDdsVehicle::publish_odometry(const OdometryState& st, int64_t stamp_real_ns) noexcept {
  Impl& m = *impl_;
  dds_return_t rc = 0;
  if (!m.config.px4) {
    auto& o = m.odom;
    to_ros_time(stamp_real_ns, o.header.stamp);
    o.pose.pose.position = {st.position_m.x(), st.position_m.y(), st.position_m.z()};
    o.pose.pose.orientation = {0.0, 0.0, std::sin(0.5 * st.yaw_rad), std::cos(0.5 * st.yaw_rad)};
    // Twist in the body frame (REP 105: child_frame_id): the world velocity rotated by -yaw.
    const double c = std::cos(st.yaw_rad), s = std::sin(st.yaw_rad);
    const Eigen::Vector3d& v = st.velocity_mps;
    o.twist.twist.linear = {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
    o.twist.twist.angular = {0.0, 0.0, st.yaw_rate_radps};
    rc = dds_write(m.odom_writer, &o);
  } else {
    auto& o = m.px4_odom;
    const auto us = static_cast<uint64_t>(stamp_real_ns / 1000);
    o.timestamp = us;
    o.timestamp_sample = us;
    const Eigen::Vector3d p = vehicle::enu_to_ned(st.position_m);
    const Eigen::Vector3d v = vehicle::enu_to_ned(st.velocity_mps);
    const double yaw_ned = vehicle::enu_yaw_to_ned(st.yaw_rad);
    for (int i = 0; i < 3; ++i) {
      o.position[i] = static_cast<float>(p[i]);
      o.velocity[i] = static_cast<float>(v[i]);
    }
    // Body FRD to NED, level flight: a rotation by yaw_ned about NED's z (down).
    o.q[0] = static_cast<float>(std::cos(0.5 * yaw_ned));
    o.q[1] = 0.0f;
    o.q[2] = 0.0f;
    o.q[3] = static_cast<float>(std::sin(0.5 * yaw_ned));
    // FRD body rates: a CCW (ENU, about up) turn is a negative rate about FRD's down axis.
    o.angular_velocity[0] = 0.0f;
    o.angular_velocity[1] = 0.0f;
    o.angular_velocity[2] = static_cast<float>(-st.yaw_rate_radps);
    rc = dds_write(m.odom_writer, &o);
  }
  if (rc < 0) {
    ++counters_.write_errors;
  } else {
    ++counters_.odometry_published;
  }
}

void SimDdsVehicle::poll(double now_mono_s, VehicleInputs& in) noexcept {
  Impl& m = *impl_;
  in.new_setpoint = false;
  in.hold = false;
  in.new_status = false;
  void* buf[kTakeBatch];
  dds_sample_info_t info[kTakeBatch];

  // PX4 offboard mode first: a setpoint that arrives with the stream's 1 s mark counts.
  if (m.config.px4) {
    for (;;) {
      for (auto& b : buf) b = nullptr;
      const dds_return_t n = dds_take(m.offboard_reader, buf, info, kTakeBatch, kTakeBatch);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        const auto* o = static_cast<const px4_msgs_msg_dds__OffboardControlMode_*>(buf[i]);
        if (!o->position) continue;  // adit asks for position control only
        ++counters_.offboard_samples;
        if (m.offboard_last_s < 0.0 || now_mono_s - m.offboard_last_s > kOffboardMaxGapS) {
          m.offboard_first_s = now_mono_s;
        }
        m.offboard_last_s = now_mono_s;
      }
      dds_return_loan(m.offboard_reader, buf, n);
      if (n < kTakeBatch) break;
    }
    const bool streaming = m.offboard_last_s >= 0.0 && now_mono_s - m.offboard_last_s <= kOffboardMaxGapS;
    counters_.offboard_active = streaming && now_mono_s - m.offboard_first_s >= kOffboardWarmupS;
  }

  for (;;) {
    for (auto& b : buf) b = nullptr;
    const dds_return_t n = dds_take(m.setpoint_reader, buf, info, kTakeBatch, kTakeBatch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      if (!m.config.px4) {
        const auto* sp = static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(buf[i]);
        const auto& p = sp->pose.position;
        const Eigen::Vector3d pos(p.x, p.y, p.z);
        int64_t ns = 0;
        if (!string_is(sp->header.frame_id, kOdomFrame) ||
            !vehicle::stamp_to_ns(sp->header.stamp.sec, sp->header.stamp.nanosec, ns) || !pos.allFinite() ||
            pos.norm() > kMaxSetpointM) {
          ++counters_.setpoints_rejected;
          continue;
        }
        ++counters_.setpoints_received;
        in.new_setpoint = true;
        in.hold = false;
        in.setpoint_m = pos;
      } else {
        const auto* sp = static_cast<const px4_msgs_msg_dds__TrajectorySetpoint_*>(buf[i]);
        ++counters_.trajectory_setpoints;
        if (counters_.trajectory_setpoints == 1) counters_.offboard_before_first_setpoint = counters_.offboard_samples > 0;
        const Eigen::Vector3d ned(sp->position[0], sp->position[1], sp->position[2]);
        if (std::isfinite(sp->position[2]) && !(sp->position[2] < 0.0f)) counters_.setpoint_z_negative = false;
        const bool all_nan = std::isnan(ned.x()) && std::isnan(ned.y()) && std::isnan(ned.z());
        if ((!all_nan && !ned.allFinite()) || (!all_nan && ned.norm() > kMaxSetpointM)) {
          ++counters_.setpoints_rejected;
          continue;
        }
        ++counters_.setpoints_received;
        if (!counters_.offboard_active) continue;  // PX4 flies nothing before offboard mode
        in.new_setpoint = true;
        in.hold = all_nan;
        if (!all_nan) in.setpoint_m = vehicle::ned_to_enu(ned);
      }
    }
    dds_return_loan(m.setpoint_reader, buf, n);
    if (n < kTakeBatch) break;
  }

  for (;;) {
    for (auto& b : buf) b = nullptr;
    const dds_return_t n = dds_take(m.status_reader, buf, info, kTakeBatch, kTakeBatch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* st = static_cast<const adit_msg_dds__PlannerStatus_*>(buf[i]);
      if (!state_ok(st->state)) {
        ++counters_.statuses_rejected;
        continue;
      }
      ++counters_.statuses_received;
      in.new_status = true;
      std::memcpy(in.state, st->state, sizeof(in.state));
    }
    dds_return_loan(m.status_reader, buf, n);
    if (n < kTakeBatch) break;
  }
}

}  // namespace adit::cli
