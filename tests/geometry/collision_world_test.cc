// CollisionWorld: argument checks, broad phase against brute force, tiers
// agreeing on d* in multi-body worlds, frames of the reported points.
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/collision_world.h"
#include "tests/geometry/test_util.h"

namespace apverify::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;

CollisionBody OneBox(const std::string& name) {
  return {name, {test::Box(Vector3d(0.1, 0.1, 0.1), name)}};
}

// Bad pairs (out of range, same body twice, body without pieces) throw
// std::invalid_argument naming the values.
TEST(CollisionWorld, ConstructorRejectsBadPairs) {
  auto bodies = [] { return std::vector<CollisionBody>{OneBox("a"), OneBox("b"), {"empty", {}}}; };
  try {
    CollisionWorld(bodies(), {{0, 3}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("(0, 3)"));
    EXPECT_THAT(e.what(), HasSubstr("out of range"));
  }
  try {
    CollisionWorld(bodies(), {{0, 1}, {1, 1}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("pair 1 (1, 1)"));
    EXPECT_THAT(e.what(), HasSubstr("twice"));
  }
  try {
    CollisionWorld(bodies(), {{0, 2}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'empty'"));
    EXPECT_THAT(e.what(), HasSubstr("no collision pieces"));
  }
  EXPECT_THROW(CollisionWorld(bodies(), {{-1, 0}}), std::invalid_argument);
}

// Query and QueryPair check their arguments.
TEST(CollisionWorld, QueryRejectsMisuse) {
  const CollisionWorld world({OneBox("a"), OneBox("b")}, {{0, 1}});
  QueryResult out;
  std::vector<Isometry3d> X(2, Isometry3d::Identity());
  EXPECT_THROW(world.Query({Isometry3d::Identity()}, 0.1, Backend::kFast, &out),
               std::invalid_argument);
  EXPECT_THROW(world.QueryPair(1, X, Backend::kFast), std::invalid_argument);
  const CollisionWorld no_pairs({OneBox("a"), OneBox("b")}, {});
  EXPECT_THROW(no_pairs.Query(X, 0.1, Backend::kFast, &out), std::invalid_argument);
  X[1].translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(world.Query(X, 0.1, Backend::kFast, &out), std::invalid_argument);
}

// Two boxes 1 m apart along x: d*, body-frame points, e_BA_W and within.
TEST(CollisionWorld, ReportsPointsInBodyFrames) {
  const CollisionWorld world({OneBox("a"), OneBox("b")}, {{0, 1}});
  std::vector<Isometry3d> X(2, Isometry3d::Identity());
  X[0].translation() = Vector3d(1, 2, 3);
  X[1].linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  X[1].translation() = Vector3d(2.2, 2, 3);
  for (const Backend backend : {Backend::kFast, Backend::kExact}) {
    QueryResult out;
    world.Query(X, 1.5, backend, &out);
    const PairResult& r = out.closest;
    EXPECT_EQ(r.pair, 0);
    EXPECT_EQ(r.body_a, 0);
    EXPECT_EQ(r.body_b, 1);
    EXPECT_NEAR(r.distance, 1.0, 1e-9);
    EXPECT_NEAR(r.p_AA.x(), 0.1, 1e-9);
    EXPECT_NEAR(r.p_BB.y(), 0.1, 1e-9);  // B's +y face points along world -x
    EXPECT_LE((X[0] * r.p_AA - r.p_WA).norm(), 1e-12);
    EXPECT_LE((X[1] * r.p_BB - r.p_WB).norm(), 1e-12);
    EXPECT_LE((r.e_BA_W - Vector3d(-1, 0, 0)).norm(), 1e-9);
    ASSERT_EQ(out.within.size(), 1u);
    world.Query(X, 0.5, backend, &out);
    EXPECT_TRUE(out.within.empty());
    EXPECT_EQ(out.closest.pair, 0);
    if (backend == Backend::kExact) {
      EXPECT_EQ(r.exact_sq_numerator, "1");
      EXPECT_EQ(r.exact_sq_denominator, "1");
    }
  }
}

// Brute force over all pairs with QueryPair: d* and the within-cutoff set.
struct Brute {
  double best{std::numeric_limits<double>::infinity()};
  double second{std::numeric_limits<double>::infinity()};  // next best other pair
  int pair{-1};
  std::set<int> within;
};
Brute BruteForce(const CollisionWorld& world, const std::vector<Isometry3d>& X, double cutoff,
                 Backend backend) {
  Brute b;
  for (int p = 0; p < static_cast<int>(world.pairs().size()); ++p) {
    const PairResult r = world.QueryPair(p, X, backend);
    if (r.distance <= cutoff) b.within.insert(p);
    if (r.distance < b.best) {
      b.second = b.best;
      b.best = r.distance;
      b.pair = p;
    } else {
      b.second = std::min(b.second, r.distance);
    }
  }
  return b;
}

std::set<int> WithinSet(const QueryResult& out) {
  std::set<int> s;
  for (const PairResult& r : out.within) s.insert(r.pair);
  return s;
}

// The broad phase gives the same d* and within-cutoff set as brute force over
// all pairs, over random worlds and configurations (fast tier), and it
// actually prunes.
TEST(CollisionWorld, BroadPhaseMatchesBruteForceFast) {
  const std::uint64_t seed = 424242;
  std::mt19937_64 rng(seed);
  long calls = 0, all_piece_pairs = 0;
  for (int w = 0; w < 10; ++w) {
    const CollisionWorld world = test::RandomWorld(rng, 15, 50);
    QueryResult out;
    for (int c = 0; c < 40; ++c) {
      const std::vector<Isometry3d> X = test::RandomPoses(rng, 15, 1.5);
      const double cutoff = std::uniform_real_distribution<double>(0.0, 0.6)(rng);
      const std::string ctx = "seed " + std::to_string(seed) + " world " + std::to_string(w) +
                              " config " + std::to_string(c);
      world.Query(X, cutoff, Backend::kFast, &out);
      const Brute b = BruteForce(world, X, cutoff, Backend::kFast);
      EXPECT_EQ(out.closest.distance, b.best) << ctx;
      if (b.second > b.best) {
        EXPECT_EQ(out.closest.pair, b.pair) << ctx;
      }
      EXPECT_EQ(WithinSet(out), b.within) << ctx;
      for (const PairResult& r : out.within) EXPECT_LE(r.distance, cutoff) << ctx;
      calls += out.narrow_phase_calls;
      for (const auto& [a, bb] : world.pairs()) {
        all_piece_pairs += world.body(a).pieces.size() * world.body(bb).pieces.size();
      }
    }
  }
  std::cout << "narrow-phase calls: " << calls << " of " << all_piece_pairs << " piece pairs\n";
  EXPECT_LT(calls, all_piece_pairs / 2);
}

// The same in the exact tier, on fewer configurations (it is slow).
TEST(CollisionWorld, BroadPhaseMatchesBruteForceExact) {
  const std::uint64_t seed = 77;
  std::mt19937_64 rng(seed);
  const CollisionWorld world = test::RandomWorld(rng, 8, 16);
  QueryResult out;
  for (int c = 0; c < 5; ++c) {
    const std::vector<Isometry3d> X = test::RandomPoses(rng, 8, 1.0);
    const double cutoff = 0.3;
    const std::string ctx = "seed " + std::to_string(seed) + " config " + std::to_string(c);
    world.Query(X, cutoff, Backend::kExact, &out);
    const Brute b = BruteForce(world, X, cutoff, Backend::kExact);
    EXPECT_EQ(out.closest.distance, b.best) << ctx;
    EXPECT_EQ(WithinSet(out), b.within) << ctx;
  }
}

// In multi-body worlds the tiers agree on d* within 1e-9 m and on the pair
// and pieces realising it (unless another pair is within 1e-6 m of d*), and
// on the within-cutoff set (away from the cutoff).
TEST(CollisionWorld, TiersAgreeOnClosestPair) {
  const std::uint64_t seed = 31337;
  std::mt19937_64 rng(seed);
  int compared = 0;
  for (int w = 0; w < 4; ++w) {
    const CollisionWorld world = test::RandomWorld(rng, 15, 50);
    QueryResult fast, exact;
    for (int c = 0; c < 5; ++c) {
      const std::vector<Isometry3d> X = test::RandomPoses(rng, 15, 2.0);
      const double cutoff = 0.2;
      const std::string ctx = "seed " + std::to_string(seed) + " world " + std::to_string(w) +
                              " config " + std::to_string(c);
      world.Query(X, cutoff, Backend::kFast, &fast);
      world.Query(X, cutoff, Backend::kExact, &exact);
      EXPECT_NEAR(fast.closest.distance, exact.closest.distance, 1e-9) << ctx;
      const Brute b = BruteForce(world, X, cutoff, Backend::kExact);
      if (exact.closest.distance > 0 && b.second - b.best > 1e-6) {
        ++compared;
        EXPECT_EQ(fast.closest.pair, exact.closest.pair) << ctx;
        EXPECT_EQ(fast.closest.piece_a, exact.closest.piece_a) << ctx;
        EXPECT_EQ(fast.closest.piece_b, exact.closest.piece_b) << ctx;
        EXPECT_LE((fast.closest.p_WA - exact.closest.p_WA).norm(), 1e-6) << ctx;
      }
      ASSERT_EQ(fast.within.size(), exact.within.size()) << ctx;
      for (std::size_t i = 0; i < fast.within.size(); ++i) {
        EXPECT_EQ(fast.within[i].pair, exact.within[i].pair) << ctx;
        EXPECT_NEAR(fast.within[i].distance, exact.within[i].distance, 1e-9) << ctx;
      }
    }
  }
  EXPECT_GT(compared, 5);
}

}  // namespace
}  // namespace apverify::geometry
