#pragma once
// RtThread: a std::thread that, before running its body, names itself, pins itself to a
// CPU, sets its scheduling policy and priority and prefaults its stack; and records what
// was actually applied. Real-time scheduling is best effort: when SCHED_FIFO is refused
// (EPERM: no CAP_SYS_NICE / RLIMIT_RTPRIO), one warning is printed per process and the
// thread runs with SCHED_OTHER, which applied() reports. Nothing here fails the program
// except a bad config (name too long, negative priority) or thread creation itself.
//
// Thread-safety: start/join/applied from the owning thread only.
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "memory/expected.h"

namespace adit::rt {

enum class SchedPolicy : uint8_t { kOther, kFifo };
const char* to_string(SchedPolicy policy) noexcept;  // "OTHER" / "FIFO"

struct ThreadConfig {
  std::string name;                       // pthread name, 1..15 characters
  int cpu = -1;                           // CPU to pin to; -1 = no affinity
  SchedPolicy policy = SchedPolicy::kOther;
  int priority = 0;                       // SCHED_FIFO priority 1..99; ignored for OTHER
};

// What the thread really runs with (cpu -1 when pinning failed or was not asked for).
struct AppliedThread {
  std::string name;
  int cpu = -1;
  SchedPolicy policy = SchedPolicy::kOther;
  int priority = 0;
  bool realtime = false;  // policy == kFifo was applied
};

// Validates a thread config: name length, priority range for FIFO, cpu >= -1.
Status validate(const ThreadConfig& config);

// Forces the "SCHED_FIFO refused" path (as if EPERM) for every later thread; also set by
// the environment variable ADIT_NO_REALTIME=1. For tests and for machines where RT
// scheduling is possible but unwanted.
void set_realtime_denied(bool denied) noexcept;
bool realtime_denied() noexcept;
// How many times the process-wide "no real-time scheduling" warning was printed (0 or 1).
int realtime_warning_count() noexcept;

class RtThread {
 public:
  RtThread() = default;
  RtThread(RtThread&&) = default;
  RtThread& operator=(RtThread&&) = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  ~RtThread();  // joins if still joinable

  // Starts the thread and returns once it has applied its settings (so applied() is
  // valid). The body then runs on the new thread. Start-up only: allocates.
  Status start(const ThreadConfig& config, std::function<void()> body);
  void join();
  bool joinable() const noexcept { return thread_.joinable(); }
  const AppliedThread& applied() const noexcept { return applied_; }

 private:
  std::thread thread_;
  AppliedThread applied_;
};

// Applies name/affinity/policy to the calling thread (what RtThread does first). Exposed
// for the main thread of a program.
AppliedThread apply_to_current_thread(const ThreadConfig& config) noexcept;

}  // namespace adit::rt
