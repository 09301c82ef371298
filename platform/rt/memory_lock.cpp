#include "platform/rt/memory_lock.h"

#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace adit::rt {

bool lock_memory() noexcept {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
  const int err = errno;
  std::fprintf(stderr,
               "adit: warning: mlockall(MCL_CURRENT | MCL_FUTURE) failed: %s; pages may fault "
               "on the real-time threads\n",
               std::strerror(err));
  return false;
}

namespace {
// Not inlined, so the array is a real frame of its own and the compiler cannot drop it.
[[gnu::noinline]] void touch_stack(std::size_t bytes) noexcept {
  constexpr std::size_t kChunk = 16 * 1024;
  volatile unsigned char buffer[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 64) buffer[i] = 0;
  if (bytes > kChunk) touch_stack(bytes - kChunk);
  // The array escapes after the call: the stores stay, and no sibling-call optimisation
  // reuses this frame for the next chunk.
  asm volatile("" : : "r"(&buffer[0]) : "memory");
}
}  // namespace

void prefault_stack(std::size_t bytes) noexcept { touch_stack(bytes); }

}  // namespace adit::rt
