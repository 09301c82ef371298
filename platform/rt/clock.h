#pragma once
// Monotonic time for the real-time threads: CLOCK_MONOTONIC in int64 nanoseconds (about
// 292 years of range), read through the vDSO (no syscall), and an absolute-time sleep;
// CLOCK_REALTIME for time stamps other programs read.
// Thread-safety: all functions are reentrant. No allocation.
#include <cerrno>
#include <cstdint>
#include <ctime>

namespace adit::rt {

inline constexpr int64_t kNsPerMs = 1'000'000;
inline constexpr int64_t kNsPerS = 1'000'000'000;

// CLOCK_MONOTONIC now, nanoseconds.
inline int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + static_cast<int64_t>(ts.tv_nsec);
}

// CLOCK_REALTIME now, nanoseconds since the Unix epoch: the clock of ROS 2 time stamps
// (builtin_interfaces/Time), for stamps that another machine or process compares.
inline int64_t real_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + static_cast<int64_t>(ts.tv_nsec);
}

// CPU time of the calling thread, nanoseconds: what a step cost the CPU, without the time
// the thread waited preempted (a profile on a busy machine; not a deadline clock).
inline int64_t thread_cpu_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + static_cast<int64_t>(ts.tv_nsec);
}

inline timespec to_timespec(int64_t t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerS);
  return ts;
}

// Sleeps until CLOCK_MONOTONIC reaches t_ns (clock_nanosleep TIMER_ABSTIME, so a schedule
// t0 + n * period never drifts). Restarts after signals (EINTR); returns at once when
// t_ns is already past. Negative t_ns returns at once.
inline void sleep_until_ns(int64_t t_ns) noexcept {
  if (t_ns <= 0) return;
  const timespec ts = to_timespec(t_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Spins on the clock until t_ns (no syscall): for fault injection and tests.
inline void busy_wait_until_ns(int64_t t_ns) noexcept {
  while (now_ns() < t_ns) {
  }
}

}  // namespace adit::rt
