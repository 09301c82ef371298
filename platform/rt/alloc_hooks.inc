// Replaced global allocation functions that count every allocation call (see
// platform/rt/alloc_counter.h). Include this file in exactly ONE translation unit of a
// program (replacement functions must be defined once), or link adit::alloc_counter.
//
// operator new/delete (all C++17 variants) forward to glibc's allocator directly. On glibc
// without sanitizers malloc & co. are replaced too, forwarding to the __libc_* entry
// points, so C allocations (strdup, fopen, ...) are counted as well. Under ASan/TSan the
// sanitizer owns malloc, so only operator new is counted there.
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "platform/rt/alloc_counter.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ADIT_ALLOC_HOOKS_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define ADIT_ALLOC_HOOKS_MALLOC 0
#endif
#endif
#if !defined(ADIT_ALLOC_HOOKS_MALLOC) && defined(__GLIBC__)
#define ADIT_ALLOC_HOOKS_MALLOC 1
#endif
#if !defined(ADIT_ALLOC_HOOKS_MALLOC)
#define ADIT_ALLOC_HOOKS_MALLOC 0
#endif

#if ADIT_ALLOC_HOOKS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}
#endif

namespace adit::rt::hooks {
inline void* raw_alloc(std::size_t size) noexcept {
#if ADIT_ALLOC_HOOKS_MALLOC
  return __libc_malloc(size == 0 ? 1 : size);
#else
  return std::malloc(size == 0 ? 1 : size);
#endif
}
inline void* raw_aligned(std::size_t size, std::size_t alignment) noexcept {
  if (size == 0) size = 1;
#if ADIT_ALLOC_HOOKS_MALLOC
  return __libc_memalign(alignment, size);
#else
  void* p = nullptr;
  return posix_memalign(&p, alignment, size) == 0 ? p : nullptr;
#endif
}
inline void raw_free(void* p) noexcept {
#if ADIT_ALLOC_HOOKS_MALLOC
  __libc_free(p);
#else
  std::free(p);
#endif
}
inline void* counted_new(std::size_t size) {
  adit::rt::detail::note_allocation();
  void* p = raw_alloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
inline void* counted_new_aligned(std::size_t size, std::align_val_t alignment) {
  adit::rt::detail::note_allocation();
  void* p = raw_aligned(size, static_cast<std::size_t>(alignment));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
struct Installer {
  Installer() noexcept { adit::rt::detail::mark_hooks_installed(); }
};
inline const Installer installer{};
}  // namespace adit::rt::hooks

// NOLINTBEGIN: the replaceable global allocation functions, exactly as the standard names them.
void* operator new(std::size_t size) { return adit::rt::hooks::counted_new(size); }
void* operator new[](std::size_t size) { return adit::rt::hooks::counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  adit::rt::detail::note_allocation();
  return adit::rt::hooks::raw_alloc(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  adit::rt::detail::note_allocation();
  return adit::rt::hooks::raw_alloc(size);
}
void* operator new(std::size_t size, std::align_val_t al) {
  return adit::rt::hooks::counted_new_aligned(size, al);
}
void* operator new[](std::size_t size, std::align_val_t al) {
  return adit::rt::hooks::counted_new_aligned(size, al);
}
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  adit::rt::detail::note_allocation();
  return adit::rt::hooks::raw_aligned(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  adit::rt::detail::note_allocation();
  return adit::rt::hooks::raw_aligned(size, static_cast<std::size_t>(al));
}
void operator delete(void* p) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete[](void* p) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { adit::rt::hooks::raw_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  adit::rt::hooks::raw_free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  adit::rt::hooks::raw_free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  adit::rt::hooks::raw_free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  adit::rt::hooks::raw_free(p);
}

#if ADIT_ALLOC_HOOKS_MALLOC
extern "C" {
void* malloc(std::size_t size) noexcept {
  adit::rt::detail::note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  adit::rt::detail::note_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  adit::rt::detail::note_allocation();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  adit::rt::detail::note_allocation();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  adit::rt::detail::note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  adit::rt::detail::note_allocation();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif
// NOLINTEND
