// The sampled-data peak's terms (bounds B1-B3 of docs/sampled_data.md) on a
// hand-computed case, their sum against the interval implementation of the
// bound (BoundSampledData), and the sensitivities' signs.
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/bounds/precondition_breakdown.h"

namespace apverify::analysis {
namespace {

// Maxima chosen for round numbers, at V_c_hat = alpha d0 = 10000 x 0.8 = 8000 J.
SampledDataMaxima Maxima(double free_power) {
  SampledDataMaxima m;
  m.computed = m.verified = true;
  m.energy = 8000;
  m.v_q = 2;                  // rad/s
  m.v_d = 3;                  // m/s
  m.jacobian_lipschitz = 0.5;
  m.a_d = 10;                 // m/s^2
  m.a_q = 4;                  // rad/s^2
  m.g_lipschitz = 100;        // N m/rad
  m.free_power = free_power;  // W
  return m;
}

double Term(const PreconditionBreakdown& b, const std::string& prefix) {
  for (const PreconditionTerm& t : b.terms)
    if (t.name.rfind(prefix, 0) == 0) return t.value;
  return NAN;
}

double Sum(const PreconditionBreakdown& b) {
  double s = 0;
  for (const PreconditionTerm& t : b.terms) s += t.value;
  return s;
}

// Table 1 at 100 Hz (h = 0.01 s), P = 1e5 W. By hand: drift = (a_d + L_J v_q
// h a_q) h = (10 + 0.04) 0.01 = 0.1004; B1 per period: h alpha / (4 epsilon)
// = 2.5, h alpha drift = 10.04, h alpha v_d = 300, L_g v_q^2 h^2 / 2 = 0.02,
// h kappa drift^2 / 4 = 0.063001; rise R = 312.623001 J. B3 = max(E_A,max,
// E_A,trans + f_max v_q h = 5800) + R = 7112.623001 J above B2 = (sqrt(4800)
// + k h / 2)^2 = 5859.788 J (k = (P + alpha v_d) / sqrt(8000)): the peak is
// B3 + R = 7425.246002 J, its excess over E_A,max 625.246002 J, all of it the
// B1 terms twice (the limited command stays below E_A,max).
TEST(PreconditionBreakdown, TransitionalBranchByHand) {
  const ApPlusParams p;  // Table 1
  const PreconditionBreakdown b = BreakDownPrecondition(Maxima(1e5), Method::kApPlus, p, 100);
  EXPECT_EQ(b.branch, "B3");
  EXPECT_NEAR(b.bound.peak, 7425.246002, 1e-6);
  EXPECT_NEAR(Sum(b), 625.246002, 1e-6);
  EXPECT_NEAR(Term(b, "B1: V_A's own change"), 600, 1e-9);
  EXPECT_NEAR(Term(b, "B1: the held potential force, omega_A"), 5, 1e-12);
  EXPECT_NEAR(Term(b, "B1: the held potential force, the Jacobians' drift"), 20.08, 1e-9);
  EXPECT_NEAR(Term(b, "B1: gravity held"), 0.04, 1e-12);
  EXPECT_NEAR(Term(b, "B1: the held damping"), 0.126002, 1e-9);
  EXPECT_TRUE(std::isnan(Term(b, "B3: the limited command"))) << "zero: not listed";
  EXPECT_EQ(b.dominant_quantity, "v_d");
  double shares = 0;
  for (const PreconditionTerm& t : b.terms) shares += t.share;
  EXPECT_NEAR(shares, 1, 1e-12);
}

// P = 3e5 W: B2 = (sqrt(4800) + k h / 2)^2 = 7696.481508 J now exceeds B3,
// the peak B2 + R = 8009.104509 J >= V_c_hat (fails at 100 Hz). Its terms:
// P's part sqrt(4800) k_P h + k_P k h^2 / 4 = 2633.165008 J, alpha v_d's
// 263.316501 J, the start E_A,trans - E_A,max = -2000 J, and R once.
TEST(PreconditionBreakdown, FreePowerBranchByHandAndTheSensitivities) {
  const ApPlusParams p;
  const PreconditionBreakdown b = BreakDownPrecondition(Maxima(3e5), Method::kApPlus, p, 100);
  EXPECT_EQ(b.branch, "B2");
  EXPECT_FALSE(b.bound.passes);
  EXPECT_NEAR(b.bound.peak, 8009.104509, 1e-5);
  EXPECT_NEAR(Term(b, "B2: the free power P"), 2633.165008, 1e-5);
  EXPECT_NEAR(Term(b, "B2: the potential's rate"), 263.316501, 1e-5);
  EXPECT_EQ(Term(b, "B2: the tick's start"), -2000);
  EXPECT_NEAR(Term(b, "B1: V_A's own change"), 300, 1e-9);
  EXPECT_EQ(b.dominant_quantity, "P");
  // The terms add up to the interval implementation's peak - E_A,max (its
  // outward rounding only above it).
  EXPECT_NEAR(Sum(b), b.bound.peak - p.E_A_max, 1e-9 * b.bound.peak);
  EXPECT_GE(b.bound.peak - p.E_A_max, Sum(b) - 1e-12 * b.bound.peak);
  // A larger E_A,trans starts B2 higher: the peak and the passing rate rise;
  // it leads the list. f_max does not enter B2.
  ASSERT_FALSE(b.sensitivities.empty());
  EXPECT_EQ(b.sensitivities.front().parameter, "E_A_trans");
  EXPECT_GT(b.sensitivities.front().peak_change, 0);
  EXPECT_GT(b.sensitivities.front().min_rate_change, 0);
  for (const PreconditionSensitivity& s : b.sensitivities)
    if (s.parameter == "f_max") {
      EXPECT_EQ(s.peak_change, 0);
    }
}

// The switching law (eq. 13) passes any command up to E_A,max: B2 from
// E_A,max, no negative offset, no B3.
TEST(PreconditionBreakdown, SwitchingLawStartsAtTheCeiling) {
  const ApPlusParams p;
  const PreconditionBreakdown b =
      BreakDownPrecondition(Maxima(1e5), Method::kApPlusSwitch, p, 1000);
  EXPECT_EQ(b.branch, "B2");
  EXPECT_TRUE(std::isnan(Term(b, "B2: the tick's start"))) << "E_A,max - E_A,max = 0";
  EXPECT_NEAR(Sum(b), b.bound.peak - p.E_A_max, 1e-9 * b.bound.peak);
}

}  // namespace
}  // namespace apverify::analysis
