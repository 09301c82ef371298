#include "platform/dds/topics.h"

#include "platform/dds/ros_names.h"

namespace adit::dds {
namespace {
const TopicSpec kSpecs[kTopicCount] = {
    {"adit/deadline_stats", &adit_msg_dds__DeadlineStats__desc, true, 8},
    {"adit/deadline_miss", &adit_msg_dds__DeadlineMiss__desc, true, 64},
    {"adit/plan", &adit_msg_dds__Plan__desc, false, 1},
    {"adit/stage_stats", &adit_msg_dds__StageStats__desc, true, 8},
};
}  // namespace

const TopicSpec& topic_spec(Topic topic) noexcept { return kSpecs[static_cast<int>(topic)]; }

dds_qos_t* create_topic_qos(Topic topic) {
  const TopicSpec& spec = topic_spec(topic);
  dds_qos_t* q = dds_create_qos();
  if (spec.reliable) {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, spec.depth);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  dds_qset_deadline(q, DDS_INFINITY);
  return q;
}

std::string topic_name(Topic topic, const std::string& ns) { return namespaced_topic(ns, topic_spec(topic).leaf); }

dds_entity_t create_topic(dds_entity_t participant, Topic topic, const std::string& ns) {
  return dds_create_topic(participant, topic_spec(topic).type, topic_name(topic, ns).c_str(), nullptr, nullptr);
}

}  // namespace adit::dds
