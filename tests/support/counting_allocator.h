#pragma once
// A counting allocator for tests that show a hot path allocates nothing.
// Linking counting_allocator.cc replaces the global operator new/delete (for
// std::vector, std::string, ...) and malloc & co. (Eigen's aligned_malloc
// calls std::malloc directly): link it only into executables that want it.
#include <utility>

namespace apverify::testing {

/// Starts counting heap allocations (of this process, every thread).
void StartCountingAllocations();
/// Stops counting and returns the allocations since the start.
long StopCountingAllocations();

/// Allocations made while `is_excluded()` is true are counted apart from the
/// others (third-party code whose heap use a test reports but does not own);
/// null counts every allocation as the test's own.
void SetExcludedAllocations(bool (*is_excluded)());
/// The excluded allocations of the last counting interval.
long ExcludedAllocations();

/// Keeps the compiler from eliding an allocation the test makes on purpose
/// (C++14 lets it drop a new/delete pair whose object is unused).
void DoNotOptimize(const void* p);

/// The heap allocations made while `fn` runs.
template <typename Fn>
long CountAllocations(Fn&& fn) {
  StartCountingAllocations();
  std::forward<Fn>(fn)();
  return StopCountingAllocations();
}

}  // namespace apverify::testing
