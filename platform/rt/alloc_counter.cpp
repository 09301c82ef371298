#include "platform/rt/alloc_counter.h"

#include <atomic>

namespace adit::rt {
namespace {
// Constant-initialised: usable by the hooks before any dynamic initialiser has run.
std::atomic<bool> g_installed{false};
std::atomic<bool> g_enabled{false};
std::atomic<uint64_t> g_count{0};
thread_local uint64_t t_count = 0;
}  // namespace

bool alloc_hooks_installed() noexcept { return g_installed.load(std::memory_order_relaxed); }

void enable_alloc_counting() noexcept {
  g_count.store(0, std::memory_order_relaxed);
  g_enabled.store(true, std::memory_order_seq_cst);
}
void disable_alloc_counting() noexcept { g_enabled.store(false, std::memory_order_seq_cst); }
uint64_t heap_allocations() noexcept { return g_count.load(std::memory_order_relaxed); }
uint64_t thread_heap_allocations() noexcept { return t_count; }

namespace detail {
void note_allocation() noexcept {
  ++t_count;
  if (g_enabled.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}
void mark_hooks_installed() noexcept { g_installed.store(true, std::memory_order_relaxed); }
}  // namespace detail

}  // namespace adit::rt
