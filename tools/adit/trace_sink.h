#pragma once
// Telemetry sinks of `adit run`, called on the executor's adit-telemetry thread (normal
// priority: file I/O is fine there, never on the real-time threads).
//   TraceSink: one CSV line per frame,
//     frame,release_ns,jitter_ns,threshold_ns,esdt_ns,endpoint_ns,astar_ns,latency_ns,outcome
//     outcome: completed | miss | drop | bad
//   FanoutSink: hands every event to several sinks in order.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "memory/expected.h"
#include "platform/atomic_file.h"
#include "runtime/executor.h"

namespace adit::cli {

class TraceSink final : public TelemetrySink {
 public:
  // Starts `path` (an AtomicFile: the file appears, whole, at finish()) with the header.
  // deadline_ms tells misses from completed.
  static Expected<std::unique_ptr<TraceSink>> create(const std::string& path, double deadline_ms);
  void on_event(const TelemetryEvent& event) override;
  void on_plan(const PlanEvent&) override {}
  // After the executor has joined: checks every write and puts the file in place. Without
  // it (an error exit) no trace file is left.
  Status finish();
  uint64_t lines() const { return lines_; }

 private:
  TraceSink(AtomicFile file, int64_t deadline_ns) : file_(std::move(file)), deadline_ns_(deadline_ns) {}
  AtomicFile file_;
  int64_t deadline_ns_;
  uint64_t lines_ = 0;
};

class FanoutSink final : public TelemetrySink {
 public:
  void add(TelemetrySink* sink) { sinks_.push_back(sink); }
  bool empty() const { return sinks_.empty(); }
  void on_event(const TelemetryEvent& event) override {
    for (TelemetrySink* s : sinks_) s->on_event(event);
  }
  void on_plan(const PlanEvent& plan) override {
    for (TelemetrySink* s : sinks_) s->on_plan(plan);
  }

 private:
  std::vector<TelemetrySink*> sinks_;
};

}  // namespace adit::cli
