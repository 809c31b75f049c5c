// The counting allocator (see counting_allocator.h). The replacements
// forward to glibc's __libc_* entry points, or under AddressSanitizer to the
// sanitizer's own allocator (its __interceptor_* entry points, in GCC's
// libasan and clang's runtime alike), so that ASan still sees, checks and
// leak-checks every block: calling glibc directly under ASan mixed two heaps
// and crashed.
#include "tests/support/counting_allocator.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <new>

// ---------------------------------------------------------------------------
// Counting allocator. Global operator new/delete are replaced (catches
// std::vector, std::string, ...), and so is malloc & co., because Eigen's
// aligned_malloc calls std::malloc directly, never operator new. The
// replacements forward to APVERIFY_REAL (below).
// ---------------------------------------------------------------------------
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
std::atomic<long> g_excluded{0};
std::atomic<bool (*)()> g_is_excluded{nullptr};
inline void CountAllocation() {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  bool (*is_excluded)() = g_is_excluded.load(std::memory_order_relaxed);
  if (is_excluded != nullptr && is_excluded())
    g_excluded.fetch_add(1, std::memory_order_relaxed);
  else
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
#define APVERIFY_COUNTING_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define APVERIFY_COUNTING_UNDER_ASAN 1
#endif
#endif

extern "C" {
#ifdef APVERIFY_COUNTING_UNDER_ASAN
// The sanitizer's allocator (what its malloc interceptor calls).
void* __interceptor_malloc(size_t size);
void __interceptor_free(void* ptr);
void* __interceptor_calloc(size_t count, size_t size);
void* __interceptor_realloc(void* ptr, size_t size);
void* __interceptor_memalign(size_t alignment, size_t size);
#define APVERIFY_REAL(name) __interceptor_##name
#else
void* __libc_malloc(size_t size);
void __libc_free(void* ptr);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* ptr, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
#define APVERIFY_REAL(name) __libc_##name
#endif

void* malloc(size_t size) noexcept {
  CountAllocation();
  return APVERIFY_REAL(malloc)(size);
}
void free(void* ptr) noexcept { APVERIFY_REAL(free)(ptr); }
void* calloc(size_t count, size_t size) noexcept {
  CountAllocation();
  return APVERIFY_REAL(calloc)(count, size);
}
void* realloc(void* ptr, size_t size) noexcept {
  CountAllocation();
  return APVERIFY_REAL(realloc)(ptr, size);
}
void* memalign(size_t alignment, size_t size) noexcept {
  CountAllocation();
  return APVERIFY_REAL(memalign)(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) noexcept {
  CountAllocation();
  return APVERIFY_REAL(memalign)(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  CountAllocation();
  void* p = APVERIFY_REAL(memalign)(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"

void* operator new(std::size_t size) {
  CountAllocation();
  void* p = APVERIFY_REAL(malloc)(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  CountAllocation();
  return APVERIFY_REAL(malloc)(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
void* operator new(std::size_t size, std::align_val_t align) {
  CountAllocation();
  void* p = APVERIFY_REAL(memalign)(static_cast<size_t>(align), size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
}
void* operator new(std::size_t size, std::align_val_t align,
                   const std::nothrow_t&) noexcept {
  CountAllocation();
  return APVERIFY_REAL(memalign)(static_cast<size_t>(align), size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, std::align_val_t align,
                     const std::nothrow_t& t) noexcept {
  return operator new(size, align, t);
}
void operator delete(void* p) noexcept { APVERIFY_REAL(free)(p); }
void operator delete[](void* p) noexcept { APVERIFY_REAL(free)(p); }
void operator delete(void* p, std::size_t) noexcept { APVERIFY_REAL(free)(p); }
void operator delete[](void* p, std::size_t) noexcept { APVERIFY_REAL(free)(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { APVERIFY_REAL(free)(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  APVERIFY_REAL(free)(p);
}
void operator delete(void* p, std::align_val_t) noexcept { APVERIFY_REAL(free)(p); }
void operator delete[](void* p, std::align_val_t) noexcept { APVERIFY_REAL(free)(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  APVERIFY_REAL(free)(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  APVERIFY_REAL(free)(p);
}

namespace apverify::testing {

void SetExcludedAllocations(bool (*is_excluded)()) { g_is_excluded.store(is_excluded); }

long ExcludedAllocations() { return g_excluded.load(); }

void StartCountingAllocations() {
  g_allocations.store(0);
  g_excluded.store(0);
  g_counting.store(true);
}

void DoNotOptimize(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

long StopCountingAllocations() {
  g_counting.store(false);
  return g_allocations.load();
}

}  // namespace apverify::testing
