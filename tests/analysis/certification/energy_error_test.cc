// The dissipation invariant's tolerance derived from the integrator's error
// (analysis/certification/energy_error.h, docs/certification.md): the slider
// by hand, the monitor judging each period by its own tolerance, and the
// tolerance held against the energy error the integrators actually make on
// the M545 (each period re-integrated from its start 10^6 times more
// accurately).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/certification/distance_bound.h"
#include "analysis/certification/energy_error.h"
#include "analysis/certification/invariants.h"
#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/options.h"
#include "analysis/simulation/plant.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/description.h"
#include "model/robot_model.h"

namespace apverify::analysis {
namespace {

ApPlusParams SliderParams() {
  ApPlusParams p;
  p.alpha = 1000;  // V_c_hat = 1000 J
  p.d0 = 1;
  p.E_A_trans = 500;
  p.E_A_max = 800;
  return p;
}

TraceRow SliderRow(double q, double qdot, double d_star, double E_A, long steps, double acc) {
  TraceRow r;
  r.q = Eigen::VectorXd::Constant(1, q);
  r.qdot = Eigen::VectorXd::Constant(1, qdot);
  r.diag.d_star = d_star;
  r.diag.E_A = E_A;
  r.integrator_steps = steps;
  r.integrator_accuracy = acc;
  return r;
}

// The slider (100 kg, prismatic, beside a wall): M = 100, dT/dq = 0, and
// d*'s rate with q is 1 (a prismatic dof moves every point at qdot), so by
// hand |dE/dq| = alpha where V_A > 0 (else 0) and |dE/dqdot| = 100 |qdot|,
// each scaled by the larger max(1, |y|) of the period's ends.
TEST(EnergyErrorBound, SliderToleranceByHand) {
  const model::RobotModel model(
      model::LoadRobotDescription(std::string(APVERIFY_TEST_DATA_DIR) + "/robots/slider.yaml"));
  ContinuousDistanceBound rates(model, DistanceBoundOptions{});
  const ApPlusParams p = SliderParams();
  const double agreement = 1e-9, acc = 1e-6;
  EnergyErrorBound e(model, p, agreement);
  // q = -0.9: d* = 0.95 m (the wall's face at -1.95, the slider's at q - 0.1),
  // V_A = 50 J; qdot 3.9 m/s, T = 760.5 J: E_A = 810.5 J > E_A,max.
  e.Observe(SliderRow(-0.9, 3.9, 0.95, 810.5, 10, acc), rates);
  EXPECT_TRUE(std::isnan(e.PeriodTolerance()));  // no period yet
  // One step later: q = -0.8961, d* = 0.9539, V_A = 46.1 J, qdot 3.85, T =
  // 741.125 J.
  e.Observe(SliderRow(-0.8961, 3.85, 0.9539, 787.225, 11, acc), rates);
  // n = 1, so sqrt(n) = 1. q: |dE/dq| = 1000 at both ends, max(1, |q|) = 1;
  // qdot: max(390, 385) = 390 times max(3.9, 3.85) = 3.9, 1521. One step:
  // acc (1000 + 1521), plus the evaluation's 2 alpha agreement = 2e-6 J and
  // 4 eps (810.5 + 787.225).
  const double eps = std::numeric_limits<double>::epsilon();
  const double by_hand = acc * (1000 + 1521) + 2 * 1000 * agreement + 4 * eps * 1597.725;
  EXPECT_NEAR(e.PeriodTolerance(), by_hand, 1e-12);
  EXPECT_NEAR(e.PeriodTolerance(), 2.523e-3, 1e-7);
  // The period from a tick below E_A,max is not checked: no tolerance.
  e.Observe(SliderRow(-0.89, 3.8, 0.96, 762.0, 12, acc), rates);
  EXPECT_TRUE(std::isnan(e.PeriodTolerance()));
  // Three steps, |q| = 1.5 at the end and |qdot| = 4: 1000 * 1.5 + 400 * 4.
  e.Reset();
  e.Observe(SliderRow(0.0, 4.0, 0.90, 900.0, 20, acc), rates);
  e.Observe(SliderRow(-1.5, 4.0, 0.90, 900.0, 23, acc), rates);
  EXPECT_NEAR(e.PeriodTolerance(), 3 * acc * (1500 + 1600) + 2e-6 + 4 * eps * 1800, 1e-12);
  // The gradient's and the scale's maxima at different ends: V_A's gradient
  // 1000 at the start (d* = 0.95 <= d0, |q| = 0.9), none at the end (d* =
  // 3.35 > d0) where |q| = 1.5: the larger gradient times the larger scale,
  // 1000 * 1.5 (not the larger product, 1000 * 1), plus 400 * 4.
  e.Reset();
  e.Observe(SliderRow(-0.9, 4.0, 0.95, 850.0, 0, acc), rates);
  e.Observe(SliderRow(1.5, 4.0, 3.35, 800.0, 1, acc), rates);
  EXPECT_NEAR(e.PeriodTolerance(), acc * (1500 + 1600) + 2e-6 + 4 * eps * 1650, 1e-12);
  // Out of the potential's range (d* > d0 at both ends) V_A has no gradient.
  e.Reset();
  e.Observe(SliderRow(0.5, 4.5, 2.35, 1012.5, 0, acc), rates);
  e.Observe(SliderRow(0.5045, 4.5, 2.3545, 1012.5, 1, acc), rates);
  EXPECT_NEAR(e.PeriodTolerance(), acc * (450 * 4.5) + 2e-6 + 4 * eps * 2025, 1e-12);
  // An integrator without error control (eigen-rk4): nothing to derive.
  e.Reset();
  e.Observe(SliderRow(-0.9, 3.9, 0.95, 810.5, 0, NAN), rates);
  e.Observe(SliderRow(-0.8961, 3.85, 0.9539, 787.225, 1, NAN), rates);
  EXPECT_TRUE(std::isnan(e.PeriodTolerance()));
}

// The monitor judges each period above E_A,max by the tolerance it is given,
// and falls back to energy_rise x V_c_hat where it is given none.
TEST(EnergyErrorBound, MonitorJudgesEachPeriodByItsOwnTolerance) {
  const ApPlusParams p = SliderParams();
  SafetyParams sp;
  sp.ap_plus = p;
  const auto run = [&](double rise, double tol) {
    InvariantMonitor m(Method::kApPlus, sp);
    TraceRow r = SliderRow(-0.9, 3.9, 0.95, 850.0, 0, 1e-6);
    r.diag.f_o_L_norm = 0;
    m.Observe(r, NAN);
    r.t = 0.001;
    r.diag.E_A = 850.0 + rise;
    m.Observe(r, tol);
    return m.Finish(SimulationResult{})[2];
  };
  const InvariantResult ok = run(0.004, 0.005);
  EXPECT_EQ(ok.id, "dissipation");
  EXPECT_EQ(ok.verdict, Verdict::kPass);
  EXPECT_NEAR(ok.worst, 0.004, 1e-9);
  EXPECT_NEAR(ok.limit, 0.005, 1e-15);
  EXPECT_NE(ok.rule.find("integrator's error"), std::string::npos) << ok.rule;
  EXPECT_EQ(run(0.006, 0.005).verdict, Verdict::kFail);
  // No derived tolerance: 1e-4 V_c_hat = 0.1 J.
  const InvariantResult fallback = run(0.09, NAN);
  EXPECT_EQ(fallback.verdict, Verdict::kPass);
  EXPECT_NEAR(fallback.limit, 0.1, 1e-12);
  EXPECT_NE(fallback.rule.find("no error control"), std::string::npos) << fallback.rule;
  EXPECT_EQ(run(0.11, NAN).verdict, Verdict::kFail);
}

// E_A of a state as the module computes it (eq. 14 on the fast tier's d*).
double EnergyAt(const model::RobotModel& model, model::ModelData* data, model::Proximity* prox,
                const ApPlusParams& p, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  model.SetState(q, qdot, data);
  model.CalcProximity(data, 0, geometry::Backend::kFast, prox);
  return model.CalcKineticEnergy(*data) +
         std::max(0.0, p.alpha * (p.d0 - prox->closest.distance));
}

// I1-I3 held against the integrators: seeded random torque schedules over
// the full actuator box on the M545 at 120 Hz (the moderate-rate mutant,
// which crosses E_A,max often; 9 or more steps per period) and the overspeed
// scenario (1 kHz, starting above E_A,max), on the fast plant and on Simbody
// at their accuracy 1e-6; every period that starts
// above E_A,max is integrated again from its start state under its held
// command at accuracy 1e-12, and E_A's error at its end must stay within the
// period's tolerance. Printed: how many periods, the largest error/tolerance
// ratio, the median tolerance, and the largest rise seen against it.
void ExpectToleranceCoversTheError(const char* file, IntegratorType type, int runs,
                                   uint64_t seed) {
  Scenario s = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/" + file);
  s.integrator.type = type;
  const model::RobotModel& model = *s.model;
  const ApPlusParams& p = s.params.ap_plus;
  SearchSpace space;
  space.control_points = 3;
  space.effort_fraction = 1.0;
  const InputMapping mapping(s, model, space);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  ContinuousDistanceBound rates(model, DistanceBoundOptions{});
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  FastPlant fine(model, FastPlant::Method::kRkMerson, 1e-12, 1e-4);
  long periods = 0;
  double worst_ratio = 0, worst_rise_ratio = -INFINITY;
  std::vector<double> tolerances;
  // runs = 0: the scenario's own nominal controller, once.
  for (int r = 0; r < std::max(runs, 1); ++r) {
    Eigen::VectorXd x(mapping.dim());
    for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
    auto controller = runs > 0 ? mapping.MakeController(x) : nullptr;
    EnergyErrorBound e(model, p, 1e-9);
    TraceRow prev;
    bool have_prev = false;
    SimulationOptions o;
    o.record_trace = false;
    o.controller = controller.get();
    o.on_tick = [&](const TraceRow& row) {
      e.Observe(row, rates);
      const double tol = e.PeriodTolerance();
      if (have_prev && prev.diag.E_A > p.E_A_max) {
        ASSERT_TRUE(std::isfinite(tol));
        fine.Reset(prev.t, prev.q, prev.qdot);
        ASSERT_TRUE(fine.AdvanceTo(row.t, prev.f_applied)) << fine.failure();
        const double exact = EnergyAt(model, data.get(), &prox, p, fine.q(), fine.qdot());
        const double err = std::abs(row.diag.E_A - exact);
        EXPECT_LE(err, tol) << ToString(type) << " run " << r << " t " << row.t;
        worst_ratio = std::max(worst_ratio, err / tol);
        if (prev.f == prev.f_applied)
          worst_rise_ratio = std::max(worst_rise_ratio, (row.diag.E_A - prev.diag.E_A) / tol);
        tolerances.push_back(tol);
        ++periods;
      }
      prev = row;
      have_prev = true;
    };
    const SimulationResult res = Simulate(s, o);
    EXPECT_TRUE(res.completed) << res.failure;
  }
  ASSERT_GT(periods, 10) << "too few periods above E_A,max to judge";
  std::sort(tolerances.begin(), tolerances.end());
  std::printf("%s at %.0f Hz on %s, %d runs: %ld periods from above E_A,max; largest |E_A error| / "
              "tolerance %.3g; tolerance median %.3g J (%.3g-%.3g J); largest rise / tolerance "
              "from an unsaturated tick %.3g\n",
              file, s.control_rate, ToString(type), std::max(runs, 1), periods, worst_ratio, tolerances[tolerances.size() / 2],
              tolerances.front(), tolerances.back(), worst_rise_ratio);
  EXPECT_LT(worst_ratio, 1);
}

TEST(EnergyErrorBound, M545ToleranceCoversTheFastPlantsError) {
  ExpectToleranceCoversTheError("mutants/ap_plus_moderate_rate.yaml",
                                IntegratorType::kEigenRkMerson, 12, 21);
  ExpectToleranceCoversTheError("m545_overspeed.yaml", IntegratorType::kEigenRkMerson, 0, 0);
}

TEST(EnergyErrorBound, M545ToleranceCoversSimbodysError) {
  ExpectToleranceCoversTheError("mutants/ap_plus_moderate_rate.yaml", IntegratorType::kRkMerson,
                                10, 22);
  ExpectToleranceCoversTheError("m545_overspeed.yaml", IntegratorType::kRkMerson, 0, 0);
}

}  // namespace
}  // namespace apverify::analysis
