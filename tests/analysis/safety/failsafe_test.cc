// The modules fail safe: a NaN or an infinity in any input they read makes
// AP, AP+ and ap+switch command gravity compensation alone (zero where g
// itself is not finite), never the nominal command, and flag the fault.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/safety/safety_module.h"
#include "tests/analysis/safety/hand_system.h"

namespace apverify::analysis {
namespace {

using namespace apverify::analysis::testing;  // NOLINT: the hand systems

struct Corruption {
  std::string what;
  std::function<void(System*, double)> apply;
};

std::vector<Corruption> Corruptions() {
  return {
      {"q", [](System* s, double x) { s->q[1] = x; }},
      {"qdot", [](System* s, double x) { s->qdot[0] = x; }},
      {"f_o", [](System* s, double x) { s->f_o[2] = x; }},
      {"M", [](System* s, double x) { s->M(0, 1) = x; }},
      {"d*", [](System* s, double x) { s->prox.closest.distance = x; s->prox.within[0].distance = x; }},
      {"e_ij", [](System* s, double x) { s->prox.closest.e_ij.x() = x; s->prox.within[0].e_ij.x() = x; }},
      {"J_i", [](System* s, double x) { s->prox.closest.J_i(1, 1) = x; s->prox.within[0].J_i(1, 1) = x; }},
      {"J_j", [](System* s, double x) { s->prox.closest.J_j(2, 2) = x; s->prox.within[0].J_j(2, 2) = x; }},
  };
}

std::unique_ptr<SafetyModule> Make(Method m) {
  SafetyParams p;
  p.ap_plus = HandApPlus();
  p.ap = HandAp();
  return MakeSafetyModule(m, p, 3);
}

// Every input, NaN, +inf and -inf, every energy and distance law: f = g = (1, 2, 0).
TEST(FailSafe, NonFiniteInputGivesGravityCompensationOnly) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (Method m : {Method::kAp, Method::kApPlus, Method::kApPlusSwitch}) {
    for (const Corruption& c : Corruptions()) {
      for (double x : {nan, inf, -inf}) {
        if (c.what == "d*" && x == inf) continue;  // +inf: no pair within reach, a valid d*
        System s = HandSystem(0.375, kQdotA, Vec({50, -70, 90}));
        c.apply(&s, x);
        VectorXd f;
        SafetyDiagnostics diag;
        Make(m)->Compute(s.Input(), &f, &diag);
        const std::string where = std::string(ToString(m)) + " " + c.what + " = " + std::to_string(x);
        EXPECT_EQ(f, Vec({1, 2, 0})) << where;
        EXPECT_TRUE(diag.fault) << where;
        EXPECT_EQ(diag.zone, Zone::kFault) << where;
        Make(m)->Compute(s.Input(), &f, nullptr);  // no diagnostics asked: the same command
        EXPECT_EQ(f, Vec({1, 2, 0})) << where;
      }
    }
  }
}

// Finite inputs whose kinetic energy overflows (qdot 1e200: T = inf) make
// AP+ and ap+switch fail safe too, since E_A is what they regulate.
TEST(FailSafe, OverflowingEnergyGivesGravityCompensationOnly) {
  for (Method m : {Method::kApPlus, Method::kApPlusSwitch}) {
    System s = HandSystem(0.375, kQdotA, Vec({50, -70, 90}));
    s.qdot[0] = 1e200;
    VectorXd f;
    SafetyDiagnostics diag;
    Make(m)->Compute(s.Input(), &f, &diag);
    EXPECT_EQ(f, Vec({1, 2, 0})) << ToString(m);
    EXPECT_TRUE(diag.fault) << ToString(m);
  }
}

// A non-finite g itself: the safe command is zero, still never f_o.
TEST(FailSafe, NonFiniteGravityGivesZero) {
  for (Method m : {Method::kAp, Method::kApPlus, Method::kApPlusSwitch}) {
    System s = HandSystem(0.375, kQdotA);
    s.g[1] = std::numeric_limits<double>::quiet_NaN();
    VectorXd f;
    SafetyDiagnostics diag;
    Make(m)->Compute(s.Input(), &f, &diag);
    EXPECT_EQ(f, VectorXd::Zero(3)) << ToString(m);
    EXPECT_TRUE(diag.fault) << ToString(m);
  }
}

// AP reads every pair within d0: a NaN in a second pair is a fault too.
TEST(FailSafe, ApChecksEveryPairWithinRange) {
  System s = HandSystem(0.375, kQdotA);
  model::PairProximity other = HandPair(0.6);
  other.distance = std::numeric_limits<double>::quiet_NaN();
  s.prox.within.push_back(other);
  s.prox.num_within = 2;
  VectorXd f;
  SafetyDiagnostics diag;
  Make(Method::kAp)->Compute(s.Input(), &f, &diag);
  EXPECT_TRUE(diag.fault);
  EXPECT_EQ(f, Vec({1, 2, 0}));
}

// Finite inputs are untouched by the check: no fault, and the hand case's f.
TEST(FailSafe, FiniteInputIsNoFault) {
  const System s = HandSystem(0.8, kQdotA, Vec({3.5, -7.25, 11}));
  VectorXd f;
  SafetyDiagnostics diag;
  Make(Method::kApPlus)->Compute(s.Input(), &f, &diag);
  EXPECT_FALSE(diag.fault);
  EXPECT_EQ(f, s.f_o);  // the nominal zone passes f_o bit for bit
}

}  // namespace
}  // namespace apverify::analysis
