#pragma once
// Counts every heap allocation of the test binary that includes this header (STYLE.md: prove
// that per-step work allocates nothing). It replaces the global operator new/delete, so include
// it in exactly one source file of a test binary.
//
// The replacement pair is malloc/free by design; GCC's -Wmismatched-new-delete cannot see that
// once it inlines them (seen at -O1 in the sanitizer build), hence the pragma.
#include <atomic>
#include <cstdlib>
#include <new>

namespace rotorftc::testing {
/// Heap allocations so far (all threads).
inline std::atomic<long> g_allocations{0};
inline long allocations() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace rotorftc::testing

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  rotorftc::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
