// Wire format of the vehicle interface (platform/dds/vehicle_msgs.idl): every type adit
// writes or reads is written with dds_write and read back raw with dds_takecdr, and its
// bytes are checked against the layout of the shared notes, notes/ros2-px4-wire.md (1.3, 3.5)
// by a small CDR reader of its own (shares no code with Cyclone's serializer):
// encapsulation 00 01 00 0x (XCDR1 little-endian, the last byte Cyclone's padding count),
// 4-byte header then a body aligned to min(size, 8) from its first byte, strings as a
// length counting the NUL + bytes + NUL, sequences as a count + elements, fixed arrays
// without a count, PX4 payloads of 64 / 15 / 114 bytes. Also: create_vehicle_qos asks for
// XCDR1 only and carries the ROS type hash in USER_DATA.
// One process, its own DDS domain (151); waits are generous bounds, never asserted.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/transport.h"
#include "platform/dds/vehicle_topics.h"

namespace adit::dds {
namespace {

constexpr int kDomain = 151;
const std::string kNs = "wire_test";

// ---- an independent little-endian CDR reader (XCDR1, max alignment 8) --------------------
class Cdr {
 public:
  explicit Cdr(const std::vector<uint8_t>& body) : b_(body) {}
  std::size_t pos() const { return pos_; }
  bool ok() const { return ok_; }
  void align(std::size_t n) { pos_ = (pos_ + n - 1) / n * n; }
  template <class T>
  T get() {
    align(sizeof(T) < 8 ? sizeof(T) : 8);
    T v{};
    if (pos_ + sizeof(T) > b_.size()) {
      ok_ = false;
      return v;
    }
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  // uint32 length (counting the NUL), the chars, the NUL.
  std::string str() {
    const auto len = get<uint32_t>();
    if (len == 0 || pos_ + len > b_.size() || b_[pos_ + len - 1] != 0) {
      ok_ = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(b_.data() + pos_), len - 1);
    pos_ += len;
    return s;
  }

 private:
  const std::vector<uint8_t>& b_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

struct Raw {
  uint8_t header[4] = {};
  std::vector<uint8_t> body;  // after the 4-byte encapsulation header
};

void clean_env() {
  unsetenv("CYCLONEDDS_URI");
  unsetenv("ROS_DOMAIN_ID");
  setenv("ADIT_DDS_SHM", "off", 1);  // bytes, not transports, are under test here
}

class VehicleWire : public ::testing::Test {
 protected:
  void SetUp() override {
    clean_env();
    auto p = DdsParticipant::open(DomainConfig{kDomain, ShmMode::kOff, false});
    ASSERT_TRUE(p) << p.error().message;
    participant_ = std::make_unique<DdsParticipant>(std::move(*p));
  }

  // Writes `sample` on `topic` and returns the first sample read back raw.
  Raw round_trip(VehicleTopic topic, const void* sample) {
    Raw raw;
    const dds_entity_t pp = participant_->handle();
    auto rd = create_vehicle_reader(pp, topic, kNs);
    auto wr = create_vehicle_writer(pp, topic, kNs);
    EXPECT_TRUE(rd && wr);
    if (!rd || !wr) return raw;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    dds_publication_matched_status_t pm{};
    while (std::chrono::steady_clock::now() < until) {
      dds_get_publication_matched_status(*wr, &pm);
      if (pm.current_count > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_GT(pm.current_count, 0u) << vehicle_topic_name(topic, kNs) << ": reader never matched";
    EXPECT_EQ(dds_write(*wr, sample), DDS_RETCODE_OK);
    struct ddsi_serdata* sd = nullptr;
    dds_sample_info_t info{};
    while (std::chrono::steady_clock::now() < until) {
      const dds_return_t n = dds_takecdr(*rd, &sd, 1, &info, DDS_ANY_STATE);
      if (n > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_NE(sd, nullptr) << vehicle_topic_name(topic, kNs) << ": nothing read back";
    if (sd != nullptr) {
      const uint32_t size = ddsi_serdata_size(sd);
      std::vector<uint8_t> all(size);
      ddsi_serdata_to_ser(sd, 0, size, all.data());
      ddsi_serdata_unref(sd);
      if (size >= 4) {
        std::memcpy(raw.header, all.data(), 4);
        raw.body.assign(all.begin() + 4, all.end());
      }
    }
    dds_delete(*wr);
    dds_delete(*rd);
    return raw;
  }

  // Encapsulation XCDR1 little-endian; the body is what the layout consumed, plus the
  // padding count of the header's last byte (Cyclone pads the body to 4 bytes).
  static void expect_envelope(const Raw& raw, std::size_t consumed, const char* what) {
    EXPECT_EQ(raw.header[0], 0x00) << what;
    EXPECT_EQ(raw.header[1], 0x01) << what << ": not CDR_LE (XCDR1 little-endian)";
    EXPECT_EQ(raw.header[2], 0x00) << what;
    EXPECT_LE(raw.header[3] & 0x03, 3) << what;
    EXPECT_EQ(raw.body.size(), consumed + (raw.header[3] & 0x03)) << what << ": body size";
  }

  std::unique_ptr<DdsParticipant> participant_;
};

// ---- ROS types --------------------------------------------------------------------------

TEST_F(VehicleWire, LaserScanLayout) {
  std::vector<float> ranges = {1.5f, INFINITY, 0.25f};
  sensor_msgs_msg_dds__LaserScan_ s{};
  s.header.stamp = {1700000000, 123456789};
  char frame[] = "base_link";
  s.header.frame_id = frame;
  s.angle_min = -2.0f;
  s.angle_max = 2.0f;
  s.angle_increment = 2.0f;
  s.scan_time = 0.1f;
  s.range_min = 0.05f;
  s.range_max = 20.0f;
  s.ranges = {3, 3, ranges.data(), false};
  s.intensities = {0, 0, nullptr, false};
  const Raw raw = round_trip(VehicleTopic::kScan, &s);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<int32_t>(), 1700000000);
  EXPECT_EQ(c.get<uint32_t>(), 123456789u);
  EXPECT_EQ(c.pos(), 8u);
  EXPECT_EQ(c.get<uint32_t>(), 10u) << "string length counts the NUL";
  c.align(1);
  EXPECT_EQ(c.pos(), 12u);
  EXPECT_EQ(raw.body.size() > 21 ? raw.body[21] : 1, 0) << "NUL after base_link";
  Cdr d(raw.body);  // again, through the string reader
  d.get<int32_t>();
  d.get<uint32_t>();
  EXPECT_EQ(d.str(), "base_link");
  EXPECT_EQ(d.pos(), 22u);
  EXPECT_FLOAT_EQ(d.get<float>(), -2.0f);
  EXPECT_EQ(d.pos(), 28u) << "angle_min at 24: aligned to 4 after the string";
  EXPECT_FLOAT_EQ(d.get<float>(), 2.0f);
  EXPECT_FLOAT_EQ(d.get<float>(), 2.0f);
  EXPECT_FLOAT_EQ(d.get<float>(), 0.0f);
  EXPECT_FLOAT_EQ(d.get<float>(), 0.1f);
  EXPECT_FLOAT_EQ(d.get<float>(), 0.05f);
  EXPECT_FLOAT_EQ(d.get<float>(), 20.0f);
  EXPECT_EQ(d.get<uint32_t>(), 3u) << "ranges count";
  EXPECT_EQ(d.pos(), 56u);
  EXPECT_FLOAT_EQ(d.get<float>(), 1.5f);
  EXPECT_TRUE(std::isinf(d.get<float>()));
  EXPECT_FLOAT_EQ(d.get<float>(), 0.25f);
  EXPECT_EQ(d.get<uint32_t>(), 0u) << "empty intensities: a zero count";
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(d.pos(), 72u);
  expect_envelope(raw, d.pos(), "LaserScan");
}

TEST_F(VehicleWire, OdometryLayout) {
  nav_msgs_msg_dds__Odometry_ o{};
  o.header.stamp = {42, 7};
  char odom[] = "odom";
  char base[] = "base_link";
  o.header.frame_id = odom;
  o.child_frame_id = base;
  o.pose.pose.position = {1.0, 2.0, 3.0};
  o.pose.pose.orientation = {0.0, 0.0, 0.6, 0.8};
  for (int i = 0; i < 36; ++i) o.pose.covariance[i] = i;
  o.twist.twist.linear = {4.0, 5.0, 6.0};
  o.twist.twist.angular = {0.0, 0.0, 0.5};
  for (int i = 0; i < 36; ++i) o.twist.covariance[i] = 100 + i;
  const Raw raw = round_trip(VehicleTopic::kOdom, &o);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<int32_t>(), 42);
  EXPECT_EQ(c.get<uint32_t>(), 7u);
  EXPECT_EQ(c.str(), "odom");
  EXPECT_EQ(c.pos(), 17u);
  EXPECT_EQ(c.str(), "base_link");
  EXPECT_EQ(c.pos(), 34u) << "child_frame_id length at 20 (aligned to 4)";
  EXPECT_DOUBLE_EQ(c.get<double>(), 1.0);
  EXPECT_EQ(c.pos(), 48u) << "position.x at 40: 8-aligned from the body's start";
  EXPECT_DOUBLE_EQ(c.get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(c.get<double>(), 3.0);
  for (double q : {0.0, 0.0, 0.6, 0.8}) EXPECT_DOUBLE_EQ(c.get<double>(), q);
  for (int i = 0; i < 36; ++i) EXPECT_DOUBLE_EQ(c.get<double>(), i) << "pose covariance, no count";
  for (double v : {4.0, 5.0, 6.0, 0.0, 0.0, 0.5}) EXPECT_DOUBLE_EQ(c.get<double>(), v);
  for (int i = 0; i < 36; ++i) EXPECT_DOUBLE_EQ(c.get<double>(), 100 + i);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.pos(), 720u);
  expect_envelope(raw, c.pos(), "Odometry");
}

TEST_F(VehicleWire, PoseStampedLayout) {
  geometry_msgs_msg_dds__PoseStamped_ p{};
  p.header.stamp = {5, 6};
  char odom[] = "odom";
  p.header.frame_id = odom;
  p.pose.position = {-1.0, 0.5, 1.25};
  p.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  const Raw raw = round_trip(VehicleTopic::kSetpoint, &p);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<int32_t>(), 5);
  EXPECT_EQ(c.get<uint32_t>(), 6u);
  EXPECT_EQ(c.str(), "odom");
  EXPECT_DOUBLE_EQ(c.get<double>(), -1.0);
  EXPECT_EQ(c.pos(), 32u) << "position.x at 24 (8-aligned after the 17-byte header)";
  for (double v : {0.5, 1.25, 0.0, 0.0, 0.0, 1.0}) EXPECT_DOUBLE_EQ(c.get<double>(), v);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.pos(), 80u);
  expect_envelope(raw, c.pos(), "PoseStamped");
}

TEST_F(VehicleWire, PathLayout) {
  char odom[] = "odom";
  std::vector<geometry_msgs_msg_dds__PoseStamped_> poses(2);
  for (int i = 0; i < 2; ++i) {
    poses[static_cast<std::size_t>(i)].header.stamp = {10 + i, 0};
    poses[static_cast<std::size_t>(i)].header.frame_id = odom;
    poses[static_cast<std::size_t>(i)].pose.position = {1.0 * i, 2.0 * i, 0.5};
    poses[static_cast<std::size_t>(i)].pose.orientation = {0.0, 0.0, 0.0, 1.0};
  }
  nav_msgs_msg_dds__Path_ path{};
  path.header.stamp = {9, 1};
  path.header.frame_id = odom;
  path.poses = {2, 2, poses.data(), false};
  const Raw raw = round_trip(VehicleTopic::kPath, &path);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<int32_t>(), 9);
  EXPECT_EQ(c.get<uint32_t>(), 1u);
  EXPECT_EQ(c.str(), "odom");
  EXPECT_EQ(c.get<uint32_t>(), 2u) << "poses count";
  EXPECT_EQ(c.pos(), 24u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(c.get<int32_t>(), 10 + i);
    EXPECT_EQ(c.get<uint32_t>(), 0u);
    EXPECT_EQ(c.str(), "odom");
    for (double v : {1.0 * i, 2.0 * i, 0.5, 0.0, 0.0, 0.0, 1.0}) EXPECT_DOUBLE_EQ(c.get<double>(), v);
  }
  EXPECT_TRUE(c.ok());
  // First element: stamp at 24, string length at 32, chars 36..40, doubles 48..104;
  // second: stamp at 104, string length at 112, chars 116..120, doubles 128..184.
  EXPECT_EQ(c.pos(), 184u);
  expect_envelope(raw, c.pos(), "Path");
}

TEST_F(VehicleWire, OccupancyGridLayout) {
  std::vector<int8_t> cells = {0, 100, -1, 50, 7};
  nav_msgs_msg_dds__OccupancyGrid_ g{};
  g.header.stamp = {3, 4};
  char map[] = "odom";
  g.header.frame_id = map;
  g.info.map_load_time = {1, 2};
  g.info.resolution = 0.05f;
  g.info.width = 5;
  g.info.height = 1;
  g.info.origin.position = {-10.0, -20.0, 0.0};
  g.info.origin.orientation = {0.0, 0.0, 0.0, 1.0};
  g.data = {5, 5, cells.data(), false};
  const Raw raw = round_trip(VehicleTopic::kMap, &g);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<int32_t>(), 3);
  EXPECT_EQ(c.get<uint32_t>(), 4u);
  EXPECT_EQ(c.str(), "odom");
  EXPECT_EQ(c.get<int32_t>(), 1);
  EXPECT_EQ(c.pos(), 24u) << "map_load_time at 20";
  EXPECT_EQ(c.get<uint32_t>(), 2u);
  EXPECT_FLOAT_EQ(c.get<float>(), 0.05f);
  EXPECT_EQ(c.get<uint32_t>(), 5u);
  EXPECT_EQ(c.get<uint32_t>(), 1u);
  EXPECT_DOUBLE_EQ(c.get<double>(), -10.0);
  EXPECT_EQ(c.pos(), 48u) << "origin.position.x at 40";
  for (double v : {-20.0, 0.0, 0.0, 0.0, 0.0, 1.0}) EXPECT_DOUBLE_EQ(c.get<double>(), v);
  EXPECT_EQ(c.get<uint32_t>(), 5u) << "data count";
  for (int8_t v : cells) EXPECT_EQ(c.get<int8_t>(), v);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.pos(), 105u);
  expect_envelope(raw, c.pos(), "OccupancyGrid");
}

TEST_F(VehicleWire, PlannerStatusLayout) {
  adit_msg_dds__PlannerStatus_ st{};
  st.header.stamp = {11, 12};
  char odom[] = "odom";
  st.header.frame_id = odom;
  std::strcpy(st.state, "explore");
  st.frame = 1001;
  st.stale_frames = 2;
  st.rejected_samples = 3;
  st.scans_mapped = 999;
  const Raw raw = round_trip(VehicleTopic::kStatus, &st);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<int32_t>(), 11);
  EXPECT_EQ(c.get<uint32_t>(), 12u);
  EXPECT_EQ(c.str(), "odom");
  EXPECT_EQ(c.str(), "explore") << "a bounded string<15> is a plain string on the wire";
  EXPECT_EQ(c.pos(), 32u);
  EXPECT_EQ(c.get<uint64_t>(), 1001u);
  EXPECT_EQ(c.get<uint64_t>(), 2u);
  EXPECT_EQ(c.get<uint64_t>(), 3u);
  EXPECT_EQ(c.get<uint64_t>(), 999u);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.pos(), 64u);
  expect_envelope(raw, c.pos(), "PlannerStatus");
}

// ---- PX4 types (payload sizes of PX4's ucdr_topic_size_*) -------------------------------

TEST_F(VehicleWire, TrajectorySetpointIs64Bytes) {
  px4_msgs_msg_dds__TrajectorySetpoint_ t{};
  t.timestamp = 1700000000123456ull;
  const float pos[3] = {1.0f, 2.0f, -1.5f};
  for (int i = 0; i < 3; ++i) {
    t.position[i] = pos[i];
    t.velocity[i] = NAN;
    t.acceleration[i] = NAN;
    t.jerk[i] = NAN;
  }
  t.yaw = 0.25f;
  t.yawspeed = NAN;
  const Raw raw = round_trip(VehicleTopic::kPx4TrajectorySetpoint, &t);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<uint64_t>(), 1700000000123456ull);
  for (float v : pos) EXPECT_FLOAT_EQ(c.get<float>(), v);
  for (int i = 0; i < 9; ++i) EXPECT_TRUE(std::isnan(c.get<float>()));
  EXPECT_FLOAT_EQ(c.get<float>(), 0.25f);
  EXPECT_TRUE(std::isnan(c.get<float>()));
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.pos(), 64u);
  expect_envelope(raw, 64, "TrajectorySetpoint");
}

TEST_F(VehicleWire, OffboardControlModeIs15Bytes) {
  px4_msgs_msg_dds__OffboardControlMode_ m{};
  m.timestamp = 77;
  m.position = true;
  m.direct_actuator = true;
  const Raw raw = round_trip(VehicleTopic::kPx4OffboardMode, &m);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<uint64_t>(), 77u);
  const uint8_t expected[7] = {1, 0, 0, 0, 0, 0, 1};
  for (uint8_t b : expected) EXPECT_EQ(c.get<uint8_t>(), b) << "booleans are one byte each";
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.pos(), 15u);
  expect_envelope(raw, 15, "OffboardControlMode");
  EXPECT_EQ(raw.header[3] & 0x03, 1) << "15 bytes padded to 16";
}

TEST_F(VehicleWire, VehicleOdometryIs114Bytes) {
  px4_msgs_msg_dds__VehicleOdometry_ o{};
  o.timestamp = 1;
  o.timestamp_sample = 2;
  o.pose_frame = 1;
  const float pos[3] = {2.0f, 1.0f, -0.5f};
  const float q[4] = {0.8f, 0.0f, 0.0f, 0.6f};
  for (int i = 0; i < 3; ++i) o.position[i] = pos[i];
  for (int i = 0; i < 4; ++i) o.q[i] = q[i];
  o.velocity_frame = 1;
  for (int i = 0; i < 3; ++i) {
    o.velocity[i] = 0.1f * static_cast<float>(i);
    o.angular_velocity[i] = 0.2f;
    o.position_variance[i] = 0.3f;
    o.orientation_variance[i] = 0.4f;
    o.velocity_variance[i] = 0.5f;
  }
  o.reset_counter = 9;
  o.quality = -3;
  const Raw raw = round_trip(VehicleTopic::kPx4Odometry, &o);
  Cdr c(raw.body);
  EXPECT_EQ(c.get<uint64_t>(), 1u);
  EXPECT_EQ(c.get<uint64_t>(), 2u);
  EXPECT_EQ(c.get<uint8_t>(), 1);
  EXPECT_FLOAT_EQ(c.get<float>(), 2.0f);
  EXPECT_EQ(c.pos(), 24u) << "position[0] at 20: aligned to 4 after pose_frame";
  EXPECT_FLOAT_EQ(c.get<float>(), 1.0f);
  EXPECT_FLOAT_EQ(c.get<float>(), -0.5f);
  for (float v : q) EXPECT_FLOAT_EQ(c.get<float>(), v);
  EXPECT_EQ(c.get<uint8_t>(), 1);
  EXPECT_EQ(c.pos(), 49u);
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(c.get<float>(), 0.1f * static_cast<float>(i));
  for (float v : {0.2f, 0.3f, 0.4f, 0.5f}) {
    for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(c.get<float>(), v);
  }
  EXPECT_EQ(c.get<uint8_t>(), 9);
  EXPECT_EQ(c.get<int8_t>(), -3);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.pos(), 114u);
  expect_envelope(raw, 114, "VehicleOdometry");
  EXPECT_EQ(raw.header[3] & 0x03, 2) << "114 bytes padded to 116";
}

// ---- QoS ------------------------------------------------------------------------------

TEST(VehicleQos, Xcdr1OnlyAndTypeHashInUserData) {
  for (int t = 0; t < kVehicleTopicCount; ++t) {
    const auto topic = static_cast<VehicleTopic>(t);
    const VehicleTopicSpec& spec = vehicle_topic_spec(topic);
    dds_qos_t* q = create_vehicle_qos(topic);
    ASSERT_NE(q, nullptr);
    uint32_t n = 0;
    dds_data_representation_id_t* ids = nullptr;
    ASSERT_TRUE(dds_qget_data_representation(q, &n, &ids)) << spec.leaf;
    ASSERT_EQ(n, 1u) << spec.leaf << ": exactly one data representation";
    EXPECT_EQ(ids[0], DDS_DATA_REPRESENTATION_XCDR1) << spec.leaf;
    dds_free(ids);
    void* data = nullptr;
    size_t size = 0;
    const bool has = dds_qget_userdata(q, &data, &size);
    if (spec.type_hash != nullptr) {
      ASSERT_TRUE(has && data != nullptr) << spec.leaf << ": USER_DATA missing";
      const std::string user(static_cast<const char*>(data), size);
      EXPECT_EQ(user, std::string("typehash=") + spec.type_hash + ";") << spec.leaf;
      // "RIHS01_" and 64 lower-case hex digits, as rmw_dds_common parses it.
      const std::string hash(spec.type_hash);
      ASSERT_EQ(hash.size(), 7u + 64u) << spec.leaf;
      EXPECT_EQ(hash.substr(0, 7), "RIHS01_");
      EXPECT_EQ(hash.find_first_not_of("0123456789abcdef", 7), std::string::npos) << hash;
    } else {
      EXPECT_TRUE(!has || size == 0) << spec.leaf << ": USER_DATA without a known hash";
    }
    dds_free(data);
    dds_delete_qos(q);
  }
  // The standard types the notes give a hash for carry it.
  for (VehicleTopic t : {VehicleTopic::kScan, VehicleTopic::kOdom, VehicleTopic::kPath, VehicleTopic::kSetpoint,
                         VehicleTopic::kMap}) {
    EXPECT_NE(vehicle_topic_spec(t).type_hash, nullptr) << vehicle_topic_spec(t).leaf;
  }
  EXPECT_STREQ(vehicle_topic_spec(VehicleTopic::kOdom).type_hash,
               "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0");
  EXPECT_STREQ(vehicle_topic_spec(VehicleTopic::kScan).type_hash,
               "RIHS01_64c191398013af96509d518dac71d5164f9382553fce5c1f8cca5be7924bd828");
}

TEST_F(VehicleWire, WritersAndReadersKeepXcdr1) {
  // The entity's own QoS, after Cyclone merged in the topic's: still XCDR1 only.
  const dds_entity_t pp = participant_->handle();
  for (VehicleTopic t : {VehicleTopic::kScan, VehicleTopic::kPx4TrajectorySetpoint, VehicleTopic::kMap}) {
    auto wr = create_vehicle_writer(pp, t, kNs);
    auto rd = create_vehicle_reader(pp, t, kNs);
    ASSERT_TRUE(wr && rd);
    for (dds_entity_t e : {*wr, *rd}) {
      dds_qos_t* q = dds_create_qos();
      ASSERT_EQ(dds_get_qos(e, q), DDS_RETCODE_OK);
      uint32_t n = 0;
      dds_data_representation_id_t* ids = nullptr;
      ASSERT_TRUE(dds_qget_data_representation(q, &n, &ids));
      ASSERT_EQ(n, 1u) << vehicle_topic_spec(t).leaf;
      EXPECT_EQ(ids[0], DDS_DATA_REPRESENTATION_XCDR1);
      dds_free(ids);
      dds_delete_qos(q);
    }
    dds_delete(*wr);
    dds_delete(*rd);
  }
}

TEST(VehicleNames, TypeAndTopicNamesAsRmw) {
  EXPECT_STREQ(sensor_msgs_msg_dds__LaserScan__desc.m_typename, "sensor_msgs::msg::dds_::LaserScan_");
  EXPECT_STREQ(px4_msgs_msg_dds__VehicleOdometry__desc.m_typename, "px4_msgs::msg::dds_::VehicleOdometry_");
  EXPECT_EQ(vehicle_topic_name(VehicleTopic::kScan, "drone1"), "rt/drone1/scan");
  EXPECT_EQ(vehicle_topic_name(VehicleTopic::kPx4Odometry, ""), "rt/fmu/out/vehicle_odometry");
  EXPECT_EQ(vehicle_topic_name(VehicleTopic::kSetpoint, "fleet/d2"), "rt/fleet/d2/adit/setpoint");
}

}  // namespace
}  // namespace adit::dds
