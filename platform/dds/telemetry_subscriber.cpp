#include "platform/dds/telemetry_subscriber.h"

#include <string>

#include "platform/dds/sample_check.h"

namespace adit::dds {

Expected<std::unique_ptr<TelemetrySubscriber>> TelemetrySubscriber::create(
    const DomainConfig& config, const std::string& ros_namespace) {
  Expected<DdsParticipant> participant = DdsParticipant::open(config);
  if (!participant) return participant.error();
  std::unique_ptr<TelemetrySubscriber> s(new TelemetrySubscriber(std::move(participant.value())));
  const dds_entity_t pp = s->participant_.handle();
  s->waitset_ = dds_create_waitset(pp);
  if (s->waitset_ < 0) {
    return make_error(std::string("DDS: dds_create_waitset failed: ") + dds_strretcode(s->waitset_));
  }
  bool all_shm = true;
  for (int i = 0; i < kTopicCount; ++i) {
    const auto topic_id = static_cast<Topic>(i);
    const std::string name = topic_name(topic_id, ros_namespace);
    const dds_entity_t topic = create_topic(pp, topic_id, ros_namespace);
    if (topic < 0) {
      return make_error("DDS topic " + name + ": dds_create_topic failed: " +
                        dds_strretcode(topic));
    }
    dds_qos_t* qos = create_topic_qos(topic_id);
    const dds_entity_t r = dds_create_reader(pp, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (r < 0) {
      return make_error("DDS topic " + name + ": dds_create_reader failed: " +
                        dds_strretcode(r));
    }
    s->readers_[i] = r;
    all_shm = all_shm && dds_is_shared_memory_available(r);
    const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
    if (cond < 0 || dds_waitset_attach(s->waitset_, cond, r) != DDS_RETCODE_OK) {
      return make_error("DDS topic " + name + ": cannot attach a read condition");
    }
  }
  s->shm_ = all_shm;
  return s;
}

TelemetrySubscriber::TelemetrySubscriber(DdsParticipant participant)
    : participant_(std::move(participant)) {}

TelemetrySubscriber::~TelemetrySubscriber() { participant_.close(); }

int32_t TelemetrySubscriber::matched_writers(Topic topic) const noexcept {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(readers_[static_cast<int>(topic)], &st) != DDS_RETCODE_OK) {
    return -1;
  }
  return static_cast<int32_t>(st.current_count);
}

uint64_t TelemetrySubscriber::poll(int64_t timeout_ns, TelemetryHandler& handler) {
  dds_attach_t triggered[kTopicCount];
  const dds_return_t n = dds_waitset_wait(waitset_, triggered, kTopicCount, timeout_ns);
  if (n < 0) {
    ++counts_.errors;
    return 0;
  }
  constexpr int kBatch = 64;
  uint64_t handed = 0;
  for (int t = 0; t < kTopicCount; ++t) {
    const auto topic = static_cast<Topic>(t);
    for (;;) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t got = dds_take(readers_[t], samples, infos, kBatch, kBatch);
      if (got < 0) {
        ++counts_.errors;
        break;
      }
      for (dds_return_t i = 0; i < got; ++i) {
        if (!infos[i].valid_data) {
          ++counts_.invalid;
          continue;
        }
        bool ok = false;
        switch (topic) {
          case Topic::kDeadlineStats: {
            const auto& s = *static_cast<const adit_msg_dds__DeadlineStats_*>(samples[i]);
            ok = stats_sample_ok(s);
            if (ok) { ++counts_.stats; handler.on_stats(s); }
            break;
          }
          case Topic::kDeadlineMiss: {
            const auto& s = *static_cast<const adit_msg_dds__DeadlineMiss_*>(samples[i]);
            ok = miss_sample_ok(s);
            if (ok) { ++counts_.misses; handler.on_miss(s); }
            break;
          }
          case Topic::kPlan: {
            const auto& s = *static_cast<const adit_msg_dds__Plan_*>(samples[i]);
            ok = plan_sample_ok(s);
            if (ok) { ++counts_.plans; handler.on_plan(s); }
            break;
          }
          case Topic::kStageStats: {
            const auto& s = *static_cast<const adit_msg_dds__StageStats_*>(samples[i]);
            ok = stage_stats_sample_ok(s);
            if (ok) { ++counts_.stage_stats; handler.on_stage_stats(s); }
            break;
          }
        }
        if (ok) {
          ++handed;
        } else {
          ++counts_.malformed;
        }
      }
      if (got > 0) dds_return_loan(readers_[t], samples, got);
      if (got < kBatch) break;
    }
  }
  return handed;
}

}  // namespace adit::dds
