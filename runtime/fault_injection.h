#pragma once
// Fault injection for tests and profiling: make one stage take `extra_ms` longer (a busy
// wait on the clock, no syscall) on every `every`-th frame, counted from frame number 1:
// frames with (frame_number + 1) % every == 0, frame_number the 0-based release count.
#include <cstdint>
#include <string>

#include "memory/expected.h"
#include "memory/telemetry_event.h"

namespace adit {

struct FaultInjection {
  StageId stage = StageId::kThreshold;
  uint32_t every = 0;    // >= 1
  double extra_ms = 0.0; // >= 0, finite

  bool hits(uint64_t frame_number) const noexcept {
    return every != 0 && (frame_number + 1) % every == 0;
  }
};

// A frame stage's name (memory/stage_table.h) -> its StageId; false for anything else.
// (stage_name(StageId), the other way, is in memory/stage_table.h.)
bool parse_stage_name(const std::string& name, StageId& out);

// Parses "STAGE:EVERY:MS", e.g. "esdt:10:50". Errors name the bad part and the value.
Expected<FaultInjection> parse_fault_injection(const std::string& spec);

}  // namespace adit
