#pragma once
// TelemetrySubscriber: readers for the four adit topics (same QoS as the writers) and a
// waitset, for `adit monitor`, the tests and the latency probe. Every received sample is
// checked (sample_check.h): samples without valid data (dispose/unregister notices) and
// malformed ones are counted and not handed on.
// Thread-safety: one thread.
#include <cstdint>
#include <memory>
#include <string>

#include "memory/expected.h"
#include "platform/dds/topics.h"
#include "platform/dds/transport.h"

namespace adit::dds {

class TelemetryHandler {
 public:
  virtual ~TelemetryHandler() = default;
  virtual void on_stats(const adit_msg_dds__DeadlineStats_&) {}
  virtual void on_miss(const adit_msg_dds__DeadlineMiss_&) {}
  virtual void on_plan(const adit_msg_dds__Plan_&) {}
  virtual void on_stage_stats(const adit_msg_dds__StageStats_&) {}
};

struct SubscriberCounts {
  uint64_t stats = 0, misses = 0, plans = 0, stage_stats = 0;  // valid samples handed on
  uint64_t invalid = 0;    // sample infos without valid data (writer gone, disposed)
  uint64_t malformed = 0;  // failed the checks of sample_check.h
  uint64_t errors = 0;     // dds_take returned an error
};

class TelemetrySubscriber {
 public:
  // ros_namespace: the planner's (adit run --namespace), normalised; "" for the root.
  static Expected<std::unique_ptr<TelemetrySubscriber>> create(const DomainConfig& config,
                                                               const std::string& ros_namespace = "");
  ~TelemetrySubscriber();
  TelemetrySubscriber(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber& operator=(const TelemetrySubscriber&) = delete;

  // Waits up to timeout_ns for data, then takes everything available and calls the
  // handler once per valid sample. Returns the number of valid samples handed on.
  uint64_t poll(int64_t timeout_ns, TelemetryHandler& handler);

  const SubscriberCounts& counts() const noexcept { return counts_; }
  bool shm() const noexcept { return shm_; }  // every reader goes through iceoryx
  const DdsParticipant& participant() const noexcept { return participant_; }
  // Writers currently matched on the topic (publication_matched.current_count), or < 0.
  int32_t matched_writers(Topic topic) const noexcept;

 private:
  explicit TelemetrySubscriber(DdsParticipant participant);
  DdsParticipant participant_;
  dds_entity_t readers_[kTopicCount] = {};
  dds_entity_t waitset_ = 0;
  bool shm_ = false;
  SubscriberCounts counts_;
};

}  // namespace adit::dds
