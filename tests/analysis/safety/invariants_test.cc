// The safety laws' invariants over seeded random states of 2 to 6 dofs, and
// the allocation-free Compute().
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/safety/safety_laws.h"
#include "analysis/safety/safety_module.h"
#include "analysis/safety/safety_params.h"
#include "tests/analysis/safety/hand_system.h"
#include "tests/support/counting_allocator.h"

namespace apverify::analysis {
namespace {

using namespace apverify::analysis::testing;  // NOLINT: the hand systems
using ::testing::ElementsAre;
using ::testing::HasSubstr;

using apverify::testing::CountAllocations;

// ===========================================================================
// Randomized invariants (seeded).
// ===========================================================================

class SeededTest : public ::testing::TestWithParam<unsigned> {};

// Sec. 3.4: with E_A > E_A_max, dE_A/dt = qdot^T (f - g - f_A) <= 0 (eq. 3), f_o^L = 0, for f_o = 0 and random f_o.
TEST_P(SeededTest, ApPlusDissipatesAboveEnergyCeiling) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const ApPlusParams p;  // Table 1
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = p.d0 * (0.001 + 0.998 * u01(rng));
    System s = RandomSystem(&rng, n, d);
    if (trial % 2 == 0) s.f_o.setZero();
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    // E_A in (E_A_max, E_A_max + 5000]; for V_A > E_A_max any T > 0 works.
    const double E_target = std::max(p.E_A_max, V_A) + 5000.0 * (1e-6 + u01(rng));
    SetKineticEnergy(&s, E_target - V_A);
    auto module = MakeApPlus(p, n);
    VectorXd f;
    SafetyDiagnostics diag;
    module->Compute(s.Input(), &f, &diag);
    const std::string where = "seed=" + std::to_string(seed) +
                              " trial=" + std::to_string(trial) +
                              " d*=" + std::to_string(d);
    ASSERT_GT(diag.E_A, p.E_A_max) << where;
    EXPECT_EQ(diag.zone, Zone::kAvoidance) << where;
    EXPECT_EQ(diag.f_o_L_norm, 0.0) << where;
    // Independent f_A = -dV_A/dq^T = alpha (J_i - J_j)^T e_ij (eqs. 14-15).
    const VectorXd f_A =
        p.alpha * (s.prox.closest.J_i - s.prox.closest.J_j).transpose() *
        s.prox.closest.e_ij;
    const double E_A_dot = s.qdot.dot(f - s.g - f_A);
    const double scale = s.qdot.norm() * (f.norm() + s.g.norm() + f_A.norm());
    EXPECT_LE(E_A_dot, 1e-12 * scale) << where;
    EXPECT_NEAR(diag.E_A_dot, E_A_dot, 1e-10 * scale) << where;
    // With f_o^L = 0: f = g + omega_A f_A + f_D (eq. 22 with lambda_A = lambda_D
    // = 1), f_D = -kappa (J_i^T J_i + J_j^T J_j) qdot (eq. 17) and omega_A =
    // clamp(1 - epsilon d*_dot) (eq. 16) computed here.
    const model::PairProximity& c = s.prox.closest;
    const VectorXd f_D =
        -p.kappa * (c.J_i.transpose() * c.J_i + c.J_j.transpose() * c.J_j) * s.qdot;
    const double d_star_dot = ((c.J_i - c.J_j).transpose() * c.e_ij).dot(s.qdot);
    const double omega = std::clamp(1 - p.epsilon * d_star_dot, 0.0, 1.0);
    ExpectVectorNear(f, s.g + omega * f_A + f_D, 1e-9 * (s.g.norm() + f_A.norm() + f_D.norm()));
  }
}

// eq. (13): the switching law also dissipates above E_A_max: dE_A/dt = qdot^T f_D <= 0.
TEST_P(SeededTest, ApPlusSwitchDissipatesAboveEnergyCeiling) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  SafetyParams params;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 5;
    const double d = params.ap_plus.d0 * (0.001 + 0.998 * u01(rng));
    System s = RandomSystem(&rng, n, d);
    const double V_A = ApPlusPotential(d, params.ap_plus.d0, params.ap_plus.alpha);
    SetKineticEnergy(&s, std::max(params.ap_plus.E_A_max, V_A) - V_A +
                             1000.0 * (1e-6 + u01(rng)));
    VectorXd f;
    SafetyDiagnostics diag;
    MakeSafetyModule(Method::kApPlusSwitch, params, n)->Compute(s.Input(), &f, &diag);
    ASSERT_EQ(diag.zone, Zone::kAvoidance) << "seed=" << seed << " trial=" << trial;
    // eq. (3) from the output: dE_A/dt = qdot . (f - g - f_A), f_A computed here.
    const model::PairProximity& c = s.prox.closest;
    const VectorXd f_A = params.ap_plus.alpha * (c.J_i - c.J_j).transpose() * c.e_ij;
    const double scale = s.qdot.norm() * (f.norm() + s.g.norm() + f_A.norm());
    EXPECT_LE(s.qdot.dot(f - s.g - f_A), 1e-12 * scale) << "seed=" << seed << " trial=" << trial;
  }
}

// The invariant detects the enable_limiting = false mutant: some state then has dE_A/dt > 0 above E_A_max.
TEST_P(SeededTest, LimitingMutantViolatesDissipation) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ApPlusParams p;
  p.enable_limiting = false;
  int violations = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const double d = p.d0 * (0.001 + 0.998 * u01(rng));
    System s = RandomSystem(&rng, 3, d);
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    SetKineticEnergy(&s, std::max(p.E_A_max, V_A) - V_A + 100.0);
    VectorXd f;
    MakeApPlus(p, 3)->Compute(s.Input(), &f, nullptr);
    // eq. (3) from the output f: dE_A/dt = qdot . (f - g - f_A).
    const model::PairProximity& c = s.prox.closest;
    const VectorXd f_A = p.alpha * (c.J_i - c.J_j).transpose() * c.e_ij;
    if (s.qdot.dot(f - s.g - f_A) > 0.0) ++violations;
  }
  EXPECT_GT(violations, 0) << "seed=" << seed;
}

// eq. (18): whenever E_A >= E_A_trans, |f_o^L| <= lambda_E f_max (random states across the transitional zone).
TEST_P(SeededTest, NominalNormLimitHolds) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const ApPlusParams p;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = p.d0 * u01(rng);
    System s = RandomSystem(&rng, n, d);
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    const double E_target =
        std::max(V_A, p.E_A_trans + (p.E_A_max - p.E_A_trans + 200) * u01(rng)) + 1e-3;
    SetKineticEnergy(&s, E_target - V_A);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, n)->Compute(s.Input(), &f, &diag);
    ASSERT_GE(diag.E_A, p.E_A_trans);
    EXPECT_LE(diag.f_o_L_norm, diag.lambda_E * p.f_max * (1 + 1e-12) + 1e-9)
        << "seed=" << seed << " trial=" << trial;
  }
}

// eqs. (24)-(27): stage 1 only changes qddot along grad d*, and then the approach acceleration is <= lambda_d a_max.
TEST_P(SeededTest, AccelerationLimitHolds) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ApPlusParams p;  // Table 1 limits, weak potential so that E_A < E_A_trans:
  p.alpha = 100.0;  // V_A <= 80 J, lambda_A = lambda_D = 0, f - g = f'_o.
  int limited = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = p.d_start * u01(rng);
    System s = RandomSystem(&rng, n, d);
    SetKineticEnergy(&s, 100.0 * u01(rng) + 1e-6);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, n)->Compute(s.Input(), &f, &diag);
    const std::string where = "seed=" + std::to_string(seed) + " trial=" + std::to_string(trial);
    ASSERT_EQ(diag.zone, Zone::kLimitedAcceleration) << where;
    const VectorXd grad =
        (s.prox.closest.J_i - s.prox.closest.J_j).transpose() * s.prox.closest.e_ij;
    const Eigen::LLT<MatrixXd> llt(s.M);
    const VectorXd qddot_o = llt.solve(s.f_o - s.g);
    const VectorXd qddot_prime = llt.solve(f - s.g);
    const double bound = LambdaDist(d, p.d_start, p.d_end) * p.a_max;
    const double a_c_prime = -grad.dot(qddot_prime);
    const double scale = grad.norm() * qddot_o.norm() + 1.0;
    EXPECT_LE(a_c_prime, bound + 1e-9 * scale) << where;
    // qddot'_o - qddot_o = mu grad (eq. 25) with the smallest mu >= 0 that
    // meets eq. (26): mu = max(0, a_c - bound) / |grad|^2, a_c = -grad .
    // qddot_o, both computed here.
    const VectorXd delta = qddot_prime - qddot_o;
    const double mu = std::max(0.0, -grad.dot(qddot_o) - bound) / grad.squaredNorm();
    ExpectVectorNear(delta, mu * grad, 1e-9 * scale);
    if (mu > 0.0) {
      ++limited;
      EXPECT_NEAR(a_c_prime, bound, 1e-9 * scale) << where;  // smallest mu
    }
  }
  EXPECT_GT(limited, 0) << "seed=" << seed;
}

// Far (d* > d_start) and slow (E_A < E_A_trans): AP+ returns f == f_o exactly, for random states.
TEST_P(SeededTest, NominalPassesWhenFarAndSlow) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const ApPlusParams p;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = 0.33 + 1.0 * u01(rng);  // V_A < 4700 J
    System s = RandomSystem(&rng, n, d);
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    SetKineticEnergy(&s, (p.E_A_trans - V_A) * 0.999 * u01(rng) + 1e-9);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, n)->Compute(s.Input(), &f, &diag);
    ASSERT_EQ(diag.zone, Zone::kNominal) << "seed=" << seed << " trial=" << trial;
    EXPECT_EQ(f, s.f_o) << "seed=" << seed << " trial=" << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, SeededTest,
                         ::testing::Values(1u, 2u, 3u, 42u, 20240601u));

// Why the invariant subtracts f_A: qdot^T (f - g) = dT/dt can be > 0 while dE_A/dt < 0.
TEST(ApPlus, PowerCounterexampleNeedsPotentialTerm) {
  // Hand params with kappa = 0.1; d* = 0.2: V_A = 8, T = 0.78125, E_A = 8.78125 > 8.
  // omega_A = 0.5 (d*_dot = 0.05), f_D = -0.1 (0.5, -0.5, 0.5) = (-0.05, 0.05, -0.05).
  // f - g = 0.5 (6, 8, 6) + f_D = (2.95, 4.05, 2.95);
  // qdot . (f - g) = 1.475 - 2.025 + 0.7375 = 0.1875 > 0 (kinetic energy rises),
  // qdot . f_A = 10 * 0.05 = 0.5, so dE_A/dt = 0.1875 - 0.5 = -0.3125 < 0.
  ApPlusParams p = HandApPlus();
  p.kappa = 0.1;
  const System s = HandSystem(0.2, kQdotA, Vec({0, 0, 0}));
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(p)->Compute(s.Input(), &f, &diag);
  EXPECT_NEAR(kQdotA.dot(f - s.g), 0.1875, kTol);
  EXPECT_NEAR(diag.E_A_dot, -0.3125, kTol);
}

// ===========================================================================
// Allocation-free Compute.
// ===========================================================================

// The counting allocator sees Eigen's heap allocations (it hooks malloc) and operator new.
TEST(Allocation, CounterSeesEigenAndNew) {
  long count = CountAllocations([] {
    VectorXd v(64);
    v.setZero();
    EXPECT_EQ(v.sum(), 0.0);
  });
  EXPECT_GE(count, 1);
  count = CountAllocations([] {
    auto* p = new std::vector<int>(10);
    apverify::testing::DoNotOptimize(p);
    apverify::testing::DoNotOptimize(p->data());
    delete p;
  });
  EXPECT_GE(count, 2);
}

// The counter also sees allocations made inside the library: a wrongly sized f is resized once.
TEST(Allocation, CounterSeesLibraryResize) {
  const System s = HandSystem(0.375, kQdotA);
  auto module = MakeApPlus(HandApPlus());
  VectorXd f;  // size 0
  EXPECT_GE(CountAllocations([&] { module->Compute(s.Input(), &f, nullptr); }), 1);
  EXPECT_EQ(CountAllocations([&] { module->Compute(s.Input(), &f, nullptr); }), 0);
}

// Compute allocates nothing on the heap: every method, every zone, N = 3 and 7, many calls.
TEST(Allocation, ComputeDoesNotAllocate) {
  std::mt19937_64 rng(7);
  for (int n : {3, 7}) {
    std::vector<System> states;
    const ApPlusParams p;
    for (double d : {0.05, 0.15, 0.3, 0.6, 1.5}) {
      for (double T : {1.0, 3000.0, 9000.0}) {
        System s = RandomSystem(&rng, n, d);
        SetKineticEnergy(&s, T);
        // AP sees several pairs.
        s.prox.within.push_back(RandomSystem(&rng, n, 0.4).prox.closest);
        s.prox.within.push_back(RandomSystem(&rng, n, 0.7).prox.closest);
        s.prox.num_within = 3;
        states.push_back(std::move(s));
      }
    }
    SafetyParams params;
    params.ap_plus.hold_omega_one = (n == 7);  // exercise a switch too
    for (Method m : {Method::kNone, Method::kAp, Method::kApPlus,
                     Method::kApPlusSwitch}) {
      auto module = MakeSafetyModule(m, params, n);
      VectorXd f(n);
      SafetyDiagnostics diag;
      std::vector<Zone> zones;
      zones.reserve(states.size() * 200);
      const long count = CountAllocations([&] {
        for (int rep = 0; rep < 200; ++rep) {
          for (const System& s : states) {
            module->Compute(s.Input(), &f, &diag);
            zones.push_back(diag.zone);
            module->Compute(s.Input(), &f, nullptr);
          }
        }
      });
      EXPECT_EQ(count, 0) << ToString(m) << " n=" << n;
      if (m == Method::kApPlus) {
        for (Zone z : {Zone::kNominal, Zone::kTransitional, Zone::kAvoidance}) {
          EXPECT_NE(std::find(zones.begin(), zones.end(), z), zones.end())
              << ToString(z) << " not exercised";
        }
      }
    }
  }
}

}  // namespace
}  // namespace apverify::analysis
