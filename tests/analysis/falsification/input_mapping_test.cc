// The falsifier's search space: inputs within their bounds, searched start
// states within the safe start set, and a reference search that drives the
// scenario's closed-loop controller (analysis/falsification/input_mapping.h).
#include <cmath>
#include <random>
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

// Any decision vector in [0,1]^(K*N) maps to control points inside the bounds,
// the corners to the bounds, and the bounds inside the actuator limits.
TEST(InputMapping, WithinBounds) {
  const Scenario s = ShortScenario(2.0);
  const model::RobotModel& model = *s.model;
  for (Interpolation interp :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kPchip}) {
    SearchSpace space;
    space.control_points = 5;
    space.interpolation = interp;
    space.effort_fraction = 0.3;
    const InputMapping m(s, model, space);
    ASSERT_EQ(m.dim(), 25);
    const Eigen::VectorXd effort = model.effort_limits();
    for (int i = 0; i < 5; ++i) {
      EXPECT_GE(m.lower()[i], -effort[i]);
      EXPECT_LE(m.upper()[i], effort[i]);
      EXPECT_LE(m.upper()[i] - m.lower()[i], 2 * 0.3 * effort[i] + 1e-9);
    }
    const uint64_t seed = 42;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd x(25);
      for (int j = 0; j < 25; ++j) x[j] = u(rng);
      EXPECT_TRUE(m.WithinBounds(m.ControlPoints(x))) << "seed " << seed << " trial " << trial;
      const Trajectory traj = m.Schedule(x);
      Eigen::VectorXd f(5);
      for (double t = 0; t <= 2.0; t += 0.05) {
        traj.Evaluate(t, &f);
        for (int i = 0; i < 5; ++i) {
          EXPECT_GE(f[i], m.lower()[i] - 1e-6) << "seed " << seed << " t " << t;
          EXPECT_LE(f[i], m.upper()[i] + 1e-6) << "seed " << seed << " t " << t;
        }
      }
    }
    const auto lo = m.ControlPoints(Eigen::VectorXd::Zero(25));
    const auto hi = m.ControlPoints(Eigen::VectorXd::Ones(25));
    EXPECT_TRUE(lo[2].isApprox(m.lower()));
    EXPECT_TRUE(hi[4].isApprox(m.upper()));
    EXPECT_EQ(m.times().front(), 0.0);
    EXPECT_EQ(m.times().back(), 2.0);
  }
  SearchSpace bad;
  bad.control_points = 0;
  EXPECT_THROW(InputMapping(s, model, bad), std::invalid_argument);
}

// The start dims (search_start) cover the safe start set: every start x maps
// to has q within the joint limits, d* > d_end, V_A < E_A,max and E_A = T +
// V_A <= E_A,max (E_A = T + V_A of sec. 2.1, V_A of eq. 14); a kinetic-energy share of 0 starts at rest
// and of 1 on E_A = E_A,max exactly; a posture too close to the wheel is
// rejected, naming the rule.
TEST(InputMapping, StartStateCoversTheSafeStartSet) {
  const Scenario s = ShortScenario(1.0);
  const model::RobotModel& model = *s.model;
  SearchSpace space;
  space.control_points = 2;
  space.search_start = true;
  const InputMapping m(s, model, space);
  ASSERT_EQ(m.input_dim(), 10);
  ASSERT_EQ(m.start_dim(), 11);
  ASSERT_EQ(m.dim(), 21);
  const ApPlusParams& p = s.params.ap_plus;
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  Eigen::MatrixXd M;
  Eigen::VectorXd q0, qdot0;
  const uint64_t seed = 7;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  int feasible = 0, rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::VectorXd x(21);
    for (int j = 0; j < 21; ++j) x[j] = u(rng);
    std::string why;
    const double outside = m.StartState(x, model, data.get(), &q0, &qdot0, &why);
    model.SetState(q0, qdot0, data.get());
    model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
    const double d = prox.closest.distance;
    for (int i = 0; i < 5; ++i) {
      EXPECT_GE(q0[i], model.lower_limits()[i]);
      EXPECT_LE(q0[i], model.upper_limits()[i]);
    }
    if (outside > 0) {
      ++rejected;
      EXPECT_TRUE(d <= p.d_end || p.alpha * (p.d0 - d) >= p.E_A_max) << "trial " << trial;
      EXPECT_THAT(why, testing::AnyOf(testing::HasSubstr("<= d_end"),
                                      testing::HasSubstr(">= E_A_max")));
      continue;
    }
    ++feasible;
    model.CalcMassMatrix(*data, &M);
    const double T = 0.5 * qdot0.dot(M * qdot0);
    const double V_A = std::max(0.0, p.alpha * (p.d0 - d));  // eq. (14) by hand
    EXPECT_GT(d, p.d_end) << "seed " << seed << " trial " << trial;
    EXPECT_LT(V_A, p.E_A_max) << "trial " << trial;
    EXPECT_LE(T + V_A, p.E_A_max) << "trial " << trial;
    // The share s = x[20] of the room E_A,max - V_A.
    EXPECT_NEAR(T, x[20] * (p.E_A_max - V_A), 1e-6 * p.E_A_max) << "trial " << trial;
  }
  EXPECT_GT(feasible, 100);
  EXPECT_GT(rejected, 0);  // the joint box reaches postures at the wheel
  // Rest and the ceiling, at the scenario's own posture mapped back into x.
  Eigen::VectorXd x = Eigen::VectorXd::Constant(21, 0.5);
  for (int i = 0; i < 5; ++i)
    x[10 + i] = (s.q0[i] - model.lower_limits()[i]) /
                (model.upper_limits()[i] - model.lower_limits()[i]);
  x[15] = 1.0;  // direction u = (1, 0, 0, 0, 0)
  for (int i = 16; i < 20; ++i) x[i] = 0.5;
  x[20] = 0.0;
  ASSERT_EQ(m.StartState(x, model, data.get(), &q0, &qdot0), 0.0);
  EXPECT_TRUE(q0.isApprox(s.q0, 1e-12));
  EXPECT_EQ(qdot0.norm(), 0.0);
  x[20] = 1.0;
  ASSERT_EQ(m.StartState(x, model, data.get(), &q0, &qdot0), 0.0);
  model.SetState(q0, qdot0, data.get());
  model.CalcMassMatrix(*data, &M);
  model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
  const double V_A = std::max(0.0, p.alpha * (p.d0 - prox.closest.distance));
  EXPECT_NEAR(0.5 * qdot0.dot(M * qdot0) + V_A, p.E_A_max, 1e-6);
  EXPECT_GT(qdot0[0], 0.0);  // only the cabin turns
  EXPECT_EQ(qdot0.tail(4).norm(), 0.0);
  EXPECT_THROW(m.StartState(Eigen::VectorXd::Zero(3), model, data.get(), &q0, &qdot0),
               std::invalid_argument);
}

// The reference dims (search_reference) drive the scenario's own task-space
// PD controller: the box spans the waypoints widened by the radius, and the
// x that maps to the scenario's waypoints reproduces the scenario's own
// closed loop exactly. A torque-schedule scenario has no reference to search.
TEST(InputMapping, ReferenceSearchDrivesTheClosedLoopController) {
  Scenario s = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/m545_task_pd.yaml");
  s.duration = 1.5;
  s.integrator.type = IntegratorType::kEigenRkMerson;
  const model::RobotModel& model = *s.model;
  SearchSpace space;
  space.search_reference = true;
  space.reference_radius = 0.3;
  const InputMapping m(s, model, space);
  const auto& wp = s.controller.task_pd.reference.values();
  ASSERT_EQ(m.control_points(), 4);
  ASSERT_EQ(m.dim(), 12);
  // x (4.0 .. 4.9, -0.28, 0 .. 0.5) +- 0.3
  EXPECT_NEAR(m.lower()[0], 3.7, 1e-12);
  EXPECT_NEAR(m.upper()[0], 5.2, 1e-12);
  EXPECT_NEAR(m.lower()[1], -0.58, 1e-12);
  EXPECT_NEAR(m.upper()[2], 0.8, 1e-12);
  Eigen::VectorXd x(12);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 3; ++i)
      x[3 * k + i] = (wp[k][i] - m.lower()[i]) / (m.upper()[i] - m.lower()[i]);
  const auto points = m.ControlPoints(x);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(points[k].isApprox(wp[k], 1e-12)) << k;
  EXPECT_EQ(m.times(), s.controller.task_pd.reference.times());
  const Evaluation e = EvaluateInput(s, m, x, 0, 0);
  double own_min_d = INFINITY;
  SimulationOptions so;
  so.record_trace = false;
  so.on_tick = [&](const TraceRow& row) { own_min_d = std::min(own_min_d, row.diag.d_star); };
  const SimulationResult r = Simulate(s, so);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(e.robustness.min_distance_ticks, own_min_d);
  // Another reference moves the shovel elsewhere.
  const Evaluation e2 = EvaluateInput(s, m, Eigen::VectorXd::Constant(12, 0.9), 0, 0);
  EXPECT_TRUE(e2.completed);
  EXPECT_NE(e2.robustness.min_distance_ticks, own_min_d);
  SearchSpace bad = space;
  EXPECT_THROW(InputMapping(ShortScenario(1.0), model, bad), std::invalid_argument);
  bad.reference_radius = 0;
  EXPECT_THROW(InputMapping(s, model, bad), std::invalid_argument);
}

}  // namespace
}  // namespace apverify::analysis
