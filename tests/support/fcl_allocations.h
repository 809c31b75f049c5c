#pragma once
// Counting for the fast distance tier's allocation tests: our allocations
// and those made inside FCL's calls are counted apart (FCL's EPA allocates on
// overlapping hulls, which the tests report but do not own). Include in one
// test file of an executable linked with the counting allocator.
#include "geometry/geometry_internal.h"
#include "tests/support/counting_allocator.h"

namespace {
// Of the last counting interval.
long g_ours = 0, g_fcl = 0;
void StartCounting() {
  apverify::testing::SetExcludedAllocations(&apverify::geometry::internal::InsideFclCall);
  apverify::testing::StartCountingAllocations();
}
void StopCounting() {
  g_ours = apverify::testing::StopCountingAllocations();
  g_fcl = apverify::testing::ExcludedAllocations();
}
}  // namespace
