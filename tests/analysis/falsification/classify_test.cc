// The classification of a falsifier's runs by cause (invalid, precondition,
// guarantee, assumption, numerical) and the combined robustness of one input
// (analysis/falsification/robustness.h, search.h).
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/robustness.h"
#include "analysis/falsification/search.h"
#include "analysis/falsification/search_internal.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"
#include "tests/analysis/falsification/falsify_fixtures.h"

namespace apverify::analysis {
namespace {

using test_fixtures::M545;
using test_fixtures::MutantPath;
using test_fixtures::ShortScenario;

// A robustness of rho whose violation (if rho <= 0) broke `m` at time t.
Robustness Rho(double rho, double t = 0.5, Margin m = Margin::kDistance) {
  Robustness r;
  r.rho = rho;
  if (rho <= 0) r.broken = m, r.violation_time = t;
  return r;
}

// A run that leaves a joint's range by more than kJointRangeTolerance is
// one the machine could not make: classified invalid whatever its rho, and
// never a violation. Here the turn joint has a stop 1000x softer than the
// default, and the full effort drives it about 1 rad (effort / k) past its
// upper limit.
TEST(Classify, RunOutsideAJointRangeIsInvalid) {
  model::RobotDescription d = M545();
  model::JointDescription* turn = nullptr;
  for (auto& j : d.joints)
    if (j.type != model::JointType::kFixed && !turn) turn = &j;
  ASSERT_NE(turn, nullptr);
  turn->stop_stiffness = turn->effort / 1.0;  // 1 rad under the full effort
  Scenario s = ShortScenario(2.0);
  s.method = Method::kNone;  // the nominal command alone, unlimited
  s.model = std::make_shared<const model::RobotModel>(d);
  s.q0[0] = turn->upper - 0.05;
  s.controller.torque_schedule = Trajectory(
      {0.0}, {(Eigen::VectorXd(5) << turn->effort, 0, 0, 0, 0).finished()}, Interpolation::kConstant);
  const SimulationResult r = Simulate(s);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_TRUE(r.left_joint_range);
  EXPECT_EQ(r.range_excursion_dof, 0);
  EXPECT_GT(r.max_range_excursion, 0.5);
  EXPECT_LT(r.max_range_excursion, 1.5);
  EXPECT_EQ(Classify(Rho(-1.0), r, s), Violation::kInvalid);
  EXPECT_EQ(Classify(Rho(+1.0), r, s), Violation::kInvalid);
  Evaluation e;
  e.robustness.rho = -1.0;
  e.classification = Violation::kInvalid;
  EXPECT_FALSE(e.violates());
  // The same run within its range classifies by rho, the method and the
  // preconditions.
  SimulationResult inside = r;
  inside.left_joint_range = false;
  inside.stop_ticks = 0;  // and no stop touched
  EXPECT_EQ(Classify(Rho(-1.0), inside, s), Violation::kBaseline);
  Scenario plus = s;
  plus.method = Method::kApPlus;
  inside.saturated = false;
  EXPECT_EQ(Classify(Rho(+1.0), inside, plus), Violation::kNone);
  EXPECT_EQ(Classify(Rho(-1.0), inside, plus), Violation::kGuarantee);
  inside.saturated = true;
  inside.first_saturation_time = 0.1;  // before Rho's violation at 0.5 s
  EXPECT_EQ(Classify(Rho(-1.0), inside, plus), Violation::kAssumption);
  // An end stop that acted before the violation (within the range's
  // tolerance): the guarantee assumes no stop force (S1), so it is an
  // assumption's failure; a stop touched only after the violation is not.
  inside.saturated = false;
  inside.stop_ticks = 3;
  inside.first_stop_time = 0.2;
  EXPECT_EQ(Classify(Rho(-1.0), inside, plus), Violation::kAssumption);
  inside.first_stop_time = 0.7;
  EXPECT_EQ(Classify(Rho(-1.0), inside, plus), Violation::kGuarantee);
}

// A start speed whose kinetic energy overflows (E_A = inf) makes the module
// command its safe command and flag a fault: the loop stops the run there,
// marks it, and the run is invalid (evidence of nothing), not a violation
// nor "numerical".
TEST(Classify, ModuleFaultMakesTheRunInvalid) {
  Scenario s = ShortScenario(0.5);
  s.qdot0[1] = 1e200;
  const SimulationResult r = Simulate(s);
  EXPECT_TRUE(r.module_fault);
  EXPECT_FALSE(r.completed);
  EXPECT_THAT(r.failure, ::testing::HasSubstr("safety module fault at t = 0"));
  EXPECT_EQ(Classify(Rho(-1.0), r, s), Violation::kInvalid);
  EXPECT_EQ(Classify(Rho(+1.0), r, s), Violation::kInvalid);
}

// The class is the cause at the violation: saturation after the violation
// did not cause it (guarantee), saturation at or before it did (assumption);
// a non-finite E_A or d* is numerical, never skipped; a start outside the
// safe set is the precondition's.
TEST(Classify, ByCauseAtTheViolation) {
  const Scenario s = ShortScenario(1.0);
  SimulationResult r;
  r.completed = true;
  r.saturated = true;
  r.first_saturation_time = 0.8;
  EXPECT_EQ(Classify(Rho(-0.1, 0.3), r, s), Violation::kGuarantee) << "saturated after";
  EXPECT_EQ(Classify(Rho(-0.1, 0.8), r, s), Violation::kAssumption) << "saturated at";
  EXPECT_EQ(Classify(Rho(-0.1, 0.9), r, s), Violation::kAssumption) << "saturated before";
  EXPECT_EQ(Classify(Rho(-0.1, 0.3), r, s, false), Violation::kPrecondition) << "start";
  Robustness nf = Rho(0.2);
  nf.non_finite_ticks = 1;
  EXPECT_EQ(Classify(nf, r, s), Violation::kNumerical) << "a non-finite tick";
}

// Runs on the M545 that break each margin, from the mutants' first uniform
// samples: the low-rate AP+ breaks the energy bound first (E_A >= V_c_hat,
// with d* > 0 then). With the bounded potential E_A reaches V_c_hat before
// d* reaches 0 whenever the robot moves, so the distance is named only
// where one tick finds both broken: no module and ticks 0.5 s apart (2 Hz).
TEST(Classify, EachMarginIsLabelled) {
  struct Case {
    const char* file;
    Method method;
    double rate;
    Margin expect;
  };
  for (const Case& c : {Case{"ap_plus_low_rate.yaml", Method::kApPlus, 0, Margin::kEnergy},
                        Case{"ap_baseline.yaml", Method::kNone, 2, Margin::kDistance}}) {
    Scenario s = LoadScenario(MutantPath(c.file));
    s.method = c.method;
    if (c.rate > 0) s.control_rate = c.rate;
    SearchSpace sp;
    sp.control_points = 3;
    sp.effort_fraction = 0.5;
    const InputMapping m(s, *s.model, sp);
    bool seen = false;
    for (int k = 0; k < 30 && !seen; ++k) {
      const Evaluation e =
          EvaluateInput(s, m, internal::UniformSample(m.dim(), DeriveSeed(1, k)));
      if (!e.violates()) continue;
      const Robustness& b = e.robustness;
      ASSERT_NE(b.broken, Margin::kNone) << c.file << " sample " << k;
      ASSERT_TRUE(std::isfinite(b.violation_time)) << c.file << " sample " << k;
      EXPECT_GE(b.violation_time, 0);
      EXPECT_LE(b.violation_time, s.duration);
      std::printf("%s sample %d: %s margin broke at %.4f s, rho %.4f, distance margin %.4f\n",
                  c.file, k, ToString(b.broken), b.violation_time, b.rho, b.distance_margin);
      if (b.broken != c.expect) continue;
      seen = true;
      if (c.expect == Margin::kEnergy) {
        EXPECT_LE(b.energy_margin, 0) << c.file;
        EXPECT_GE(b.max_energy, b.energy_bound) << c.file;
      } else {
        EXPECT_LE(b.distance_margin, 0) << c.file;
        EXPECT_LE(b.min_distance, 0) << c.file;
      }
    }
    EXPECT_TRUE(seen) << c.file << ": no sample of 30 broke the " << ToString(c.expect)
                      << " margin first";
  }
}

// A fixed start outside the safe start set (here E_A(0) far above V_c_hat:
// the turn joint at 2 rad/s) is no test of the guarantee: its violation is
// the precondition's, found through EvaluateInput's own check of the start.
TEST(Classify, FixedStartOutsideTheSafeSetIsPrecondition) {
  Scenario s = ShortScenario(0.2);
  s.qdot0[0] = 2.0;
  std::string why;
  ASSERT_FALSE(StartInSafeSet(s, s.q0, s.qdot0, &why));
  EXPECT_THAT(why, ::testing::HasSubstr("E_A = "));
  SearchSpace space;
  space.control_points = 1;
  const InputMapping m(s, *s.model, space);
  const Evaluation e = EvaluateInput(s, m, Eigen::VectorXd::Constant(m.dim(), 0.5));
  EXPECT_FALSE(e.start_in_safe_set);
  ASSERT_LE(e.robustness.rho, 0) << "E_A(0) above V_c_hat";
  EXPECT_EQ(e.robustness.violation_time, 0.0);
  EXPECT_EQ(e.classification, Violation::kPrecondition);
  // The default start (at rest, clear of contact) is inside.
  EXPECT_TRUE(StartInSafeSet(ShortScenario(0.2), s.q0, Eigen::VectorXd::Zero(5)));
}

// A run that comes within d0 has its local minima of d* refined between
// ticks; rho is the smaller of the two margins.
TEST(EvaluateInput, RefinesAndCombinesMargins) {
  const Scenario s = LoadScenario(MutantPath("ap_plus_energy_ceiling_above_bound.yaml"));
  const model::RobotModel& model = *s.model;
  SearchSpace space;
  space.control_points = 3;
  const InputMapping m(s, model, space);
  // The first of the random search's samples (seed 1) that comes within d0.
  Eigen::VectorXd x(m.dim());
  Evaluation e;
  for (int k = 0; k < 20; ++k) {
    std::mt19937_64 rng(DeriveSeed(1, k));
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < m.dim(); ++i) x[i] = u(rng);
    e = EvaluateInput(s, m, x);
    if (e.robustness.min_distance_ticks < s.params.ap_plus.d0) break;
  }
  const Robustness& r = e.robustness;
  ASSERT_LT(r.min_distance_ticks, s.params.ap_plus.d0) << "no sample of 20 came within d0";
  EXPECT_EQ(r.rho, std::min(r.energy_margin, r.distance_margin));
  EXPECT_GT(r.refinements, 0);
  EXPECT_LE(r.min_distance, r.min_distance_ticks);
  EXPECT_NEAR(r.distance_margin, r.min_distance / s.params.ap_plus.d0, 1e-12);
  EXPECT_EQ(r.q_at_min_distance.size(), 5);
  const Evaluation no_refine = EvaluateInput(s, m, x, 0, 0);
  EXPECT_EQ(no_refine.robustness.refinements, 0);
  EXPECT_EQ(no_refine.robustness.min_distance, r.min_distance_ticks);
}

}  // namespace
}  // namespace apverify::analysis
