#include "platform/dds/topics.h"

#include "platform/dds/ros_names.h"

namespace adit::dds {
namespace {
const TopicSpec kSpecs[kTopicCount] = {
    {"adit/deadline_stats", &adit_msg_dds__DeadlineStats__desc, true, 8,
     "RIHS01_222f3066077a9a4e8ecbecbad042ef6c47c5958c4fb081911c152e5a160130f5"},
    {"adit/deadline_miss", &adit_msg_dds__DeadlineMiss__desc, true, 64,
     "RIHS01_92c5d00c0f224707e06ec3dae667026fdc156e1a0e29beba6166f60687c872f6"},
    {"adit/plan", &adit_msg_dds__Plan__desc, false, 1,
     "RIHS01_8acd780352035702cf3d030f10b98e9dfbe15ea792db0bed7fdc2ef84c2c73a5"},
    {"adit/stage_stats", &adit_msg_dds__StageStats__desc, true, 8,
     "RIHS01_92fc7ce5e1b6e87000a8bbdcb8c8a8828af2dcb98d886be68ba0e8826e058ae0"},
};
}  // namespace

const TopicSpec& topic_spec(Topic topic) noexcept { return kSpecs[static_cast<int>(topic)]; }

void set_keep_last(dds_qos_t* q, bool reliable, int32_t depth) {
  if (reliable) {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
}

dds_qos_t* create_topic_qos(Topic topic) {
  const TopicSpec& spec = topic_spec(topic);
  dds_qos_t* q = dds_create_qos();
  set_keep_last(q, spec.reliable, spec.depth);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  dds_qset_deadline(q, DDS_INFINITY);
  // Iron/Jazzy read the type hash from USER_DATA (no effect on matching or shared memory).
  const std::string user_data = std::string("typehash=") + spec.type_hash + ";";
  dds_qset_userdata(q, user_data.data(), user_data.size());
  return q;
}

std::string topic_name(Topic topic, const std::string& ns) { return namespaced_topic(ns, topic_spec(topic).leaf); }

dds_entity_t create_topic(dds_entity_t participant, Topic topic, const std::string& ns) {
  return dds_create_topic(participant, topic_spec(topic).type, topic_name(topic, ns).c_str(), nullptr, nullptr);
}

}  // namespace adit::dds
