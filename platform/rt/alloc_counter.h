#pragma once
// Heap allocation counting, to prove that the run phase does not allocate.
//
// The counting itself lives in the replaced global operator new (every variant) and, on
// glibc without sanitizers, malloc/calloc/realloc/aligned_alloc/posix_memalign/memalign:
// platform/rt/alloc_hooks.inc, which exactly ONE translation unit of a program includes
// (or the program links adit::alloc_counter, which is that TU). Without the hooks every
// count stays 0 and alloc_hooks_installed() is false.
//
// Two counts: per thread (always on, since the thread started; a plain thread_local
// increment) and process-wide (an atomic, only between enable and disable).
// Thread-safety: all functions may be called from any thread. No allocation.
#include <cstdint>

namespace adit::rt {

// True when the program contains the hooks (so a count of 0 means "no allocation").
bool alloc_hooks_installed() noexcept;

// Starts process-wide counting from 0. disable stops it (the count is kept).
void enable_alloc_counting() noexcept;
void disable_alloc_counting() noexcept;
// Process-wide allocation calls since the last enable_alloc_counting().
uint64_t heap_allocations() noexcept;
// Allocation calls made by the calling thread since it started (counted whether or not
// process-wide counting is enabled).
uint64_t thread_heap_allocations() noexcept;

namespace detail {
void note_allocation() noexcept;      // called by the hooks, once per allocation call
void mark_hooks_installed() noexcept; // called by the hooks' static initialiser
}  // namespace detail

}  // namespace adit::rt
