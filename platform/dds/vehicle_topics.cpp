#include "platform/dds/vehicle_topics.h"

#include "platform/dds/topics.h"


namespace adit::dds {
namespace {

// Hashes recomputed with the rosidl algorithm (notes 1.6; they match Jazzy's).
constexpr const char* kLaserScanHash = "RIHS01_64c191398013af96509d518dac71d5164f9382553fce5c1f8cca5be7924bd828";
constexpr const char* kOdometryHash = "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0";
constexpr const char* kPathHash = "RIHS01_1957a5bb3cee5da65c4e52e52b65a93df227efce4c20f8458b36e73066ca334b";
constexpr const char* kPoseStampedHash = "RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8";
constexpr const char* kOccupancyGridHash = "RIHS01_8d348150c12913a31ee0ec170fbf25089e4745d17035792a1ba94d6f0bc0cfc7";
// adit's own and PX4's (release/1.15 .. main) types, computed by tools/scripts/ros_type_hash.py
// (which first reproduces the notes' hashes of the standard types above).
constexpr const char* kPlannerStatusHash = "RIHS01_dd63353b20d6ee71f36f7c8a2f6271d76f683481e72dc8b1cbf555008d6d3af7";
constexpr const char* kVehicleOdometryHash = "RIHS01_4295b96ad312084aa35c84bdcec65ba2f57eb4f6a293d57d52d95acbe99ff817";
constexpr const char* kOffboardControlModeHash = "RIHS01_e87463f252f320d2f197d1feadd643b8645e5ef53a2b158dccfdf11372e00f9f";
constexpr const char* kTrajectorySetpointHash = "RIHS01_9a7deb0cb7db5e52b441169a284b90188c4efdf06b302d55cb1db33ca0358c1a";

const VehicleTopicSpec kSpecs[kVehicleTopicCount] = {
    {"scan", &sensor_msgs_msg_dds__LaserScan__desc, "sensor_msgs/msg/LaserScan", kLaserScanHash, false, false, 256},
    {"odom", &nav_msgs_msg_dds__Odometry__desc, "nav_msgs/msg/Odometry", kOdometryHash, false, false, 256},
    {"fmu/out/vehicle_odometry", &px4_msgs_msg_dds__VehicleOdometry__desc, "px4_msgs/msg/VehicleOdometry", kVehicleOdometryHash, false, false, 256},
    {"adit/path", &nav_msgs_msg_dds__Path__desc, "nav_msgs/msg/Path", kPathHash, true, false, 1},
    {"adit/setpoint", &geometry_msgs_msg_dds__PoseStamped__desc, "geometry_msgs/msg/PoseStamped", kPoseStampedHash, true, false, 10},
    {"adit/status", &adit_msg_dds__PlannerStatus__desc, "adit/msg/PlannerStatus", kPlannerStatusHash, true, false, 10},
    {"adit/map", &nav_msgs_msg_dds__OccupancyGrid__desc, "nav_msgs/msg/OccupancyGrid", kOccupancyGridHash, true, true, 1},
    {"fmu/in/offboard_control_mode", &px4_msgs_msg_dds__OffboardControlMode__desc, "px4_msgs/msg/OffboardControlMode", kOffboardControlModeHash, false, false, 10},
    {"fmu/in/trajectory_setpoint", &px4_msgs_msg_dds__TrajectorySetpoint__desc, "px4_msgs/msg/TrajectorySetpoint", kTrajectorySetpointHash, false, false, 10},
};

}  // namespace

const VehicleTopicSpec& vehicle_topic_spec(VehicleTopic topic) noexcept { return kSpecs[static_cast<int>(topic)]; }

std::string vehicle_topic_name(VehicleTopic topic, const std::string& ns) {
  return namespaced_topic(ns, vehicle_topic_spec(topic).leaf);
}

dds_qos_t* create_vehicle_qos(VehicleTopic topic) {
  const VehicleTopicSpec& spec = vehicle_topic_spec(topic);
  dds_qos_t* q = dds_create_qos();
  set_keep_last(q, spec.reliable, spec.depth);
  dds_qset_durability(q, spec.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (spec.transient_local) {
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, spec.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  dds_qset_writer_data_lifecycle(q, false);  // as rmw_cyclonedds
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, xcdr1);
  if (spec.type_hash != nullptr) {
    const std::string user_data = std::string("typehash=") + spec.type_hash + ";";
    dds_qset_userdata(q, user_data.data(), user_data.size());
  }
  return q;
}

dds_entity_t create_vehicle_topic(dds_entity_t participant, VehicleTopic topic, const std::string& ns) {
  return dds_create_topic(participant, vehicle_topic_spec(topic).type,
                          vehicle_topic_name(topic, ns).c_str(), nullptr, nullptr);
}

namespace {

Expected<dds_entity_t> create_endpoint(dds_entity_t participant, VehicleTopic topic,
                                       const std::string& ns, bool reader) {
  const std::string name = vehicle_topic_name(topic, ns);
  const dds_entity_t t = create_vehicle_topic(participant, topic, ns);
  if (t < 0) return make_error("DDS topic " + name + ": " + dds_strretcode(t));
  dds_qos_t* q = create_vehicle_qos(topic);
  const dds_entity_t e = reader ? dds_create_reader(participant, t, q, nullptr)
                                : dds_create_writer(participant, t, q, nullptr);
  dds_delete_qos(q);
  if (e < 0) {
    return make_error(std::string("DDS ") + (reader ? "reader" : "writer") + " of " + name + ": " +
                      dds_strretcode(e));
  }
  return e;
}

}  // namespace

Expected<dds_entity_t> create_vehicle_reader(dds_entity_t participant, VehicleTopic topic,
                                             const std::string& ns) {
  return create_endpoint(participant, topic, ns, true);
}

Expected<dds_entity_t> create_vehicle_writer(dds_entity_t participant, VehicleTopic topic,
                                             const std::string& ns) {
  return create_endpoint(participant, topic, ns, false);
}

}  // namespace adit::dds
