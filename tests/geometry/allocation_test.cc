// Heap use of the fast tier, counted with the tests' counting allocator (it
// interposes glibc's malloc family and operator new, so it also sees libccd's
// C allocations).

#include <cstdlib>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "geometry/collision_world.h"
#include "geometry/geometry_internal.h"
#include "tests/geometry/test_util.h"
#include "tests/support/fcl_allocations.h"


namespace apverify::geometry {
namespace {

using Eigen::Isometry3d;

// True if some pair's fast signed distance is <= 0 at X (EPA runs, allocating).
bool AnyOverlap(const CollisionWorld& world, const std::vector<Isometry3d>& X) {
  for (int p = 0; p < static_cast<int>(world.pairs().size()); ++p) {
    const auto [a, b] = world.pairs()[p];
    for (const ConvexPiece& pa : world.body(a).pieces) {
      for (const ConvexPiece& pb : world.body(b).pieces) {
        if (FastPieceDistance(pa, X[a], pb, X[b]).signed_distance <= 0) return true;
      }
    }
  }
  return false;
}

// The counter sees operator new (sanity check of the instrument).
TEST(Allocation, CounterWorks) {
  StartCounting();
  auto* v = new std::vector<double>(100);
  apverify::testing::DoNotOptimize(v);
  apverify::testing::DoNotOptimize(v->data());
  StopCounting();
  delete v;
  EXPECT_GE(g_ours, 2);
}

// After the first query, a repeated fast Query allocates nothing at all when
// no hulls overlap; with overlapping hulls only FCL's EPA allocates (counted
// and printed), never apverify's own code.
TEST(Allocation, RepeatedFastQuery) {
  const std::uint64_t seed = 2024;
  std::mt19937_64 rng(seed);
  const CollisionWorld world = test::RandomWorld(rng, 15, 50);
  std::vector<std::vector<Isometry3d>> separated, overlapping;
  while (separated.size() < 10 || overlapping.size() < 10) {
    std::vector<Isometry3d> X = test::RandomPoses(rng, 15, 2.5);
    (AnyOverlap(world, X) ? overlapping : separated).push_back(std::move(X));
  }
  QueryResult out;
  world.Query(separated[0], 0.3, Backend::kFast, &out);  // sizes the result

  long calls = 0, fallbacks = 0;
  StartCounting();
  for (int rep = 0; rep < 5; ++rep) {
    for (const auto& X : separated) {
      world.Query(X, 0.3, Backend::kFast, &out);
      calls += out.narrow_phase_calls;
      fallbacks += out.closest.from_exact_fallback;
    }
  }
  StopCounting();
  const long sep_ours = g_ours, sep_fcl = g_fcl, sep_calls = calls;
  calls = 0;
  StartCounting();
  for (int rep = 0; rep < 5; ++rep) {
    for (const auto& X : overlapping) {
      world.Query(X, 0.3, Backend::kFast, &out);
      calls += out.narrow_phase_calls;
      fallbacks += out.closest.from_exact_fallback;
    }
  }
  StopCounting();
  const long ovl_ours = g_ours, ovl_fcl = g_fcl;
  std::cout << "separated configurations: " << (sep_ours + sep_fcl) / 50.0
            << " allocations per Query (" << sep_calls / 50.0 << " narrow-phase calls)\n"
            << "overlapping configurations: " << ovl_ours / 50.0 << " in apverify code, "
            << ovl_fcl / 50.0 << " inside FCL's EPA per Query (" << calls / 50.0
            << " narrow-phase calls)\n";
  EXPECT_EQ(fallbacks, 0) << "seed " << seed;  // a fallback would allocate (exact tier)
  EXPECT_EQ(sep_ours, 0) << "seed " << seed;
  EXPECT_EQ(sep_fcl, 0) << "seed " << seed;
  EXPECT_EQ(ovl_ours, 0) << "seed " << seed;
  EXPECT_GT(sep_calls, 0);
}

// Stock fcl::distance() (GST_LIBCCD) on separated hulls: measures its heap use
// per call (printed; FCL allocates) and checks that our direct libccd path
// gives the same distance.
TEST(Allocation, StockFclDistanceAllocatesPerCall) {
  const std::uint64_t seed = 8;
  std::mt19937_64 rng(seed);
  long stock = 0, ours = 0;
  int n = 0;
  while (n < 200) {
    const ConvexPiece a = ConvexPiece::FromPoints(test::RandomCloud(rng, 20), "a");
    const ConvexPiece b = ConvexPiece::FromPoints(test::RandomCloud(rng, 20), "b");
    const Isometry3d X_WA = test::RandomPose(rng, 1.0), X_WB = test::RandomPose(rng, 1.0);
    if (ExactPieceDistance(a, X_WA, b, X_WB).distance < 1e-3) continue;
    ++n;
    const internal::FastSolverPtr solver = internal::MakeFastSolver();
    internal::PieceDistance mine;
    StartCounting();
    internal::FastDistance(a, X_WA, b, X_WB, solver.get(), &mine);
    StopCounting();
    ours += g_ours + g_fcl;
    StartCounting();
    const internal::PieceDistance theirs = internal::StockFclDistance(a, X_WA, b, X_WB);
    StopCounting();
    stock += g_ours + g_fcl;
    EXPECT_NEAR(mine.distance, theirs.distance, 1e-12) << "seed " << seed << " pair " << n;
  }
  std::cout << "stock fcl::distance: " << stock / 200.0
            << " allocations per call; apverify's fast tier: " << ours / 200.0 << "\n";
  EXPECT_EQ(ours, 0);
  EXPECT_GT(stock, 0);  // if FCL stops allocating, update the notes in fast_distance.cc
}

}  // namespace
}  // namespace apverify::geometry
