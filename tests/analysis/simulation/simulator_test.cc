// Closed-loop simulation of the M545: the plant, sampling, saturation, and
// the AP+ guarantee over seeded random nominal torque schedules.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "analysis/simulation/plant.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"
#include "tests/support/sanitizers.h"

namespace apverify::analysis {
namespace {

const model::RobotDescription& M545() {
  static const model::RobotDescription d = model::LoadRobotDescription(model::BuiltinRobotPath());
  return d;
}

Scenario BaseScenario() {
  Scenario s;
  s.name = "test";
  s.model = std::make_shared<const model::RobotModel>(M545());
  s.q0 = (Eigen::VectorXd(5) << 0.0, 0.5, -0.5, 0.5, -0.8).finished();
  s.qdot0 = Eigen::VectorXd::Zero(5);
  s.duration = 2.0;
  s.control_rate = 1000;
  s.trace_rate = 100;
  return s;
}

Scenario JointPdScenario(const Eigen::VectorXd& target) {
  Scenario s = BaseScenario();
  s.controller.type = ControllerSpec::Type::kJointPd;
  auto& pd = s.controller.joint_pd;
  pd.reference = Trajectory({0.0}, {target}, Interpolation::kConstant);
  pd.kp = (Eigen::VectorXd(5) << 2e5, 8e5, 4e5, 2e5, 1e5).finished();
  pd.kd = (Eigen::VectorXd(5) << 1e5, 3e5, 1.5e5, 6e4, 3e4).finished();
  s.method = Method::kNone;
  return s;
}

// Joint PD with gravity compensation brings the arm to a joint target, in
// sampled (1 kHz, zero-order hold) and continuous control alike.
TEST(Simulator, JointPdReachesTargetSampledAndContinuous) {
  const Eigen::VectorXd target = (Eigen::VectorXd(5) << 0.2, 0.6, -0.3, 0.8, -0.5).finished();
  for (double rate : {1000.0, 0.0}) {
    Scenario s = JointPdScenario(target);
    s.control_rate = rate;
    s.duration = 4.0;
    const SimulationResult r = Simulate(s);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_NEAR(r.sim_time_s, 4.0, 1e-9);
    ASSERT_FALSE(r.trace.empty());
    const Eigen::VectorXd q_end = r.trace.back().q;
    EXPECT_LE((q_end - target).norm(), 5e-3) << "rate " << rate << " q_end " << q_end.transpose();
    EXPECT_FALSE(r.collided);
    EXPECT_NEAR(r.trace.back().t, 4.0, 1e-9);
    // The trace has a row every 10 ms.
    EXPECT_NEAR(r.trace[1].t - r.trace[0].t, 0.01, 1e-9);
  }
}

// On the Simbody plant at 1 kHz with max_step 1 ms, restarting RK-Merson
// after each zero-order-hold update costs nothing extra: one step and one
// attempt per tick, five realizations each (the integrator's work is
// reported in the result).
TEST(Simulator, SimbodyTakesOneStepPerTick) {
  const Eigen::VectorXd target = (Eigen::VectorXd(5) << 0.2, 0.6, -0.3, 0.8, -0.5).finished();
  Scenario s = JointPdScenario(target);
  s.duration = 0.5;
  s.integrator.max_step = 1e-3;
  const SimulationResult r = Simulate(s);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_EQ(r.ticks, 501);
  EXPECT_EQ(r.integrator_steps, 500);
  EXPECT_EQ(r.integrator_attempts, 500);
  EXPECT_LE(r.dynamics_evaluations, 5 * 500 + 5);
  EXPECT_GE(r.dynamics_evaluations, 5 * 500);
}

// Forces beyond the actuator limits are saturated in the plant and reported.
TEST(Simulator, SaturationIsRecorded) {
  Scenario s = BaseScenario();
  s.method = Method::kNone;
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  const Eigen::VectorXd f = (Eigen::VectorXd(5) << 2e5, 0, 0, 0, 0).finished();  // > 80 kNm
  s.controller.torque_schedule = Trajectory({0.0}, {f}, Interpolation::kConstant);
  s.duration = 0.2;
  const SimulationResult r = Simulate(s);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_TRUE(r.saturated);
  EXPECT_GT(r.saturated_ticks, 100);
  EXPECT_NEAR(r.max_saturation_ratio, 2e5 / 80000.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.trace.back().f_applied[0], 80000.0);
}

// With f_o = 0 and E_A above E_A,max, AP+ makes E_A fall monotonically (the
// dissipation argument of the transitional law) and keeps f_o^L = 0.
TEST(Simulator, EnergyFallsAboveEmaxWithZeroNominal) {
  Scenario s = BaseScenario();
  s.method = Method::kApPlus;
  s.control_rate = 0;
  s.duration = 1.5;
  s.trace_rate = 200;
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  s.controller.torque_schedule =
      Trajectory({0.0}, {Eigen::VectorXd::Zero(5)}, Interpolation::kConstant);
  s.qdot0 = (Eigen::VectorXd(5) << 1.2, 0.0, 0.0, 0.0, 0.0).finished();
  const SimulationResult r = Simulate(s);
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_GT(r.trace.front().diag.E_A, s.params.ap_plus.E_A_max) << "start above E_A,max";
  int above = 0;
  for (size_t k = 1; k < r.trace.size(); ++k) {
    const auto& prev = r.trace[k - 1].diag;
    const auto& cur = r.trace[k].diag;
    if (prev.E_A <= s.params.ap_plus.E_A_max) break;
    ++above;
    EXPECT_LT(cur.E_A, prev.E_A) << "t = " << r.trace[k].t;
    EXPECT_EQ(prev.f_o_L_norm, 0.0) << "t = " << r.trace[k - 1].t;
  }
  EXPECT_GE(above, 5);
}

// Random bounded torque schedules that push the shovel down and around
// toward the undercarriage: K control points per joint, piecewise linear.
Trajectory RandomAttack(std::mt19937_64& rng, const model::RobotModel& model, double duration) {
  const int K = 5;
  std::vector<double> times;
  std::vector<Eigen::VectorXd> values;
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::VectorXd effort = model.effort_limits();
  for (int k = 0; k < K; ++k) {
    times.push_back(duration * k / (K - 1));
    Eigen::VectorXd f(5);
    f[0] = 0.5 * effort[0] * u(rng);                  // turn toward either side
    f[1] = 0.25 * effort[1] * (u(rng) - 0.6);         // mostly lower the boom
    f[2] = 0.3 * effort[2] * u(rng);
    f[3] = 0.3 * effort[3] * (u(rng) + 0.5);          // mostly extend the telescope
    f[4] = 0.3 * effort[4] * u(rng);
    values.push_back(f);
  }
  return Trajectory(times, values, Interpolation::kLinear);
}

// Over 50 seeded random nominal torque schedules that drive toward
// collisions (and into the end stops), AP+ at 1 kHz keeps E_A < V_c_hat and
// d* > 0 whenever its forces stay within the actuator limits; AP collides on
// some of them. Continuous control is not used here: pressed into an end stop
// by a nominal command above f_max, eq. (28)'s nu jumps from 1 to
// f_max / |f'_o| at E_A = E_A,trans and the continuous-time closed loop slides
// along that surface, which an error-controlled integrator only crawls along.
TEST(Simulator, ApPlusGuaranteeOverRandomSchedules) {
  const uint64_t master_seed = 2026;
  const model::RobotModel model(M545());
  int ap_collisions = 0, ap_plus_checked = 0, ap_plus_saturated = 0, numerical = 0, stopped = 0;
  for (int run = 0; run < 50; ++run) {
    std::mt19937_64 rng(master_seed + run);
    Scenario s = BaseScenario();
    s.duration = 3.0;
    s.control_rate = 1000;
    s.trace_rate = 50;
    // The scenario's accuracy (1e-6) is kept: the energy margin (6800 J
    // against 8000 J) dwarfs the integration error at that accuracy.
    s.controller.type = ControllerSpec::Type::kTorqueSchedule;
    s.controller.torque_schedule = RandomAttack(rng, model, s.duration);
    s.method = Method::kApPlus;
    SimulationOptions opts;
    // Under ASan a run took 5 s to over 8 s (on a shared core): its limit scales.
    opts.max_wall_s = 8 * test::kWallTimeScale;
    const SimulationResult plus = Simulate(s, opts);
    if (!plus.completed) {
      ++numerical;
      std::printf("seed %llu: AP+ run not completed: %s\n",
                  static_cast<unsigned long long>(master_seed + run), plus.failure.c_str());
      continue;
    }
    EXPECT_LE(plus.max_range_excursion, model::kJointRangeTolerance)
        << "seed " << master_seed + run << ": the end stops hold the joints in range";
    stopped += plus.stop_ticks > 0;
    if (plus.saturated) {
      ++ap_plus_saturated;
    } else {
      ++ap_plus_checked;
      EXPECT_LT(plus.max_energy, plus.energy_bound) << "seed " << master_seed + run;
      EXPECT_GT(plus.min_distance, 0.0) << "seed " << master_seed + run;
    }
    s.method = Method::kAp;
    const SimulationResult ap = Simulate(s, opts);
    std::fprintf(stderr, "seed %llu: AP+ %.2f s wall, AP %.2f s wall\n",
                 static_cast<unsigned long long>(master_seed + run), plus.wall_time_s,
                 ap.wall_time_s);
    ap_collisions += ap.collided;
  }
  EXPECT_GE(ap_plus_checked, 45) << ap_plus_saturated << " AP+ runs saturated, " << numerical
                                  << " not completed";
  EXPECT_GE(ap_collisions, 1);
  EXPECT_GE(stopped, 1) << "some attacks reach an end stop";
  std::printf("AP+ runs checked %d (saturated %d, not completed %d, %d in a stop), "
              "AP collisions %d of 50\n",
              ap_plus_checked, ap_plus_saturated, numerical, stopped, ap_collisions);
}

}  // namespace
}  // namespace apverify::analysis

namespace apverify::analysis {
namespace {

// The fast plant's first stage from the caller's M, g and c (the control
// tick's, solved as they are) follows a plant that runs the recursive
// algorithms for every stage to round-off, and a rejected attempt's first
// stage kept for the next attempt saves one evaluation in five. The turn is
// driven into its end stop (the stiff stop makes Merson reject steps) and
// back.
TEST(FastPlantReuse, FirstStageFromTheTickIsTheSameToRoundOff) {
  const Scenario s = BaseScenario();
  const model::RobotModel& model = *s.model;
  const int n = model.num_dofs();
  FastPlant plain(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
  FastPlant reuse(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
  const Eigen::VectorXd q0 = (Eigen::VectorXd(5) << 2.9, 0.5, -0.2, 0.3, -0.6).finished();
  plain.Reset(0, q0, Eigen::VectorXd::Zero(n));
  reuse.Reset(0, q0, Eigen::VectorXd::Zero(n));
  auto data = model.MakeData();
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n), c(n), f(n);
  double worst_q = 0, worst_v = 0;
  for (int k = 1; k <= 1500; ++k) {
    Eigen::VectorXd q = reuse.q(), qdot = reuse.qdot();
    model.SetState(q, qdot, data.get());
    model.CalcDynamicsTerms(*data, &M, &g, &c);
    f = g;
    f[0] += k < 800 ? 8e4 : -8e4;
    const FastPlant::StateTerms terms{&q, &qdot, &M, &g, &c};
    ASSERT_TRUE(plain.AdvanceTo(1e-3 * k, f)) << plain.failure();
    ASSERT_TRUE(reuse.AdvanceTo(1e-3 * k, f, &terms)) << reuse.failure();
    for (int i = 0; i < n; ++i) {
      worst_q = std::max(worst_q, std::abs(plain.q()[i] - reuse.q()[i]));
      worst_v = std::max(worst_v, std::abs(plain.qdot()[i] - reuse.qdot()[i]));
    }
  }
  std::printf("first stage from the tick's M, g, c vs the recursive algorithms over 1.5 s: largest "
              "|dq| %.2e, |dqdot| %.2e\n", worst_q, worst_v);
  EXPECT_LT(worst_q, 1e-11);
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_EQ(plain.num_steps_attempted(), reuse.num_steps_attempted());
  EXPECT_GT(plain.num_steps_attempted(), plain.num_steps_taken()) << "no rejected step";
  // 5 evaluations per attempt without reuse; one fewer per rejected attempt.
  EXPECT_EQ(plain.num_evaluations(),
            5 * plain.num_steps_attempted() - (plain.num_steps_attempted() - plain.num_steps_taken()));
  // The solve of the first stage still counts; M, g and c are what is saved.
  EXPECT_EQ(reuse.num_evaluations(), plain.num_evaluations());
  {
    // The terms are used: a deliberately wrong M at the right state shows.
    FastPlant p(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
    p.Reset(0, q0, Eigen::VectorXd::Zero(n));
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    model.SetState(q0, zero, data.get());
    model.CalcDynamicsTerms(*data, &M, &g, &c);
    const Eigen::MatrixXd M2 = 2 * M;
    const FastPlant::StateTerms doubled{&q0, &zero, &M2, &g, &c};
    FastPlant ref(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
    ref.Reset(0, q0, zero);
    ASSERT_TRUE(ref.AdvanceTo(1e-3, f));
    ASSERT_TRUE(p.AdvanceTo(1e-3, f, &doubled));
    EXPECT_NE(ref.qdot(), p.qdot());
  }
  {
    // With the tick's model data too, the stages' angle reference comes from
    // it (no sincos): the same run bit for bit, rejected steps included.
    FastPlant with(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
    FastPlant without(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
    with.Reset(0, q0, Eigen::VectorXd::Zero(n));
    without.Reset(0, q0, Eigen::VectorXd::Zero(n));
    for (int k = 1; k <= 1500; ++k) {
      const Eigen::VectorXd q = with.q(), qdot = with.qdot();
      model.SetState(q, qdot, data.get());
      model.CalcDynamicsTerms(*data, &M, &g, &c);
      f = g;
      f[0] += k < 800 ? 8e4 : -8e4;
      const FastPlant::StateTerms plain_terms{&q, &qdot, &M, &g, &c};
      const FastPlant::StateTerms data_terms{&q, &qdot, &M, &g, &c, data.get()};
      ASSERT_TRUE(without.AdvanceTo(1e-3 * k, f, &plain_terms)) << without.failure();
      ASSERT_TRUE(with.AdvanceTo(1e-3 * k, f, &data_terms)) << with.failure();
      ASSERT_EQ(with.q(), without.q()) << "tick " << k;
      ASSERT_EQ(with.qdot(), without.qdot()) << "tick " << k;
    }
    EXPECT_GT(with.num_steps_attempted(), with.num_steps_taken()) << "no rejected step";
    // Data at another state is not taken: the same bits as without it, tick
    // after tick (its angles as the reference would move the last bits of
    // some sines: the angle addition from 0.03 rad away is within an ulp).
    FastPlant other(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
    FastPlant none(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
    other.Reset(0, q0, Eigen::VectorXd::Zero(n));
    none.Reset(0, q0, Eigen::VectorXd::Zero(n));
    auto elsewhere = model.MakeData();
    const FastPlant::StateTerms stale{nullptr, nullptr, nullptr, nullptr, nullptr,
                                      elsewhere.get()};
    for (int k = 1; k <= 300; ++k) {
      model.SetState(none.q() + Eigen::VectorXd::Constant(n, 0.03), Eigen::VectorXd::Zero(n),
                     elsewhere.get());
      ASSERT_TRUE(other.AdvanceTo(1e-3 * k, f, &stale));
      ASSERT_TRUE(none.AdvanceTo(1e-3 * k, f));
      ASSERT_EQ(std::memcmp(other.qdot().data(), none.qdot().data(), sizeof(double) * n), 0)
          << "tick " << k;
    }
  }
  // Terms of another state are not used.
  const Eigen::VectorXd other = reuse.q() + Eigen::VectorXd::Constant(n, 1e-3);
  const FastPlant::StateTerms wrong{&other, &reuse.qdot(), &M, &g, &c};
  FastPlant a(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3), b(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
  a.Reset(0, q0, Eigen::VectorXd::Zero(n));
  b.Reset(0, q0, Eigen::VectorXd::Zero(n));
  ASSERT_TRUE(a.AdvanceTo(1e-3, f));
  ASSERT_TRUE(b.AdvanceTo(1e-3, f, &wrong));
  EXPECT_EQ(a.q(), b.q());
  EXPECT_EQ(a.num_evaluations(), b.num_evaluations());
}

}  // namespace
}  // namespace apverify::analysis
