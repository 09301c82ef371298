#pragma once
// TelemetrySink: where the executor's adit-telemetry thread hands the pipeline's events
// (normal priority: an implementation may allocate, do I/O, publish on DDS). Events arrive
// in order per producing thread. It lives in memory/ with the event types so that the DDS
// adapter (platform/dds) implements it without depending on runtime/.
#include "memory/plan_event.h"
#include "memory/telemetry_event.h"

namespace adit {

class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  virtual void on_event(const TelemetryEvent& event) = 0;
  virtual void on_plan(const PlanEvent& plan) = 0;
};

}  // namespace adit
