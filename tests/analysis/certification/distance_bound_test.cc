// The continuous-time lower bound of d* between control ticks
// (analysis/certification/distance_bound.h, docs/distance_bound.md), each
// expected value computed independently: fine resamplings by the fast
// plant's fixed-step RK4, d* by the fast tier and by the exact tier at the
// minima, reaches against the model's point Jacobians.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/certification/distance_bound.h"
#include "analysis/certification/run_watch.h"
#include "analysis/simulation/plant.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"
#include "model/robot_source.h"
#include "tests/support/trajectory_dip.h"

namespace apverify::analysis {
namespace {

using test_support::FastDistance;

const model::RobotModel& M545Model() {
  static const model::RobotModel m(model::LoadRobotDescription(model::BuiltinRobotPath()));
  return m;
}

// The dip run of the tests below, found once: 10 Hz ticks, a dip to a d*
// of 2 to 12 cm at least 5 mm below both ticks of its interval.
const test_support::DipRun& Dip() {
  static const test_support::DipRun run =
      test_support::FindDip(M545Model(), 18, 0.1, 6, 200, 0.005, 0.02, 0.12);
  return run;
}

DistanceBoundResult BoundOf(const test_support::DipRun& run, long budget) {
  DistanceBoundOptions o;
  o.refine_budget = budget;
  ContinuousDistanceBound b(M545Model(), o);
  for (size_t i = 0; i < run.ticks.size(); ++i) {
    const TickState& t = run.ticks[i];
    b.Observe(t.t, t.q, t.qdot, t.f_applied, run.tick_d[i]);
  }
  return b.Finish();
}

// Every point of a body moves at most at |qdot_j| times the body's reach
// from dof j's axis: the columns of the hull vertices' Jacobians, at random
// configurations, on the M545 and on the small URDF arm (a continuous, a
// revolute and a prismatic joint, a fixed tool mount).
void ExpectReachBoundsJacobians(const model::RobotModel& model, uint64_t seed) {
  ContinuousDistanceBound bound(model, {});
  auto data = model.MakeData();
  std::mt19937_64 rng(seed);
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  Eigen::Matrix3Xd J(3, model.num_dofs());
  int checked = 0, moved = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(model.num_dofs());
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    model.SetState(q, Eigen::VectorXd::Zero(q.size()), data.get());
    for (int body = 0; body < model.num_bodies(); ++body)
      for (int dof = 0; dof < model.num_dofs(); ++dof) {
        const double reach = bound.CalcReach(q, body, dof);
        double worst = 0;
        for (const auto& piece : model.description().bodies[body].collision)
          for (const Eigen::Vector3d& v : piece.vertices()) {
            const Eigen::Vector3d p_W = model.CalcPointPosition(*data, body, v);
            model.CalcPointJacobian(*data, body, p_W, &J);
            worst = std::max(worst, J.col(dof).norm());
            ++checked;
          }
        moved += worst > 0;
        EXPECT_LE(worst, reach + 1e-9) << model.description().name << " seed " << seed
                                       << " trial " << trial << " body " << body << " dof " << dof;
      }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(moved, 0);
}

TEST(DistanceBound, ReachBoundsEveryVertexJacobianColumn) {
  ExpectReachBoundsJacobians(M545Model(), 11);
  model::RobotSource s;
  const std::string dir = APVERIFY_TEST_DATA_DIR "/urdf";
  s.path = dir + "/arm.urdf";
  s.srdf = dir + "/arm.srdf";
  s.package_paths = {dir + "/arm_pkg"};
  s.use_ros_package_path = false;
  const model::RobotModel arm(model::LoadRobot(s));
  ExpectReachBoundsJacobians(arm, 12);
}

// A run at 10 Hz with a dip of d* between two ticks: from the ticks alone
// the bound stays below the true minimum (and is no bound at all there);
// refined, it is positive, still below the true minimum, and its samples
// find the dip.
TEST(DistanceBound, ConstructedDipIsBoundedAndFoundByTheRefinement) {
  const model::RobotModel& model = M545Model();
  const uint64_t seed = 18;  // Dip()'s
  const test_support::DipRun& run = Dip();
  ASSERT_TRUE(run.found) << "seed " << seed;
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  const double exact_min =
      FastDistance(model, data.get(), &prox, run.q_run_min, geometry::Backend::kExact);
  const double truth = std::min(run.run_min, exact_min);
  const double ends = std::min(run.tick_d[run.k], run.tick_d[run.k + 1]);

  const DistanceBoundResult ticks = BoundOf(run, 0);
  EXPECT_LE(ticks.bound, truth) << "seed " << seed;
  EXPECT_LE(ticks.bound, 0) << "seed " << seed;  // 10 Hz: the ticks alone bound nothing
  EXPECT_EQ(ticks.status, DistanceBoundStatus::kInconclusive);
  EXPECT_EQ(ticks.samples, 0);

  const DistanceBoundResult refined = BoundOf(run, 100000);
  EXPECT_EQ(refined.status, DistanceBoundStatus::kPositive) << "seed " << seed;
  EXPECT_GT(refined.bound, 0);
  EXPECT_LE(refined.bound, truth) << "seed " << seed;
  EXPECT_GE(refined.refined_intervals, 1);
  EXPECT_GT(refined.samples, 0);
  EXPECT_LE(refined.samples, 100000);
  // The dip, found by the refinement's samples (never below the true minimum).
  EXPECT_LT(refined.sampled_min, ends - 0.004) << "seed " << seed;
  EXPECT_NEAR(refined.sampled_min, run.true_min, 2e-3) << "seed " << seed;
  EXPECT_GE(refined.sampled_min, run.run_min - 1e-6) << "seed " << seed;
  std::printf("dip (attempt %d): ticks %.4f m, true minimum %.4f m (exact %.4f); bound from the ticks %.4f m, "
              "refined %.4f m with %ld samples, sampled minimum %.4f m\n",
              run.attempts, ends, run.true_min, exact_min, ticks.bound, refined.bound, refined.samples,
              refined.sampled_min);
}

// A refinement budget too small to conclude leaves the bound inconclusive
// and says where.
TEST(DistanceBound, TooSmallABudgetIsInconclusiveAndLocated) {
  const test_support::DipRun& run = Dip();
  ASSERT_TRUE(run.found);
  const DistanceBoundResult r = BoundOf(run, 3);
  EXPECT_EQ(r.status, DistanceBoundStatus::kInconclusive);
  EXPECT_GE(r.inconclusive_intervals, 1);
  EXPECT_TRUE(std::isfinite(r.inconclusive_from) && std::isfinite(r.inconclusive_to));
  EXPECT_LT(r.inconclusive_from, r.inconclusive_to);
  EXPECT_LE(r.samples, 3);
}

// A non-finite tick is never passed over: nothing is bounded across it.
TEST(DistanceBound, NonFiniteTickLeavesNoBound) {
  const test_support::DipRun& run = Dip();
  ASSERT_TRUE(run.found);
  ContinuousDistanceBound b(M545Model(), {});
  for (size_t i = 0; i < run.ticks.size(); ++i) {
    const TickState& t = run.ticks[i];
    b.Observe(t.t, t.q, t.qdot, t.f_applied, i == 2 ? NAN : run.tick_d[i]);
  }
  const DistanceBoundResult r = b.Finish();
  EXPECT_EQ(r.status, DistanceBoundStatus::kInconclusive);
  EXPECT_TRUE(std::isnan(r.bound));
  EXPECT_EQ(r.non_finite_ticks, 1);
}

// A random AP+ run of the M545 on the fast plant: a random start, a random
// torque schedule about gravity compensation, 50 to 200 Hz.
Scenario RandomRun(std::mt19937_64* rng) {
  const model::RobotModel& m = M545Model();
  Scenario s;
  s.name = "random";
  s.model = std::shared_ptr<const model::RobotModel>(&m, [](const model::RobotModel*) {});
  const int n = m.num_dofs();
  const Eigen::VectorXd lo = m.lower_limits(), hi = m.upper_limits(), effort = m.effort_limits();
  s.q0.resize(n);
  s.qdot0.resize(n);
  for (int i = 0; i < n; ++i) {
    const double margin = 0.05 * (hi[i] - lo[i]);
    s.q0[i] = std::uniform_real_distribution<double>(lo[i] + margin, hi[i] - margin)(*rng);
    s.qdot0[i] = std::uniform_real_distribution<double>(-0.5, 0.5)(*rng);
  }
  auto data = m.MakeData();
  Eigen::VectorXd g;
  m.SetState(s.q0, s.qdot0, data.get());
  m.CalcGravityCompensation(*data, &g);
  std::vector<double> times = {0.0, 0.15, 0.3};
  std::vector<Eigen::VectorXd> torques;
  for (size_t k = 0; k < times.size(); ++k) {
    Eigen::VectorXd f(n);
    for (int i = 0; i < n; ++i)
      f[i] = g[i] + std::uniform_real_distribution<double>(-0.5, 0.5)(*rng) * effort[i];
    torques.push_back(f);
  }
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  s.controller.torque_schedule = Trajectory(times, torques, Interpolation::kLinear);
  s.method = Method::kApPlus;
  s.duration = 0.3;
  const double rates[] = {50, 100, 200};
  s.control_rate = rates[(*rng)() % 3];
  s.trace_rate = s.control_rate;
  s.integrator.type = IntegratorType::kEigenRkMerson;
  s.integrator.accuracy = 1e-6;
  s.integrator.max_step = 1e-3;
  return s;
}

// The bound (from the ticks alone, and refined) is never above the true
// minimum of d*: over 200 seeded random runs, against a resampling 10x finer
// than the ticks (each interval re-integrated from its tick's state under
// the held command by a fixed-step RK4), with the exact tier at the minimum.
TEST(DistanceBound, NeverAboveTheTrueMinimumOverRandomRuns) {
  const model::RobotModel& model = M545Model();
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  FastPlant fine(model, FastPlant::Method::kRk4, 1e-6, 1e-4);
  constexpr int kRuns = 200, kFiner = 10;
  int valid = 0, positive = 0, refined_positive = 0, made_positive = 0, open_at_stop = 0,
      contact = 0;
  long samples = 0, a3_checked = 0, a3_breached = 0, refine_a3_checks = 0, refine_a3_breaches = 0;
  double worst_slack = INFINITY;  // smallest truth - bound
  double a3_ratio = 0;  // largest |qddot_j| / (the ends' largest), away from the end stops
  Eigen::VectorXd acc_a, acc_b, acc;
  for (int seed = 1; seed <= kRuns; ++seed) {
    std::mt19937_64 rng(static_cast<uint64_t>(seed));
    const Scenario s = RandomRun(&rng);
    DistanceBoundOptions none, some;
    none.refine_budget = 0;
    some.refine_budget = 4000;
    ContinuousDistanceBound ticks_only(model, none), refined(model, some);
    std::vector<TickState> ticks;
    std::vector<double> tick_d;
    SimulationOptions so;
    so.record_trace = false;
    so.on_tick = [&](const TraceRow& row) {
      ticks_only.Observe(row);
      refined.Observe(row);
      ticks.push_back({row.t, row.q, row.qdot, row.f_applied});
      tick_d.push_back(row.diag.d_star);
    };
    const SimulationResult r = Simulate(s, so);
    if (!r.completed || r.left_joint_range) continue;
    ++valid;
    // The 10x finer resampling, the ticks included.
    double truth = INFINITY;
    Eigen::VectorXd q_truth;
    for (size_t k = 0; k < ticks.size(); ++k) {
      if (tick_d[k] < truth) truth = tick_d[k], q_truth = ticks[k].q;
      if (k + 1 == ticks.size()) break;
      // Assumption A3 measured on the fine samples, where no end stop acts.
      const TickState &ta = ticks[k], &tb = ticks[k + 1];
      const double h = tb.t - ta.t;
      fine.CalcAcceleration(ta.q, ta.qdot, ta.f_applied, &acc_a);
      fine.CalcAcceleration(tb.q, tb.qdot, ta.f_applied, &acc_b);
      const bool stops = model.CalcRangeExcursion(ta.q) > 0 || model.CalcRangeExcursion(tb.q) > 0;
      fine.Reset(ta.t, ta.q, ta.qdot);
      for (int i = 1; i < kFiner; ++i) {
        ASSERT_TRUE(fine.AdvanceTo(ta.t + h * i / kFiner, ta.f_applied)) << "seed " << seed;
        const double d = FastDistance(model, data.get(), &prox, fine.q());
        if (d < truth) truth = d, q_truth = fine.q();
        if (stops || model.CalcRangeExcursion(fine.q()) > 0) continue;
        const Eigen::VectorXd q_i = fine.q(), v_i = fine.qdot();
        fine.CalcAcceleration(q_i, v_i, ta.f_applied, &acc);
        for (int j = 0; j < acc.size(); ++j) {
          const double ends = std::max({std::abs(acc_a[j]), std::abs(acc_b[j]),
                                        std::abs(tb.qdot[j] - ta.qdot[j]) / h});
          ++a3_checked;
          a3_breached += std::abs(acc[j]) > DistanceBoundOptions{}.acceleration_margin * ends;
          if (ends > 1e-6) a3_ratio = std::max(a3_ratio, std::abs(acc[j]) / ends);
        }
      }
    }
    const double exact = FastDistance(model, data.get(), &prox, q_truth, geometry::Backend::kExact);
    const DistanceBoundResult a = ticks_only.Finish(), b = refined.Finish();
    EXPECT_LE(a.bound, truth) << "seed " << seed;
    EXPECT_LE(a.bound, exact) << "seed " << seed;
    EXPECT_LE(b.bound, truth) << "seed " << seed;
    EXPECT_LE(b.bound, exact) << "seed " << seed;
    EXPECT_GE(b.bound, a.bound) << "seed " << seed;  // refining never loosens it
    worst_slack = std::min(worst_slack, std::min(truth, exact) - b.bound);
    positive += a.bound > 0;
    refined_positive += b.bound > 0;
    made_positive += a.bound <= 0 && b.bound > 0;
    open_at_stop += !(b.bound > 0) && b.sampled_min > 0 && r.stop_ticks > 0;
    contact += b.status == DistanceBoundStatus::kViolation;
    samples += b.samples;
    refine_a3_checks += b.a3_checks;
    refine_a3_breaches += b.a3_breaches;
  }
  EXPECT_GE(valid, 190);
  std::printf("assumption A3 (kappa %g) at the fine samples away from the end stops: breached at "
              "%ld of %ld (joint, sample) checks; the largest |qddot| / the ends' largest %.3g; "
              "the refinement's own checks: %ld of %ld\n",
              DistanceBoundOptions{}.acceleration_margin, a3_breached, a3_checked, a3_ratio,
              refine_a3_breaches, refine_a3_checks);
  std::printf("%d valid runs of %d: bound > 0 from the ticks alone in %d, refined in %d (%d made "
              "positive by the refinement, %ld samples); a sample at d* <= 0 (contact) in %d; "
              "inconclusive at an end stop in %d; smallest true minimum - bound %.3g m\n",
              valid, kRuns, positive, refined_positive, made_positive, samples, contact,
              open_at_stop, worst_slack);
}

// On the shipped scenarios of the default certification (its suite and the
// AP+ runs of the experiments' scenarios), as shipped, the bound is
// positive; its gap to the sampled minimum is printed.
TEST(DistanceBound, PositiveOnTheShippedScenarios) {
  const std::string dir = APVERIFY_SCENARIO_DIR;
  for (const char* file : {"m545_task_pd.yaml", "m545_joint_pd.yaml", "m545_torque_schedule.yaml",
                           "m545_overspeed.yaml", "exp1_full_force.yaml",
                           "exp2_narrow_passage.yaml", "exp3_scratching.yaml"}) {
    Scenario s = LoadScenario(dir + "/" + file);
    s.method = Method::kApPlus;
    ContinuousDistanceBound bound(*s.model, {});
    SimulationOptions so;
    so.record_trace = false;
    so.on_tick = [&](const TraceRow& row) { bound.Observe(row); };
    const SimulationResult r = Simulate(s, so);
    ASSERT_TRUE(r.completed) << file;
    const DistanceBoundResult b = bound.Finish();
    EXPECT_EQ(b.status, DistanceBoundStatus::kPositive) << file;
    EXPECT_GT(b.bound, 0) << file;
    EXPECT_LE(b.bound, b.sampled_min) << file;
    std::printf("%-28s sampled min %.5f m, bound from the ticks %.5f m, bound %.5f m, gap %.2e m, "
                "%ld of %ld intervals refined, %ld samples\n",
                file, b.sampled_min, b.bound_ticks, b.bound, b.sampled_min - b.bound,
                b.refined_intervals, b.intervals, b.samples);
  }
}

// The status names round-trip, and an unknown one is refused.
TEST(DistanceBound, StatusNamesRoundTrip) {
  for (const DistanceBoundStatus v :
       {DistanceBoundStatus::kNotComputed, DistanceBoundStatus::kPositive,
        DistanceBoundStatus::kInconclusive, DistanceBoundStatus::kViolation}) {
    DistanceBoundStatus back = DistanceBoundStatus::kNotComputed;
    EXPECT_TRUE(ParseDistanceBoundStatus(ToString(v), &back)) << ToString(v);
    EXPECT_EQ(back, v);
  }
  DistanceBoundStatus s = DistanceBoundStatus::kPositive;
  EXPECT_FALSE(ParseDistanceBoundStatus("proven", &s));
  EXPECT_EQ(s, DistanceBoundStatus::kPositive);
}

// A continuous-control run holds no command between its observations: its
// evidence is "sampled only" (not computed), never a bound.
TEST(DistanceBound, ContinuousControlIsNotBounded) {
  Scenario s = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/m545_torque_schedule.yaml");
  s.control_rate = 0;
  s.duration = 0.05;
  internal::RunWatch watch(s.method, s.params, {}, s.name, s.duration, *s.model, nullptr);
  SimulationOptions so;
  so.record_trace = false;
  so.on_tick = [&](const TraceRow& row) { watch.Observe(row); };
  const SimulationResult r = Simulate(s, so);
  ASSERT_TRUE(r.completed);
  const RunEvidence e = internal::MakeRun("scenario", s.name, s, r, watch, *s.model, {}, true);
  EXPECT_EQ(e.distance_bound_status, DistanceBoundStatus::kNotComputed);
  EXPECT_TRUE(std::isnan(e.distance_bound));
  EXPECT_FALSE(e.refined);
  EXPECT_EQ(e.min_distance, r.min_distance);
}

}  // namespace
}  // namespace apverify::analysis
