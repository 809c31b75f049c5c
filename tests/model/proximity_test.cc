// RobotModel::CalcProximity on the M545: the two distance tiers against each
// other, the gradient of d* against finite differences, the pairs within the
// cutoff, the closest points' Jacobians and the closest points themselves.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/collision_world.h"
#include "model/proximity.h"
#include "model/robot_model.h"

namespace apverify::model {
namespace {

using geometry::Backend;
using geometry::CollisionWorld;
using geometry::PairResult;

constexpr double kCutoff = 0.8;  // d0 of the safety modules [m]

class ProximityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new RobotModel(LoadRobotDescription(BuiltinRobotPath()));
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }

  static const CollisionWorld& world() { return model_->collision_world(); }
  static int num_pairs() { return static_cast<int>(model_->collision_pairs().size()); }
  static const std::string& name(int body) { return model_->description().bodies[body].name; }

  static Eigen::VectorXd RandomQ(std::mt19937_64& rng) {
    Eigen::VectorXd q(model_->num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      std::uniform_real_distribution<double> u(model_->dofs()[i].lower, model_->dofs()[i].upper);
      q[i] = u(rng);
    }
    return q;
  }

  // Sets q (qdot = 0) and returns the body poses.
  static std::vector<Eigen::Isometry3d> SetQ(const Eigen::VectorXd& q, ModelData* data) {
    model_->SetState(q, Eigen::VectorXd::Zero(q.size()), data);
    std::vector<Eigen::Isometry3d> X(model_->num_bodies());
    for (int b = 0; b < model_->num_bodies(); ++b) X[b] = model_->body_pose(*data, b);
    return X;
  }

  // Index into collision_pairs() of the pair (body_i, body_j), or -1.
  static int PairIndex(int body_i, int body_j) {
    const auto& pairs = model_->collision_pairs();
    for (int p = 0; p < num_pairs(); ++p) {
      if (pairs[p] == std::make_pair(body_i, body_j) ||
          pairs[p] == std::make_pair(body_j, body_i)) {
        return p;
      }
    }
    return -1;
  }

  static std::string Describe(std::uint64_t seed, int k, const Eigen::VectorXd& q) {
    std::ostringstream s;
    s << "seed " << seed << " configuration " << k << " q = [" << q.transpose() << "]";
    return s.str();
  }

  static RobotModel* model_;
};
RobotModel* ProximityTest::model_ = nullptr;

// The fast and exact tiers agree on d* within 1e-9 m and on its pair (either
// pair of a tie within 1e-9 m) at 1000 random configurations within the limits.
TEST_F(ProximityTest, FastAndExactTiersAgreeOnDStarAndItsPair) {
  const std::uint64_t seed = 11;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Proximity fast = model_->MakeProximity(), exact = model_->MakeProximity();
  int ties = 0, contacts = 0;
  double max_diff = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    const auto X = SetQ(q, data.get());
    model_->CalcProximity(data.get(), kCutoff, Backend::kFast, &fast);
    model_->CalcProximity(data.get(), kCutoff, Backend::kExact, &exact);
    const double d_fast = fast.closest.distance, d_exact = exact.closest.distance;
    max_diff = std::max(max_diff, std::abs(d_fast - d_exact));
    contacts += d_exact == 0;
    ASSERT_NEAR(d_fast, d_exact, 1e-9) << Describe(seed, k, q);
    const int p_fast = PairIndex(fast.closest.body_i, fast.closest.body_j);
    const int p_exact = PairIndex(exact.closest.body_i, exact.closest.body_j);
    ASSERT_GE(p_fast, 0) << Describe(seed, k, q);
    ASSERT_GE(p_exact, 0) << Describe(seed, k, q);
    if (p_fast != p_exact) {
      // A tie: the fast tier's pair must realise d* within 1e-9 m exactly too.
      const double d_other = world().QueryPair(p_fast, X, Backend::kExact).distance;
      EXPECT_NEAR(d_other, d_exact, 1e-9)
          << Describe(seed, k, q) << ": the fast tier picks " << name(fast.closest.body_i)
          << "-" << name(fast.closest.body_j) << ", the exact tier "
          << name(exact.closest.body_i) << "-" << name(exact.closest.body_j);
      ++ties;
    }
    // The pairs within the cutoff agree too, but for distances at the cutoff.
    const auto contained = [&](const Proximity& a, const Proximity& b) {
      for (int e = 0; e < a.num_within; ++e) {
        const PairProximity& pa = a.within[e];
        const auto end = b.within.begin() + b.num_within;
        const auto match = std::find_if(b.within.begin(), end, [&](const PairProximity& pb) {
          return pb.body_i == pa.body_i && pb.body_j == pa.body_j;
        });
        if (match == end) {
          EXPECT_GT(pa.distance, kCutoff - 1e-9)
              << Describe(seed, k, q) << " pair " << name(pa.body_i) << "-" << name(pa.body_j);
        } else {
          EXPECT_NEAR(match->distance, pa.distance, 1e-9) << Describe(seed, k, q);
        }
      }
    };
    contained(exact, fast);
    contained(fast, exact);
  }
  std::cout << "1000 configurations: max |d*_fast - d*_exact| = " << max_diff << " m, " << ties
            << " ties between pairs, " << contacts << " with d* = 0\n";
}

// The gradient of d*, (J_i - J_j)^T e_ij, matches central finite differences
// of d*(q) (h = 1e-6) at >= 200 configurations with a unique, separated pair.
TEST_F(ProximityTest, DStarGradientMatchesFiniteDifferences) {
  const std::uint64_t seed = 12;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Proximity prox = model_->MakeProximity();
  const int n = model_->num_dofs();
  const double h = 1e-6;
  const double margin = 1e-3;  // second-closest pair at least this much farther [m]
  int checked = 0, in_contact = 0, near_tie = 0, kinks = 0;
  double max_error = 0;
  for (int k = 0; k < 3000 && checked < 300; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    const auto X = SetQ(q, data.get());
    model_->CalcProximity(data.get(), kCutoff, Backend::kFast, &prox);
    const PairProximity& c = prox.closest;
    if (c.distance < 1e-6) {
      ++in_contact;
      continue;
    }
    const int pair = PairIndex(c.body_i, c.body_j);
    ASSERT_GE(pair, 0);
    double second = std::numeric_limits<double>::infinity();
    for (int p = 0; p < num_pairs(); ++p) {
      if (p != pair) second = std::min(second, world().QueryPair(p, X, Backend::kFast).distance);
    }
    // |grad| h <= 1e-5 m here, so no pair farther than the margin can take over.
    if (second - c.distance < margin) {
      ++near_tie;
      continue;
    }
    const Eigen::VectorXd grad = (c.J_i - c.J_j).transpose() * c.e_ij;
    // The pair's distance by the exact tier: rounding only in the poses.
    const double d0 = world().QueryPair(pair, X, Backend::kExact).distance;
    ASSERT_NEAR(d0, c.distance, 1e-9) << Describe(seed, k, q);
    Eigen::VectorXd central(n);
    bool kink = false;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const double dp = world().QueryPair(pair, SetQ(qp, data.get()), Backend::kExact).distance;
      const double dm = world().QueryPair(pair, SetQ(qm, data.get()), Backend::kExact).distance;
      // One-sided slopes that differ by more than h d'' can: the closest
      // features are not unique (parallel faces) and d* has a kink here.
      if (std::abs((dp - d0) / h - (d0 - dm) / h) > 1e-3) kink = true;
      central[i] = (dp - dm) / (2 * h);
    }
    if (kink) {
      ++kinks;
      continue;
    }
    ++checked;
    for (int i = 0; i < n; ++i) {
      const double error = std::abs(grad[i] - central[i]);
      max_error = std::max(max_error, error / std::max(1.0, std::abs(central[i])));
      EXPECT_LE(error, 1e-6 * std::max(1.0, std::abs(central[i])))
          << Describe(seed, k, q) << " dof " << model_->dofs()[i].name << " pair "
          << name(c.body_i) << "-" << name(c.body_j) << " d* = " << c.distance
          << "\ngradient    " << grad.transpose() << "\ncentral FD  " << central.transpose();
    }
  }
  std::cout << checked << " configurations checked (max error " << max_error << "); skipped "
            << in_contact << " with d* < 1e-6, " << near_tie << " with a second pair within "
            << margin << " m, " << kinks << " at kinks\n";
  EXPECT_GE(checked, 200) << "seed " << seed;
}

// `within` holds exactly the pairs whose distance (QueryPair over every pair)
// is <= the cutoff, d* is their minimum, and every Jacobian equals
// CalcPointJacobian at its closest point.
TEST_F(ProximityTest, WithinHoldsThePairsInsideTheCutoffWithTheirJacobians) {
  const std::uint64_t seed = 13;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Proximity prox = model_->MakeProximity();
  Eigen::Matrix3Xd J;
  const auto jacobian_error = [&](int body, const Eigen::Vector3d& p_W,
                                  const Eigen::Matrix3Xd& J_out) {
    model_->CalcPointJacobian(*data, body, p_W, &J);
    if (J_out.cols() != J.cols()) return std::numeric_limits<double>::infinity();
    return (J_out - J).cwiseAbs().maxCoeff();
  };
  int total_within = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    const auto X = SetQ(q, data.get());
    // Alternate the cutoff, so that `within` shrinks and grows between calls.
    const double cutoff = (k % 3 == 2) ? 0.2 : kCutoff;
    model_->CalcProximity(data.get(), cutoff, Backend::kFast, &prox);
    ASSERT_LE(prox.num_within, static_cast<int>(prox.within.size())) << Describe(seed, k, q);
    std::vector<int> listed(num_pairs(), -1);
    for (int w = 0; w < prox.num_within; ++w) {
      const PairProximity& pw = prox.within[w];
      const int p = PairIndex(pw.body_i, pw.body_j);
      ASSERT_GE(p, 0) << Describe(seed, k, q);
      EXPECT_EQ(listed[p], -1) << Describe(seed, k, q) << " lists a pair twice";
      listed[p] = w;
      EXPECT_EQ(jacobian_error(pw.body_i, pw.p_Wi, pw.J_i), 0) << Describe(seed, k, q);
      EXPECT_EQ(jacobian_error(pw.body_j, pw.p_Wj, pw.J_j), 0) << Describe(seed, k, q);
    }
    total_within += prox.num_within;
    double d_min = std::numeric_limits<double>::infinity();
    for (int p = 0; p < num_pairs(); ++p) {
      const PairResult r = world().QueryPair(p, X, Backend::kFast);
      d_min = std::min(d_min, r.distance);
      if (std::abs(r.distance - cutoff) < 1e-12) continue;  // either way at the boundary
      EXPECT_EQ(listed[p] >= 0, r.distance <= cutoff)
          << Describe(seed, k, q) << " pair " << name(r.body_a) << "-" << name(r.body_b)
          << " at " << r.distance << " m, cutoff " << cutoff << " m";
      if (listed[p] >= 0) {
        EXPECT_NEAR(prox.within[listed[p]].distance, r.distance, 1e-12) << Describe(seed, k, q);
      }
    }
    EXPECT_NEAR(prox.closest.distance, d_min, 1e-12) << Describe(seed, k, q);
    EXPECT_EQ(jacobian_error(prox.closest.body_i, prox.closest.p_Wi, prox.closest.J_i), 0)
        << Describe(seed, k, q);
    EXPECT_EQ(jacobian_error(prox.closest.body_j, prox.closest.p_Wj, prox.closest.J_j), 0)
        << Describe(seed, k, q);
  }
  std::cout << total_within << " pairs within the cutoff over 300 configurations\n";
  EXPECT_GT(total_within, 0) << "seed " << seed;
}

// The closest points' Jacobians are the velocities of the points held fixed on
// their bodies: they match central finite differences of X_WB(q) p_B.
TEST_F(ProximityTest, ClosestPointJacobiansMatchFiniteDifferences) {
  const std::uint64_t seed = 14;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Proximity prox = model_->MakeProximity();
  const int n = model_->num_dofs();
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    const auto X = SetQ(q, data.get());
    model_->CalcProximity(data.get(), kCutoff, Backend::kFast, &prox);
    const PairProximity c = prox.closest;  // a copy: the data moves below
    const Eigen::Vector3d p_Bi = X[c.body_i].inverse() * c.p_Wi;
    const Eigen::Vector3d p_Bj = X[c.body_j].inverse() * c.p_Wj;
    Eigen::Matrix3Xd Ji_fd(3, n), Jj_fd(3, n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const auto Xp = SetQ(qp, data.get());
      const auto Xm = SetQ(qm, data.get());
      Ji_fd.col(i) = (Xp[c.body_i] * p_Bi - Xm[c.body_i] * p_Bi) / (2 * h);
      Jj_fd.col(i) = (Xp[c.body_j] * p_Bj - Xm[c.body_j] * p_Bj) / (2 * h);
    }
    EXPECT_LE((c.J_i - Ji_fd).norm(), 1e-6 * std::max(1.0, Ji_fd.norm()))
        << Describe(seed, k, q) << " body " << name(c.body_i) << "\nJ_i\n" << c.J_i
        << "\nFD\n" << Ji_fd;
    EXPECT_LE((c.J_j - Jj_fd).norm(), 1e-6 * std::max(1.0, Jj_fd.norm()))
        << Describe(seed, k, q) << " body " << name(c.body_j) << "\nJ_j\n" << c.J_j
        << "\nFD\n" << Jj_fd;
  }
}

// How far a world point lies outside a body's collision geometry: the least,
// over its pieces, of the largest signed distance to a face plane [m] (<= 0
// inside or on a piece).
double OutsideBody(const geometry::CollisionBody& body, const Eigen::Isometry3d& X_WB,
                   const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_B = X_WB.inverse() * p_W;
  double best = std::numeric_limits<double>::infinity();
  for (const geometry::ConvexPiece& piece : body.pieces) {
    double outside = -std::numeric_limits<double>::infinity();
    const auto& v = piece.vertices();
    for (const Eigen::Vector3i& t : piece.triangles()) {
      const Eigen::Vector3d normal = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).normalized();
      outside = std::max(outside, normal.dot(p_B - v[t[0]]));
    }
    best = std::min(best, outside);
  }
  return best;
}

// Closest points realise the distance: each lies on its body, and when d > 0
// |p_Wi - p_Wj| = d and e_ij is the unit vector from p_Wj to p_Wi (zero when
// d = 0), for d* and every pair within the cutoff, in both tiers.
TEST_F(ProximityTest, ClosestPointsRealiseTheDistance) {
  const std::uint64_t seed = 15;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Proximity prox = model_->MakeProximity();
  const auto check = [&](const PairProximity& p, const std::vector<Eigen::Isometry3d>& X,
                         const std::string& what) {
    // Where the hulls touch or overlap (d = 0) the points are witnesses on
    // each body's surface (the fast tier's EPA puts them a penetration depth
    // apart), and e_ij is zero.
    EXPECT_LE(OutsideBody(world().body(p.body_i), X[p.body_i], p.p_Wi), 1e-9) << what;
    EXPECT_LE(OutsideBody(world().body(p.body_j), X[p.body_j], p.p_Wj), 1e-9) << what;
    if (p.distance == 0) {
      EXPECT_EQ(p.e_ij.norm(), 0.0) << what;
      return;
    }
    EXPECT_NEAR((p.p_Wi - p.p_Wj).norm(), p.distance, 1e-9) << what;
    EXPECT_NEAR(p.e_ij.norm(), 1.0, 1e-12) << what;
    if (p.distance > 1e-4) {
      EXPECT_LE((p.e_ij - (p.p_Wi - p.p_Wj) / p.distance).norm(), 1e-6) << what;
    }
  };
  for (int k = 0; k < 400; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    const auto X = SetQ(q, data.get());
    const Backend backend = k % 4 == 3 ? Backend::kExact : Backend::kFast;
    const std::string tier = backend == Backend::kExact ? " exact tier" : " fast tier";
    model_->CalcProximity(data.get(), kCutoff, backend, &prox);
    check(prox.closest, X, Describe(seed, k, q) + tier + " d*");
    for (int w = 0; w < prox.num_within; ++w) {
      check(prox.within[w], X,
            Describe(seed, k, q) + tier + " pair " + name(prox.within[w].body_i) + "-" +
                name(prox.within[w].body_j));
    }
  }
}

}  // namespace
}  // namespace apverify::model

namespace apverify::model {
namespace {

// Asking for the closest pair only (cutoff -inf: no pair within it) gives
// the very d*, pair and witness points of a query that computes every pair
// (cutoff +inf), bit for bit, with fewer narrow phases: the d* refinement of
// the falsifier relies on it (analysis/falsification/robustness.cc).
// The bounds a QueryResult carries from one query to the next (skipping a
// pair whose carried bound shows it can be neither within the cutoff nor the
// closest) change no result: along random walks in joint space (steps of a
// control tick at up to 3 rad/s, and jumps), a query that carries them gives
// bit for bit what a fresh QueryResult gives, for the closest pair alone
// (AP+), with the cutoff d0 (AP), and with exact-tier queries in between;
// and on the small steps it hands fewer piece pairs to the narrow phase.
TEST_F(ProximityTest, CarriedBoundsChangeNoResult) {
  std::mt19937_64 rng(11);
  auto data = model_->MakeData();
  std::uniform_real_distribution<double> u(-1, 1);
  long carried_calls = 0, fresh_calls = 0;
  for (const double cutoff : {-std::numeric_limits<double>::infinity(), kCutoff}) {
    geometry::QueryResult carried;
    Eigen::VectorXd q = RandomQ(rng);
    for (int k = 0; k < 4000; ++k) {
      if (k % 500 == 499) {
        q = RandomQ(rng);  // a jump
      } else {
        for (int i = 0; i < q.size(); ++i) q[i] += 3e-3 * u(rng);
      }
      const std::vector<Eigen::Isometry3d> X = SetQ(q, data.get());
      if (k % 97 == 0) {  // an exact query on the same result drops the carried bounds
        world().Query(X, cutoff, Backend::kExact, &carried);
      }
      world().Query(X, cutoff, Backend::kFast, &carried);
      geometry::QueryResult fresh;
      world().Query(X, cutoff, Backend::kFast, &fresh);
      const std::string ctx = Describe(11, k, q);
      ASSERT_EQ(carried.closest.pair, fresh.closest.pair) << ctx;
      ASSERT_EQ(carried.closest.piece_a, fresh.closest.piece_a) << ctx;
      ASSERT_EQ(carried.closest.piece_b, fresh.closest.piece_b) << ctx;
      ASSERT_EQ(carried.closest.distance, fresh.closest.distance) << ctx;
      ASSERT_EQ(carried.closest.signed_distance, fresh.closest.signed_distance) << ctx;
      ASSERT_EQ(carried.closest.p_WA, fresh.closest.p_WA) << ctx;
      ASSERT_EQ(carried.closest.p_WB, fresh.closest.p_WB) << ctx;
      ASSERT_EQ(carried.within.size(), fresh.within.size()) << ctx;
      for (std::size_t i = 0; i < fresh.within.size(); ++i) {
        ASSERT_EQ(carried.within[i].pair, fresh.within[i].pair) << ctx;
        ASSERT_EQ(carried.within[i].distance, fresh.within[i].distance) << ctx;
      }
      carried_calls += carried.narrow_phase_calls;
      fresh_calls += fresh.narrow_phase_calls;
    }
  }
  std::cout << "narrow-phase calls with carried bounds " << carried_calls << ", without "
            << fresh_calls << "\n";
  EXPECT_LT(carried_calls, fresh_calls);
}

// The fast tier's warm start (from the last simplex) keeps the distances:
// along random walks (tick steps and jumps) a warm-started query gives d* and
// every pair's distance within 2e-10 m of a cold query's (both are within
// GJK's largest accepted duality gap, 1e-10 m, of the truth), the same
// closest pair unless two pairs are that close, and closest points that
// realise the distance (overlapping hulls, d = 0, have none).
TEST_F(ProximityTest, WarmStartKeepsTheDistances) {
  std::mt19937_64 rng(12);
  auto data = model_->MakeData();
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  int compared = 0;
  long warm_answers = 0, warm_calls = 0, warm_supports = 0, cold_calls = 0, cold_supports = 0;
  for (const double cutoff : {-std::numeric_limits<double>::infinity(), kCutoff}) {
    geometry::QueryResult warm;
    warm.warm_start = true;
    Eigen::VectorXd q = RandomQ(rng);
    for (int k = 0; k < 3000; ++k) {
      if (k % 500 == 499) {
        q = RandomQ(rng);
      } else {
        for (int i = 0; i < q.size(); ++i) q[i] += 3e-3 * u(rng);
      }
      const std::vector<Eigen::Isometry3d> X = SetQ(q, data.get());
      world().Query(X, cutoff, Backend::kFast, &warm);
      geometry::QueryResult cold;  // warm_start off: the default
      world().Query(X, std::numeric_limits<double>::infinity(), Backend::kFast, &cold);
      warm_answers += warm.warm_answers;
      warm_calls += warm.narrow_phase_calls;
      warm_supports += warm.support_calls;
      cold_calls += cold.narrow_phase_calls;
      cold_supports += cold.support_calls;
      const std::string ctx = Describe(12, k, q);
      const double d = warm.closest.distance;
      worst = std::max(worst, std::abs(d - cold.closest.distance));
      ASSERT_NEAR(d, cold.closest.distance, 2e-10) << ctx;
      if (d > 0) {
        ASSERT_NEAR((warm.closest.p_WA - warm.closest.p_WB).norm(), d, 2e-10) << ctx;
      }
      // Every pair's distance, from the cold query's full list.
      double second = std::numeric_limits<double>::infinity();
      for (const geometry::PairResult& r : cold.within)
        if (r.pair != cold.closest.pair) second = std::min(second, r.distance);
      if (second - cold.closest.distance > 4e-10) {
        ASSERT_EQ(warm.closest.pair, cold.closest.pair) << ctx;
      }
      for (const geometry::PairResult& r : warm.within) {
        ASSERT_LT(r.pair, static_cast<int>(cold.within.size())) << ctx;
        ASSERT_EQ(cold.within[r.pair].pair, r.pair) << ctx;
        ASSERT_NEAR(r.distance, cold.within[r.pair].distance, 2e-10) << ctx;
        ++compared;
      }
    }
  }
  std::cout << "largest |d*_warm - d*_cold| " << worst << " m over 6000 queries, " << compared
            << " pair distances compared; " << warm_answers << " of " << warm_calls
            << " narrow-phase calls answered by the warm start; supports per call "
            << double(warm_supports) / warm_calls << " warm, " << double(cold_supports) / cold_calls
            << " cold\n";
  // The warm path ran: most calls on the small steps are answered by it, and
  // from the last simplex they need under half the cold calls' supports.
  EXPECT_GT(warm_answers, warm_calls / 2);
  EXPECT_LT(double(warm_supports) / warm_calls, 0.5 * double(cold_supports) / cold_calls);
}

TEST(ClosestOnly, SameClosestPairAsEveryPair) {
  const RobotModel model(LoadRobotDescription(BuiltinRobotPath()));
  std::mt19937_64 rng(3);
  auto data = model.MakeData();
  Proximity all = model.MakeProximity(), closest = model.MakeProximity();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_dofs());
  for (int s = 0; s < 3000; ++s) {
    Eigen::VectorXd q(model.num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      const Dof& d = model.dofs()[i];
      q[i] = std::uniform_real_distribution<double>(d.lower, d.upper)(rng);
    }
    model.SetState(q, zero, data.get());
    model.CalcProximity(data.get(), std::numeric_limits<double>::infinity(),
                        geometry::Backend::kFast, &all);
    model.CalcProximity(data.get(), -std::numeric_limits<double>::infinity(),
                        geometry::Backend::kFast, &closest);
    ASSERT_EQ(closest.num_within, 0);
    ASSERT_EQ(all.closest.body_i, closest.closest.body_i) << "sample " << s;
    ASSERT_EQ(all.closest.body_j, closest.closest.body_j) << "sample " << s;
    ASSERT_EQ(all.closest.distance, closest.closest.distance) << "sample " << s;
    ASSERT_EQ(all.closest.p_Wi, closest.closest.p_Wi) << "sample " << s;
    ASSERT_EQ(all.closest.p_Wj, closest.closest.p_Wj) << "sample " << s;
  }
}

}  // namespace
}  // namespace apverify::model
