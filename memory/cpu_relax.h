#pragma once
// The spin-wait hint for busy loops: x86 `pause` (lets the sibling hyper-thread run and
// saves the memory-order mis-speculation on loop exit), aarch64 `yield`; nothing elsewhere.
// Not a yield to the scheduler: the thread keeps its core.

namespace adit {

inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield" ::: "memory");
#endif
}

}  // namespace adit
