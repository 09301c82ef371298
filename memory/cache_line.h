#pragma once
// The cache-line size used to keep counters written by different threads apart.
// 64 bytes on x86-64 and on the TX2's Cortex-A57/Denver2 cores.
#include <cstddef>

namespace adit {
inline constexpr std::size_t kCacheLine = 64;
}  // namespace adit
