// The parameters' rules and warnings (Table 1, eqs. 7-28's ranges), the
// method names and the zones of Fig. 2.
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

namespace apverify::analysis {
namespace {

using namespace apverify::analysis::testing;  // NOLINT: the hand systems
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// ===========================================================================
// Zones, parameters, methods.
// ===========================================================================

// Zone boundaries with Table 1 (E_A_trans = 4800, E_A_max = 6800, d_start = 0.2), and ToString.
TEST(Zones, ClassificationBoundaries) {
  const ApPlusParams p;
  EXPECT_EQ(ClassifyZone(0.5, 1000.0, p), Zone::kNominal);
  EXPECT_EQ(ClassifyZone(0.21, 4799.0, p), Zone::kNominal);
  EXPECT_EQ(ClassifyZone(0.2, 4799.0, p), Zone::kLimitedAcceleration);  // d* = d_start
  EXPECT_EQ(ClassifyZone(0.5, 4800.0, p), Zone::kTransitional);  // E_A = E_A_trans
  EXPECT_EQ(ClassifyZone(0.1, 6800.0, p), Zone::kTransitional);  // E_A = E_A_max
  EXPECT_EQ(ClassifyZone(0.1, 6000.0, p), Zone::kTransitional);  // energy first
  EXPECT_EQ(ClassifyZone(0.5, 6800.5, p), Zone::kAvoidance);
  EXPECT_STREQ(ToString(Zone::kNominal), "nominal");
  EXPECT_STREQ(ToString(Zone::kLimitedAcceleration), "limited-acceleration");
  EXPECT_STREQ(ToString(Zone::kTransitional), "transitional");
  EXPECT_STREQ(ToString(Zone::kAvoidance), "avoidance");
  EXPECT_STREQ(ToString(Zone::kNotApplicable), "n/a");
}

// With Table 1, V_A(d_start) = 10000 (0.8 - 0.2) = 6000 J > E_A_trans = 4800 J:
// wherever stage 1 (eqs. 23-27) acts, E_A >= 6000 J and the module also
// limits the norm of f'_o (eq. 28) to lambda_E f_max, lambda_E computed here
// from E_A (eq. 19), on random states of 2 to 6 dofs with d* <= d_start.
TEST(Zones, TableOneLimitsTheNormWheneverItLimitsTheAcceleration) {
  const ApPlusParams p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 5;
    const double d = p.d_start * u01(rng);
    System s = RandomSystem(&rng, n, d);
    SetKineticEnergy(&s, 1500.0 * u01(rng) + 1e-6);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, n)->Compute(s.Input(), &f, &diag);
    const double T = 0.5 * s.qdot.dot(s.M * s.qdot);
    const double E_A = T + 10000.0 * (0.8 - d);
    ASSERT_GE(E_A, 6000.0 - 1e-9) << "trial " << trial;
    const double lambda_E = std::max(0.0, (6800.0 - E_A) / 2000.0);
    ASSERT_TRUE(diag.acceleration_limited) << "trial " << trial;
    EXPECT_TRUE(diag.norm_limited) << "trial " << trial;
    EXPECT_NE(diag.zone, Zone::kLimitedAcceleration) << "trial " << trial;
    // f_o^L = f - g - lambda_A omega_A f_A - lambda_D f_D, each term computed here.
    const VectorXd grad =
        (s.prox.closest.J_i - s.prox.closest.J_j).transpose() * s.prox.closest.e_ij;
    const double lambda_D = std::max(0.0, 1 - lambda_E);
    const double lambda_A = std::max(0.0, 1 - p.gamma * lambda_E);
    const double omega = std::clamp(1 - p.epsilon * grad.dot(s.qdot), 0.0, 1.0);
    const VectorXd f_D = -p.kappa *
                         (s.prox.closest.J_i.transpose() * s.prox.closest.J_i +
                          s.prox.closest.J_j.transpose() * s.prox.closest.J_j) *
                         s.qdot;
    const VectorXd f_o_L = f - s.g - lambda_A * omega * p.alpha * grad - lambda_D * f_D;
    const double scale = f.norm() + s.g.norm() + p.alpha * grad.norm() + f_D.norm() + 1;
    EXPECT_LE(f_o_L.norm(), lambda_E * p.f_max + 1e-9 * scale) << "trial " << trial;
  }
}

// Table 1 defaults validate cleanly, without warnings, and give V_c_hat = 8000 J for both methods.
TEST(Params, TableOneDefaults) {
  const SafetyParams params;
  EXPECT_TRUE(params.Validate(Method::kAp).empty());
  EXPECT_TRUE(params.Validate(Method::kApPlus).empty());
  EXPECT_TRUE(params.Warnings(Method::kApPlus).empty());
  EXPECT_EQ(params.ap.d0, 0.8);
  EXPECT_EQ(params.ap.alpha, 25000.0);
  EXPECT_EQ(params.ap.kappa, 10000.0);
  EXPECT_EQ(params.ap_plus.d_start, 0.2);
  EXPECT_EQ(params.ap_plus.d_end, 0.144);
  EXPECT_EQ(params.ap_plus.alpha, 10000.0);
  EXPECT_EQ(params.ap_plus.kappa, 2500.0);
  EXPECT_EQ(params.ap_plus.epsilon, 10.0);
  EXPECT_EQ(params.ap_plus.E_A_trans, 4800.0);
  EXPECT_EQ(params.ap_plus.E_A_max, 6800.0);
  EXPECT_EQ(params.ap_plus.a_max, 5.0);
  EXPECT_EQ(params.ap_plus.f_max, 50000.0);
  EXPECT_EQ(params.ap_plus.gamma, 8.0);
  EXPECT_DOUBLE_EQ(params.ap.VcHat(), 8000.0);       // 25000 * 0.64 / 2
  EXPECT_DOUBLE_EQ(params.ap_plus.VcHat(), 8000.0);  // 10000 * 0.8
}

struct ApPlusRule {
  const char* name;
  void (*mutate)(ApPlusParams*);
  const char* expected;  // the single message
};

class ApPlusRuleTest : public ::testing::TestWithParam<ApPlusRule> {};

// Each AP+ rule, broken alone, yields exactly one message naming field, value and rule.
TEST_P(ApPlusRuleTest, OneMessageNamingTheField) {
  ApPlusParams p;
  GetParam().mutate(&p);
  EXPECT_THAT(p.Validate(), ElementsAre(GetParam().expected));
}

INSTANTIATE_TEST_SUITE_P(
    Params, ApPlusRuleTest,
    ::testing::Values(
        ApPlusRule{"d0", [](ApPlusParams* p) { p->d0 = 0; },
                   "ApPlusParams.d0 = 0 violates d0 > 0"},
        ApPlusRule{"alpha", [](ApPlusParams* p) { p->alpha = -1; },
                   "ApPlusParams.alpha = -1 violates alpha > 0"},
        ApPlusRule{"kappa", [](ApPlusParams* p) { p->kappa = 0; },
                   "ApPlusParams.kappa = 0 violates kappa > 0"},
        ApPlusRule{"epsilon", [](ApPlusParams* p) { p->epsilon = 0; },
                   "ApPlusParams.epsilon = 0 violates epsilon > 0"},
        ApPlusRule{"a_max", [](ApPlusParams* p) { p->a_max = -5; },
                   "ApPlusParams.a_max = -5 violates a_max > 0"},
        ApPlusRule{"f_max", [](ApPlusParams* p) { p->f_max = 0; },
                   "ApPlusParams.f_max = 0 violates f_max > 0"},
        ApPlusRule{"gamma", [](ApPlusParams* p) { p->gamma = 1; },
                   "ApPlusParams.gamma = 1 violates gamma > 1"},
        ApPlusRule{"d_end", [](ApPlusParams* p) { p->d_end = 0; },
                   "ApPlusParams.d_end = 0 violates 0 < d_end < d_start"},
        ApPlusRule{"d_start", [](ApPlusParams* p) { p->d_start = 0.1; },
                   "ApPlusParams.d_start = 0.1 violates 0 < d_end < d_start "
                   "(d_end = 0.144)"},
        ApPlusRule{"E_A_trans", [](ApPlusParams* p) { p->E_A_trans = 0; },
                   "ApPlusParams.E_A_trans = 0 violates 0 < E_A_trans < "
                   "E_A_max"},
        ApPlusRule{"E_A_max", [](ApPlusParams* p) { p->E_A_max = 4800; },
                   "ApPlusParams.E_A_max = 4800 violates 0 < E_A_trans < "
                   "E_A_max (E_A_trans = 4800)"},
        ApPlusRule{"alpha_nan",
                   [](ApPlusParams* p) {
                     p->alpha = std::numeric_limits<double>::quiet_NaN();
                   },
                   "ApPlusParams.alpha = nan violates alpha finite"},
        ApPlusRule{"d0_inf",
                   [](ApPlusParams* p) {
                     p->d0 = std::numeric_limits<double>::infinity();
                   },
                   "ApPlusParams.d0 = inf violates d0 finite"}),
    [](const ::testing::TestParamInfo<ApPlusRule>& info) {
      return std::string(info.param.name);
    });

// Each AP rule (d0, alpha, kappa > 0) gives one message naming the field.
TEST(Params, ApRules) {
  ApParams p;
  p.d0 = -0.1;
  EXPECT_THAT(p.Validate(), ElementsAre("ApParams.d0 = -0.1 violates d0 > 0"));
  p = ApParams{};
  p.alpha = 0;
  EXPECT_THAT(p.Validate(), ElementsAre("ApParams.alpha = 0 violates alpha > 0"));
  p = ApParams{};
  p.kappa = -3;
  EXPECT_THAT(p.Validate(), ElementsAre("ApParams.kappa = -3 violates kappa > 0"));
}

// E_A_max >= V_c_hat = alpha d0 is a loud warning, not an error; the factory still builds it.
TEST(Params, EnergyCeilingAboveBoundIsAWarningOnly) {
  SafetyParams params;
  params.ap_plus.E_A_max = 8000.0;  // = 10000 * 0.8
  EXPECT_TRUE(params.Validate(Method::kApPlus).empty());
  const std::vector<std::string> warnings = WarningTexts(params.Warnings(Method::kApPlus));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("UNSAFE"));
  EXPECT_THAT(warnings[0], HasSubstr("E_A_max = 8000"));
  EXPECT_THAT(warnings[0], HasSubstr("V_c_hat"));
  EXPECT_NO_THROW(MakeSafetyModule(Method::kApPlus, params, 3));
  params.ap_plus.E_A_max = 7999.0;
  EXPECT_TRUE(params.Warnings(Method::kApPlus).empty());
}

// Ablation switches are reported as warnings; ap+switch omits those it does not use.
TEST(Params, AblationWarnings) {
  SafetyParams params;
  params.ap_plus.enable_damping = false;
  params.ap_plus.hold_omega_one = true;
  params.ap_plus.enable_limiting = false;
  EXPECT_EQ(params.Warnings(Method::kApPlus).size(), 3u);
  EXPECT_THAT(WarningTexts(params.Warnings(Method::kApPlusSwitch)),
              ElementsAre(HasSubstr("enable_damping")));
  EXPECT_TRUE(params.Warnings(Method::kAp).empty());
}

// The factory rejects invalid parameters (message names the field) and num_dofs < 1; validates only what the method uses.
TEST(Params, FactoryValidates) {
  SafetyParams params;
  params.ap_plus.gamma = 0.5;
  try {
    MakeSafetyModule(Method::kApPlus, params, 3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ApPlusParams.gamma = 0.5 violates gamma > 1"));
  }
  EXPECT_THROW(MakeSafetyModule(Method::kApPlusSwitch, params, 3),
               std::invalid_argument);
  EXPECT_NO_THROW(MakeSafetyModule(Method::kAp, params, 3));
  EXPECT_NO_THROW(MakeSafetyModule(Method::kNone, params, 3));
  EXPECT_THROW(MakeSafetyModule(Method::kNone, SafetyParams{}, 0),
               std::invalid_argument);
}

// Method names round-trip through ToString/ParseMethod; unknown names are rejected.
TEST(Params, MethodNames) {
  for (Method m : {Method::kNone, Method::kAp, Method::kApPlus,
                   Method::kApPlusSwitch}) {
    Method parsed = Method::kNone;
    ASSERT_TRUE(ParseMethod(ToString(m), &parsed)) << ToString(m);
    EXPECT_EQ(parsed, m);
    EXPECT_STREQ(MakeSafetyModule(m, SafetyParams{}, 2)->name(), ToString(m));
  }
  Method m = Method::kAp;
  EXPECT_FALSE(ParseMethod("AP++", &m));
  EXPECT_EQ(m, Method::kAp);
}

}  // namespace
}  // namespace apverify::analysis
