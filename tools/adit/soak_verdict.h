#pragma once
// The pass/fail rule of `adit soak`, apart from the processes it runs so that it can be
// unit-tested: a soak passes only when nothing was lost that should not have been.
//   - the `adit run` child exited 0 and its summary was read;
//   - frames = completed + misses + drops + bad, and at least `min_frames` were released;
//   - every miss is explained by an injected deadline-breaking overrun and every such
//     injection on a good frame missed (per frame when the trace is there, else by count);
//     drops: none (no injection explains one);
//   - bad = the frames the malformed-scan/map injection corrupted (per frame with the trace);
//   - heap_allocs_after_start == 0 with allocation counting linked in;
//   - RSS growth (end - start) below max_rss_growth_kb;
//   - every injected fault was survived.
// Tool use only: allocates. Thread-safety: reentrant.
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/fault_injection.h"

namespace adit::cli {

struct OverrunInjection {
  FaultInjection fault;
  bool breaks_deadline = false;  // the extra time alone exceeds the deadline: each hit misses
};

struct SoakPlan {
  uint32_t bad_scan_every = 0;  // as adit run --inject-bad-scan (0 = off)
  uint32_t bad_map_every = 0;   // as --inject-bad-map
  std::vector<OverrunInjection> overruns;
  uint64_t min_frames = 0;
  int64_t max_rss_growth_kb = 1024;
};

struct FaultRecord {
  std::string what;     // e.g. "RouDi SIGKILLed"
  double at_s = 0.0;    // seconds after the soak began
  bool survived = false;
  std::string detail;   // why not, or what was seen
};

struct SoakFacts {
  bool child_started = false;
  int child_exit_code = -1;
  bool summary_read = false;
  uint64_t frames = 0, completed = 0, misses = 0, drops = 0, bad = 0;
  uint64_t heap_allocs_after_start = 0;
  bool alloc_counting = false;
  bool rss_known = false;
  int64_t rss_kb_start = 0, rss_kb_end = 0;
  bool trace_read = false;  // the three frame lists below come from the trace
  std::vector<uint64_t> miss_frames, drop_frames, bad_frames;
  std::vector<FaultRecord> faults;
};

struct SoakVerdict {
  bool pass = false;
  std::vector<std::string> reasons;  // empty when pass
  uint64_t expected_misses = 0, expected_bad = 0;
  uint64_t unexplained_misses = 0;   // misses no injection explains
  uint64_t missing_misses = 0;       // deadline-breaking injections that did not miss
  uint64_t faults_survived = 0;
};

// Frames (0-based numbers below `frames`) that the plan corrupts, and that a
// deadline-breaking overrun hits while not corrupted (a bad frame is counted as bad only).
std::vector<uint64_t> expected_bad_frames(const SoakPlan& plan, uint64_t frames);
std::vector<uint64_t> expected_miss_frames(const SoakPlan& plan, uint64_t frames);

SoakVerdict judge_soak(const SoakPlan& plan, const SoakFacts& facts);

}  // namespace adit::cli
