// Narrow-phase tests of the two tiers: agreement, symmetry, invariance,
// closest points, analytic box cases, overlap.
#include <cmath>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/collision_world.h"
#include "geometry/convex_piece.h"
#include "tests/geometry/test_util.h"

namespace apverify::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using test::Box;
using test::MaxFacePlaneExcess;
using test::RandomCloud;
using test::RandomPose;

constexpr double kTol = 1e-9;  // [m] agreement of the tiers

// A random separated-or-not pair: B is placed at a random direction from A at
// about the sum of the bounding radii times a random factor.
struct RandomPair {
  ConvexPiece a, b;
  Isometry3d X_WA, X_WB;
};

RandomPair MakeRandomPair(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> n(4, 40);
  std::uniform_real_distribution<double> s(0.2, 1.3);
  ConvexPiece a = ConvexPiece::FromPoints(RandomCloud(rng, n(rng)), "a");
  ConvexPiece b = ConvexPiece::FromPoints(RandomCloud(rng, n(rng)), "b");
  const Isometry3d X_WA = RandomPose(rng, 1.0);
  Isometry3d X_WB = RandomPose(rng, 0.0);
  const Vector3d dir = test::RandomRotation(rng) * Vector3d::UnitX();
  X_WB.translation() = X_WA * a.bounding_center() - X_WB.linear() * b.bounding_center() +
                       dir * (a.bounding_radius() + b.bounding_radius()) * s(rng);
  return {a, b, X_WA, X_WB};
}

// Squared distance of the exact tier's fraction, as a double.
double FractionToDouble(const PairResult& r) {
  return std::stod(r.exact_sq_numerator) / std::stod(r.exact_sq_denominator);
}

// Checks that r's points lie on (or in) the hulls and are d apart.
void ExpectValidWitnesses(const ConvexPiece& a, const Isometry3d& X_WA, const ConvexPiece& b,
                          const Isometry3d& X_WB, const PairResult& r, const std::string& ctx) {
  EXPECT_LE(MaxFacePlaneExcess(a, X_WA.inverse() * r.p_WA), kTol) << ctx;
  EXPECT_LE(MaxFacePlaneExcess(b, X_WB.inverse() * r.p_WB), kTol) << ctx;
  EXPECT_LE((X_WA * r.p_AA - r.p_WA).norm(), 1e-12) << ctx;
  EXPECT_LE((X_WB * r.p_BB - r.p_WB).norm(), 1e-12) << ctx;
  EXPECT_NEAR((r.p_WA - r.p_WB).norm(), r.distance, kTol) << ctx;
  if (r.distance > 0) {
    EXPECT_NEAR(r.e_BA_W.norm(), 1.0, 1e-12) << ctx;
    EXPECT_LE((r.e_BA_W * r.distance - (r.p_WA - r.p_WB)).norm(), kTol) << ctx;
  }
}

// The fast and exact tiers agree within 1e-9 m on >= 1000 random separated
// pairs, and both tiers' witnesses are valid.
TEST(DistanceTiers, AgreeOnRandomSeparatedPairs) {
  const std::uint64_t seed = 20240611;
  std::mt19937_64 rng(seed);
  int separated = 0, overlapping = 0, fallbacks = 0;
  double worst = 0;
  for (int trial = 0; separated < 1000; ++trial) {
    const RandomPair p = MakeRandomPair(rng);
    const std::string ctx = "seed " + std::to_string(seed) + " trial " + std::to_string(trial);
    const PairResult e = ExactPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    const PairResult f = FastPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    if (e.distance == 0) {
      ++overlapping;
      EXPECT_LE(f.distance, kTol) << ctx;
      continue;
    }
    ++separated;
    fallbacks += f.from_exact_fallback;
    worst = std::max(worst, std::abs(f.distance - e.distance));
    ASSERT_NEAR(f.distance, e.distance, kTol) << ctx;
    EXPECT_NEAR(FractionToDouble(e), e.distance * e.distance, 1e-12 * (1 + e.distance)) << ctx;
    ExpectValidWitnesses(p.a, p.X_WA, p.b, p.X_WB, e, ctx + " exact");
    ExpectValidWitnesses(p.a, p.X_WA, p.b, p.X_WB, f, ctx + " fast");
  }
  RecordProperty("worst_abs_difference_m", std::to_string(worst));
  std::cout << "separated " << separated << ", overlapping " << overlapping
            << ", fast-tier fallbacks " << fallbacks << ", worst |fast - exact| " << worst
            << " m\n";
  EXPECT_GT(overlapping, 0);  // the generator also exercises overlap
}

// d(A, B) = d(B, A) in both tiers; the exact fraction is identical.
TEST(DistanceTiers, Symmetric) {
  const std::uint64_t seed = 7;
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 100; ++trial) {
    const RandomPair p = MakeRandomPair(rng);
    const std::string ctx = "seed " + std::to_string(seed) + " trial " + std::to_string(trial);
    const PairResult e_ab = ExactPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    const PairResult e_ba = ExactPieceDistance(p.b, p.X_WB, p.a, p.X_WA);
    EXPECT_EQ(e_ab.exact_sq_numerator, e_ba.exact_sq_numerator) << ctx;
    EXPECT_EQ(e_ab.exact_sq_denominator, e_ba.exact_sq_denominator) << ctx;
    EXPECT_EQ(e_ab.distance, e_ba.distance) << ctx;
    const PairResult f_ab = FastPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    const PairResult f_ba = FastPieceDistance(p.b, p.X_WB, p.a, p.X_WA);
    EXPECT_NEAR(f_ab.distance, f_ba.distance, kTol) << ctx;
    if (e_ab.distance > 0) {
      EXPECT_LE((f_ab.e_BA_W + f_ba.e_BA_W).norm(), 1e-6) << ctx;
    }
  }
}

// Moving both bodies by the same rigid motion leaves the distance unchanged.
TEST(DistanceTiers, InvariantUnderCommonRigidMotion) {
  const std::uint64_t seed = 11;
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 100; ++trial) {
    const RandomPair p = MakeRandomPair(rng);
    const Isometry3d X_VW = RandomPose(rng, 3.0);
    const std::string ctx = "seed " + std::to_string(seed) + " trial " + std::to_string(trial);
    const PairResult e0 = ExactPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    const PairResult e1 = ExactPieceDistance(p.a, X_VW * p.X_WA, p.b, X_VW * p.X_WB);
    EXPECT_NEAR(e0.distance, e1.distance, kTol) << ctx;
    const PairResult f0 = FastPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    const PairResult f1 = FastPieceDistance(p.a, X_VW * p.X_WA, p.b, X_VW * p.X_WB);
    EXPECT_NEAR(f0.distance, f1.distance, kTol) << ctx;
    if (e0.distance > 1e-6) {
      // The witnesses move with the bodies (unique for generic random hulls).
      EXPECT_LE((X_VW * e0.p_WA - e1.p_WA).norm(), 1e-6) << ctx;
      EXPECT_LE((e0.p_AA - e1.p_AA).norm(), 1e-6) << ctx;
    }
  }
}

Isometry3d Pose(const Eigen::Matrix3d& R, const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// Checks one analytic case in both tiers: distance and, where unique, points.
void ExpectCase(const ConvexPiece& a, const Isometry3d& X_WA, const ConvexPiece& b,
                const Isometry3d& X_WB, double d, const Vector3d* p_WA, const Vector3d* p_WB,
                const std::string& name) {
  for (const Backend backend : {Backend::kFast, Backend::kExact}) {
    const std::string ctx = name + (backend == Backend::kFast ? " fast" : " exact");
    const PairResult r = backend == Backend::kFast ? FastPieceDistance(a, X_WA, b, X_WB)
                                                   : ExactPieceDistance(a, X_WA, b, X_WB);
    EXPECT_NEAR(r.distance, d, kTol) << ctx;
    EXPECT_NEAR(r.signed_distance, d, kTol) << ctx;
    if (p_WA != nullptr) {
      EXPECT_LE((r.p_WA - *p_WA).norm(), kTol) << ctx << " p_WA " << r.p_WA.transpose();
      EXPECT_LE((r.p_WB - *p_WB).norm(), kTol) << ctx << " p_WB " << r.p_WB.transpose();
    }
    ExpectValidWitnesses(a, X_WA, b, X_WB, r, ctx);
  }
}

// Unit cubes face to face along x: distance 1, any points on the facing
// faces (here the faces' overlap is the whole face).
TEST(DistanceBoxes, FaceToFace) {
  const ConvexPiece cube = Box(Vector3d(0.5, 0.5, 0.5));
  const Isometry3d X_WA = Isometry3d::Identity();
  const Isometry3d X_WB = Pose(Eigen::Matrix3d::Identity(), Vector3d(2, 0.3, -0.2));
  ExpectCase(cube, X_WA, cube, X_WB, 1.0, nullptr, nullptr, "face-face");
  for (const PairResult& r : {FastPieceDistance(cube, X_WA, cube, X_WB),
                              ExactPieceDistance(cube, X_WA, cube, X_WB)}) {
    EXPECT_NEAR(r.p_WA.x(), 0.5, kTol);
    EXPECT_NEAR(r.p_WB.x(), 1.5, kTol);
    EXPECT_LE((r.e_BA_W - Vector3d(-1, 0, 0)).norm(), kTol);
  }
}

// Crossing edges: A rolled 45 deg about x (top edge along x at z = sqrt(2)/2),
// B pitched 45 deg about y (bottom edge along y); distance h - sqrt(2).
TEST(DistanceBoxes, EdgeToEdge) {
  const ConvexPiece cube = Box(Vector3d(0.5, 0.5, 0.5));
  const double h = 2.0, s = std::sqrt(2.0) / 2;
  const Isometry3d X_WA =
      Pose(Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitX()).toRotationMatrix(), Vector3d::Zero());
  const Isometry3d X_WB =
      Pose(Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitY()).toRotationMatrix(), Vector3d(0, 0, h));
  const Vector3d p_WA(0, 0, s), p_WB(0, 0, h - s);
  ExpectCase(cube, X_WA, cube, X_WB, h - 2 * s, &p_WA, &p_WB, "edge-edge");
}

// A cube balanced on a vertex above a flat box: distance h - 0.1 - sqrt(3)/2.
TEST(DistanceBoxes, VertexToFace) {
  const ConvexPiece slab = Box(Vector3d(2, 2, 0.1));
  const ConvexPiece cube = Box(Vector3d(0.5, 0.5, 0.5));
  const double h = 1.5;
  // Rotate the cube's diagonal (1, 1, 1) onto -z.
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Vector3d(1, 1, 1), Vector3d(0, 0, -1)).toRotationMatrix();
  const Isometry3d X_WA = Isometry3d::Identity();
  const Isometry3d X_WB = Pose(R, Vector3d(0.2, -0.1, h));
  const Vector3d p_WA(0.2, -0.1, 0.1), p_WB(0.2, -0.1, h - std::sqrt(3.0) / 2);
  ExpectCase(slab, X_WA, cube, X_WB, h - 0.1 - std::sqrt(3.0) / 2, &p_WA, &p_WB, "vertex-face");
}

// Regular 12-sided prisms side by side: distance between parallel faces.
TEST(DistanceBoxes, PrismsSideBySide) {
  const ConvexPiece prism = test::Prism(12, 0.1, 0.3);
  const double apothem = 0.1 * std::cos(M_PI / 12);
  // Rotate B so that a face (not a vertex) of each points along x.
  const Isometry3d X_WA =
      Pose(Eigen::AngleAxisd(M_PI / 12, Vector3d::UnitZ()).toRotationMatrix(), Vector3d::Zero());
  const Isometry3d X_WB = Pose(X_WA.linear(), Vector3d(0.5, 0, 0.05));
  ExpectCase(prism, X_WA, prism, X_WB, 0.5 - 2 * apothem, nullptr, nullptr, "prisms");
}

// Symmetric configurations (boxes turned by multiples of 90 deg, offsets on
// a lattice) where FCL's _ccdDist termination test stalls early (seen: 1.0198
// m for 1.0 m face to face): the fast tier converges to the exact distance.
TEST(DistanceBoxes, SymmetricConfigurationsConverge) {
  const ConvexPiece a = Box(Vector3d(0.1, 0.1, 0.1)), b = Box(Vector3d(0.2, 0.1, 0.05));
  int n = 0, fallbacks = 0;
  for (int rot = 0; rot < 24; ++rot) {
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(M_PI / 2 * (rot % 4), Vector3d::UnitZ()) *
         Eigen::AngleAxisd(M_PI / 2 * ((rot / 4) % 3), Vector3d::UnitX()) *
         Eigen::AngleAxisd(M_PI / 2 * (rot / 12), Vector3d::UnitY()))
            .toRotationMatrix();
    for (int i = -2; i <= 2; ++i) {
      for (int j = -2; j <= 2; ++j) {
        for (int k = -2; k <= 2; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          const Vector3d p = 0.6 * Vector3d(i, j, k) + Vector3d(0.05 * (j % 2), 0, 0);
          const Isometry3d X_WA = Pose(Eigen::Matrix3d::Identity(), Vector3d(1, 2, 3));
          const Isometry3d X_WB = Pose(R, Vector3d(1, 2, 3) + p);
          const PairResult e = ExactPieceDistance(a, X_WA, b, X_WB);
          const PairResult f = FastPieceDistance(a, X_WA, b, X_WB);
          fallbacks += f.from_exact_fallback;
          ++n;
          ASSERT_NEAR(f.distance, e.distance, kTol)
              << "rotation " << rot << " offset " << p.transpose();
        }
      }
    }
  }
  std::cout << n << " symmetric configurations, fast-tier fallbacks " << fallbacks << "\n";
  EXPECT_LE(fallbacks, n / 100);
}

// Overlapping hulls: distance 0 in both tiers, the fast tier's signed
// distance is minus the penetration depth.
TEST(DistanceOverlap, ZeroDistanceNegativeSignedDistance) {
  const ConvexPiece cube = Box(Vector3d(0.5, 0.5, 0.5));
  const Isometry3d X_WA = Isometry3d::Identity();
  const Isometry3d X_WB = Pose(Eigen::Matrix3d::Identity(), Vector3d(0.9, 0.1, 0.05));
  const PairResult f = FastPieceDistance(cube, X_WA, cube, X_WB);
  const PairResult e = ExactPieceDistance(cube, X_WA, cube, X_WB);
  EXPECT_EQ(e.distance, 0.0);
  EXPECT_EQ(e.exact_sq_numerator, "0");
  EXPECT_EQ(e.e_BA_W, Vector3d::Zero());
  EXPECT_LE((e.p_WA - e.p_WB).norm(), kTol);  // a common point
  EXPECT_EQ(f.distance, 0.0);
  EXPECT_FALSE(f.from_exact_fallback);
  EXPECT_NEAR(f.signed_distance, -0.1, 1e-6);  // penetration depth 0.1 along x
  EXPECT_EQ(f.e_BA_W, Vector3d::Zero());

  // Random overlapping pairs: both tiers report 0 and the fast tier a
  // negative signed distance.
  const std::uint64_t seed = 99;
  std::mt19937_64 rng(seed);
  int n = 0;
  for (int trial = 0; n < 100; ++trial) {
    const RandomPair p = MakeRandomPair(rng);
    const PairResult ex = ExactPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    if (ex.distance != 0) continue;
    ++n;
    const std::string ctx = "seed " + std::to_string(seed) + " trial " + std::to_string(trial);
    const PairResult fa = FastPieceDistance(p.a, p.X_WA, p.b, p.X_WB);
    EXPECT_EQ(fa.distance, 0.0) << ctx;
    if (!fa.from_exact_fallback) {
      EXPECT_LT(fa.signed_distance, 0.0) << ctx;
    }
  }
}

}  // namespace
}  // namespace apverify::geometry
