#pragma once
// Start-up memory hygiene for real-time processes: lock every page in RAM so that no page
// fault (a disk read, a zero-fill) lands on the hot path, and touch the stack of each
// real-time thread before it runs. Thread-safety: reentrant. Neither throws.
#include <cstddef>

namespace adit::rt {

inline constexpr std::size_t kStackPrefaultBytes = 256 * 1024;

// mlockall(MCL_CURRENT | MCL_FUTURE). On failure (no CAP_IPC_LOCK, RLIMIT_MEMLOCK) prints
// one warning to stderr naming errno and returns false; the process keeps running.
bool lock_memory() noexcept;

// Touches `bytes` of the calling thread's stack below the current frame so those pages
// are resident (and locked, after lock_memory()). Call first thing in a thread.
void prefault_stack(std::size_t bytes = kStackPrefaultBytes) noexcept;

}  // namespace adit::rt
