#pragma once
// DdsTelemetrySink: the Executor's TelemetrySink that publishes on DDS. The executor's
// adit-telemetry thread calls on_event/on_plan; they only hand the event to the
// TelemetryPublisher's own thread (a lock-free queue), which does every dds_write, the 1 s
// DeadlineStats_ window and the RouDi re-check, so a slow DDS never stalls the executor.
// Usage: auto pub = TelemetryPublisher::create(cfg, {}, nullptr, nullptr); pub->start();
//        DdsTelemetrySink sink(*pub); Executor::create(config, source, &sink) ...
#include "platform/dds/telemetry_publisher.h"
#include "memory/telemetry_sink.h"

namespace adit::dds {

class DdsTelemetrySink final : public TelemetrySink {
 public:
  explicit DdsTelemetrySink(TelemetryPublisher& publisher) : publisher_(publisher) {}
  void on_event(const TelemetryEvent& event) override { publisher_.on_event(event); }
  void on_plan(const PlanEvent& plan) override { publisher_.on_plan(plan); }

 private:
  TelemetryPublisher& publisher_;
};

}  // namespace adit::dds
