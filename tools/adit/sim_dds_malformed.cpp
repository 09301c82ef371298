#include "tools/adit/sim_dds_malformed.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "platform/dds/transport.h"
#include "platform/dds/vehicle_topics.h"
#include "platform/vehicle/input_check.h"
#include "platform/vehicle/px4_frames.h"

namespace adit::cli {
namespace {

using vehicle::RejectReason;

enum class Target : uint8_t { kOdometry, kScan };

struct Fault {
  Target target;
  RejectReason reason;
  uint8_t variant;  // a second way to break the same rule (wrong_frame: child frame)
};

// One cycle: every reason at least once, both topics for the reasons they share.
constexpr std::array<Fault, 15> kCycle = {{
    {Target::kOdometry, RejectReason::kNonFinitePose, 0},
    {Target::kScan, RejectReason::kBadAngleIncrement, 0},
    {Target::kOdometry, RejectReason::kNonUnitQuaternion, 0},
    {Target::kScan, RejectReason::kBadScanGeometry, 0},
    {Target::kOdometry, RejectReason::kBadStamp, 0},
    {Target::kScan, RejectReason::kRangesLength, 0},
    {Target::kOdometry, RejectReason::kStampBackwards, 0},
    {Target::kScan, RejectReason::kBadStamp, 0},
    {Target::kOdometry, RejectReason::kStampFuture, 0},
    {Target::kScan, RejectReason::kStampBackwards, 0},
    {Target::kOdometry, RejectReason::kWrongFrame, 0},
    {Target::kScan, RejectReason::kStampFuture, 0},
    {Target::kOdometry, RejectReason::kWrongFrame, 1},
    {Target::kScan, RejectReason::kWrongFrame, 0},
    {Target::kOdometry, RejectReason::kNonFinitePose, 1},
}};

constexpr int64_t kBackwardsNs = 500000000;          // 0.5 s before the last good sample
constexpr int64_t kFutureNs = 3600LL * 1000000000;   // an hour ahead
constexpr std::size_t kMaxBurst = 50;

void to_ros_time(int64_t ns, builtin_interfaces_msg_dds__Time_& t) noexcept {
  t.sec = static_cast<int32_t>(ns / 1000000000);
  t.nanosec = static_cast<uint32_t>(ns % 1000000000);
}

}  // namespace

struct SimDdsMalformed::Impl {
  SimDdsMalformedConfig config;
  dds::DdsParticipant participant;
  dds_entity_t scan_writer = 0;
  dds_entity_t odom_writer = 0;
  // The last good samples (their values; stamps in CLOCK_REALTIME ns, 0: none yet).
  LaserScan good_scan{};
  int64_t good_scan_ns = 0;
  OdometryState good_odom{};
  int64_t good_odom_ns = 0;
  std::vector<float> ranges;
  // Schedule.
  double t_first_s = -1.0;
  uint64_t sent = 0;        // samples sent (and cycle position)
  uint64_t skipped = 0;     // slots whose topic had no good sample yet
  uint64_t write_errors = 0;
  std::array<uint64_t, vehicle::kRejectReasonCount> by_reason{};

  explicit Impl(dds::DdsParticipant p) : participant(std::move(p)) {}
  bool send(const Fault& f, int64_t now_ns) noexcept;
  bool send_scan(const Fault& f, int64_t now_ns) noexcept;
  bool send_ros_odometry(const Fault& f, int64_t now_ns) noexcept;
  bool send_px4_odometry(const Fault& f, int64_t now_ns) noexcept;
};

SimDdsMalformed::SimDdsMalformed(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SimDdsMalformed::~SimDdsMalformed() = default;

Expected<std::unique_ptr<SimDdsMalformed>> SimDdsMalformed::open(const SimDdsMalformedConfig& config) {
  if (!(std::isfinite(config.rate_hz) && config.rate_hz > 0.0 && config.rate_hz <= 1000.0)) {
    return make_error("--malformed " + std::to_string(config.rate_hz) + " must be in (0, 1000]");
  }
  auto participant = dds::DdsParticipant::open(dds::DomainConfig{-1, dds::ShmMode::kAuto, false, config.security});
  if (!participant) return participant.error();
  auto impl = std::make_unique<Impl>(std::move(*participant));
  impl->config = config;
  const dds_entity_t pp = impl->participant.handle();
  auto scan = dds::create_vehicle_writer(pp, dds::VehicleTopic::kScan, config.ns);
  if (!scan) return scan.error();
  auto odom = dds::create_vehicle_writer(
      pp, config.px4 ? dds::VehicleTopic::kPx4Odometry : dds::VehicleTopic::kOdom, config.ns);
  if (!odom) return odom.error();
  impl->scan_writer = *scan;
  impl->odom_writer = *odom;
  impl->ranges.assign(kMaxScanBeams, 0.0f);
  return std::unique_ptr<SimDdsMalformed>(new SimDdsMalformed(std::move(impl)));
}

void SimDdsMalformed::note_good_scan(const LaserScan& scan, int64_t stamp_real_ns) noexcept {
  impl_->good_scan = scan;
  impl_->good_scan_ns = stamp_real_ns;
}

void SimDdsMalformed::note_good_odometry(const OdometryState& state, int64_t stamp_real_ns) noexcept {
  impl_->good_odom = state;
  impl_->good_odom_ns = stamp_real_ns;
}

void SimDdsMalformed::run_until(double t_s, int64_t now_real_ns) noexcept {
  Impl& m = *impl_;
  if (m.t_first_s < 0.0) m.t_first_s = t_s;
  const auto due = static_cast<uint64_t>(std::floor((t_s - m.t_first_s) * m.config.rate_hz)) + 1;
  for (std::size_t burst = 0; m.sent + m.skipped < due && burst < kMaxBurst; ++burst) {
    const Fault& f = kCycle[(m.sent + m.skipped) % kCycle.size()];
    if (m.send(f, now_real_ns)) {
      ++m.sent;
      ++m.by_reason[static_cast<std::size_t>(f.reason)];
    } else {
      ++m.skipped;
    }
  }
}

bool SimDdsMalformed::Impl::send(const Fault& f, int64_t now_ns) noexcept {
  if (f.target == Target::kScan) return send_scan(f, now_ns);
  return config.px4 ? send_px4_odometry(f, now_ns) : send_ros_odometry(f, now_ns);
}

namespace {

// A stamp for the fault: only the stamp faults touch it; the others are newer than the
// last good sample (never rejected as "backwards" first).
int64_t fault_stamp(RejectReason reason, int64_t last_good_ns, int64_t now_ns) noexcept {
  switch (reason) {
    case RejectReason::kStampBackwards: return last_good_ns - kBackwardsNs;
    case RejectReason::kStampFuture: return now_ns + kFutureNs;
    default: return std::max(now_ns, last_good_ns + 1);
  }
}

}  // namespace

bool SimDdsMalformed::Impl::send_scan(const Fault& f, int64_t now_ns) noexcept {
  if (good_scan_ns == 0 || good_scan.count < 4) return false;
  sensor_msgs_msg_dds__LaserScan_ s{};
  const int64_t stamp = fault_stamp(f.reason, good_scan_ns, now_ns);
  to_ros_time(stamp, s.header.stamp);
  if (f.reason == RejectReason::kBadStamp) {
    s.header.stamp.sec = static_cast<int32_t>(stamp / 1000000000);
    s.header.stamp.nanosec = 1500000000u;  // >= 1e9: not a time
  }
  char base_link[] = "base_link";
  char wrong[] = "laser_wrong_frame";
  s.header.frame_id = f.reason == RejectReason::kWrongFrame ? wrong : base_link;
  const uint32_t n = good_scan.count;
  s.angle_min = static_cast<float>(good_scan.angle_min_rad);
  s.angle_increment = static_cast<float>(good_scan.angle_increment_rad);
  s.angle_max = static_cast<float>(good_scan.angle_min_rad + good_scan.angle_increment_rad * (n - 1));
  s.range_min = static_cast<float>(config.range_min_m);
  s.range_max = static_cast<float>(config.range_max_m);
  s.scan_time = 0.1f;
  uint32_t count = n;
  switch (f.reason) {
    case RejectReason::kBadAngleIncrement: s.angle_increment = 0.0f; break;
    case RejectReason::kBadScanGeometry:  // limits upside down (the increment is fine)
      s.range_min = static_cast<float>(config.range_max_m);
      s.range_max = static_cast<float>(config.range_min_m);
      break;
    case RejectReason::kRangesLength: count = n / 2; break;
    default: break;
  }
  for (uint32_t i = 0; i < count; ++i) ranges[i] = good_scan.ranges_m[i];
  s.ranges = {count, count, ranges.data(), false};
  s.intensities = {0, 0, nullptr, false};
  if (dds_write(scan_writer, &s) < 0) {
    ++write_errors;
    return false;
  }
  return true;
}

bool SimDdsMalformed::Impl::send_ros_odometry(const Fault& f, int64_t now_ns) noexcept {
  if (good_odom_ns == 0) return false;
  nav_msgs_msg_dds__Odometry_ o{};
  const int64_t stamp = fault_stamp(f.reason, good_odom_ns, now_ns);
  to_ros_time(stamp, o.header.stamp);
  if (f.reason == RejectReason::kBadStamp) o.header.stamp.sec = -1;
  char odom[] = "odom";
  char map[] = "map";
  char base_link[] = "base_link";
  char footprint[] = "base_footprint";
  const bool wrong = f.reason == RejectReason::kWrongFrame;
  o.header.frame_id = wrong && f.variant == 0 ? map : odom;
  o.child_frame_id = wrong && f.variant == 1 ? footprint : base_link;
  const OdometryState& st = good_odom;
  o.pose.pose.position = {st.position_m.x(), st.position_m.y(), st.position_m.z()};
  o.pose.pose.orientation = {0.0, 0.0, std::sin(0.5 * st.yaw_rad), std::cos(0.5 * st.yaw_rad)};
  if (f.reason == RejectReason::kNonFinitePose) {
    if (f.variant == 0) {
      o.pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
    } else {
      o.pose.pose.orientation.w = std::numeric_limits<double>::infinity();
    }
  }
  if (f.reason == RejectReason::kNonUnitQuaternion) o.pose.pose.orientation = {0.0, 0.0, 0.0, 0.5};
  if (dds_write(odom_writer, &o) < 0) {
    ++write_errors;
    return false;
  }
  return true;
}

bool SimDdsMalformed::Impl::send_px4_odometry(const Fault& f, int64_t now_ns) noexcept {
  if (good_odom_ns == 0) return false;
  px4_msgs_msg_dds__VehicleOdometry_ o{};
  const int64_t stamp = fault_stamp(f.reason, good_odom_ns, now_ns);
  const auto us = f.reason == RejectReason::kBadStamp ? uint64_t{0} : static_cast<uint64_t>(stamp / 1000);
  o.timestamp = us;
  o.timestamp_sample = us;
  // The wrong frame is 0 (unknown) for the pose; the child-frame variant has no PX4
  // counterpart, so it sends an unknown velocity frame beside the unknown pose frame.
  o.pose_frame = f.reason == RejectReason::kWrongFrame ? 0 : 1;
  o.velocity_frame = f.reason == RejectReason::kWrongFrame && f.variant == 1 ? 0 : 1;
  const Eigen::Vector3d p = vehicle::enu_to_ned(good_odom.position_m);
  const double yaw_ned = vehicle::enu_yaw_to_ned(good_odom.yaw_rad);
  for (int i = 0; i < 3; ++i) o.position[i] = static_cast<float>(p[i]);
  o.q[0] = static_cast<float>(std::cos(0.5 * yaw_ned));
  o.q[3] = static_cast<float>(std::sin(0.5 * yaw_ned));
  if (f.reason == RejectReason::kNonFinitePose) {
    if (f.variant == 0) {
      o.position[0] = std::numeric_limits<float>::quiet_NaN();
    } else {
      o.q[0] = std::numeric_limits<float>::infinity();
    }
  }
  if (f.reason == RejectReason::kNonUnitQuaternion) {
    o.q[0] = 0.5f;
    o.q[1] = o.q[2] = o.q[3] = 0.0f;
  }
  o.quality = 100;
  if (dds_write(odom_writer, &o) < 0) {
    ++write_errors;
    return false;
  }
  return true;
}

std::vector<std::pair<std::string, uint64_t>> SimDdsMalformed::sent_by_reason() const {
  std::vector<std::pair<std::string, uint64_t>> out;
  for (std::size_t r = 0; r < vehicle::kRejectReasonCount; ++r) {
    const auto reason = static_cast<RejectReason>(r);
    if (reason == RejectReason::kNoPose) continue;
    out.emplace_back(vehicle::reject_reason_name(reason), impl_->by_reason[r]);
  }
  return out;
}

uint64_t SimDdsMalformed::sent_total() const noexcept { return impl_->sent; }
uint64_t SimDdsMalformed::write_errors() const noexcept { return impl_->write_errors; }

}  // namespace adit::cli
