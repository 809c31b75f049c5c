// The fast plant (analysis/plant.h): its equation of motion against a
// hand-computed pendulum and against Simbody, the order of its integrators,
// the energy balance of passive runs, and closed-loop runs cross-checked
// against the Simbody plant (trajectories, d*, E_A, saturation).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "analysis/simulation/plant.h"
#include "analysis/simulation/simulator.h"
#include "model/simbody_plant.h"
#include "model/yaml_reader.h"
#include "tests/support/counting_allocator.h"

namespace apverify::analysis {
namespace {

const model::RobotDescription& M545() {
  static const model::RobotDescription d = model::LoadRobotDescription(model::BuiltinRobotPath());
  return d;
}

// A pendulum: a link of mass 2 kg with its centre of mass 0.5 m out along x,
// Iyy = 0.2 kg m^2 about it, on a revolute joint about y with damping 1.
const char* kPendulum = R"(name: pendulum
gravity: [0, 0, -9.81]
bodies:
  - name: base
    mass: 10
    com: [0, 0, 0]
    inertia: {ixx: 1, iyy: 1, izz: 1}
    collision:
      - box: {size: [0.2, 0.2, 0.2]}
  - name: link
    mass: 2
    com: [0.5, 0, 0]
    inertia: {ixx: 0.1, iyy: 0.2, izz: 0.2}
    collision:
      - box: {size: [1, 0.1, 0.1]}
        xyz: [0.5, 0, 0]
joints:
  - name: swing
    type: revolute
    parent: base
    child: link
    xyz: [0, 0, 0]
    axis: [0, 1, 0]
    lower: -3
    upper: 3
    effort: 100
    damping: 1
)";

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

// The plant's equation of motion M qddot + c + g = f - D qdot on the
// pendulum, by hand: rotating by q about y takes the centre of mass to
// (l cos q, 0, -l sin q), so V_g = -m g l sin q, g(q) = -m g l cos q, c = 0,
// and qddot = (f + m g l cos q - d qdot) / (Iyy + m l^2).
TEST(FastPlant, PendulumAccelerationByHand) {
  const model::RobotModel model(
      model::ParseRobotDescription("pendulum.yaml", kPendulum));
  ASSERT_EQ(model.num_dofs(), 1);
  FastPlant plant(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
  Eigen::VectorXd qddot(1);
  for (double q : {0.0, 0.3, -1.2}) {
    for (double qdot : {0.0, 0.7}) {
      const double f = 2.0, m = 2.0, l = 0.5, I = 0.2 + m * l * l, d = 1.0;
      plant.CalcAcceleration(Vec({q}), Vec({qdot}), Vec({f}), &qddot);
      EXPECT_NEAR(qddot[0], (f + m * 9.81 * l * std::cos(q) - d * qdot) / I, 1e-12)
          << "q " << q << " qdot " << qdot;
    }
  }
  // At q = 0.3, qdot = 0.7, f = 2: (2 + 9.81 cos 0.3 - 0.7) / 0.7 = 15.2455 rad/s^2.
  plant.CalcAcceleration(Vec({0.3}), Vec({0.7}), Vec({2.0}), &qddot);
  EXPECT_NEAR(qddot[0], 15.2455, 1e-4);
}

// On the M545 the fast plant's qddot equals Simbody's (realized through
// Acceleration with the same actuator forces and joint dampers) at random
// states and forces.
TEST(FastPlant, AccelerationMatchesSimbodyOnM545) {
  const model::RobotModel model(M545());
  const int n = model.num_dofs();
  FastPlant plant(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
  model::SimbodyPlant simbody(model, model::SimbodyIntegrator::kRkMerson, 1e-6, 1e-3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd q(n), v(n), f(n), qddot(n), ref(n);
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < n; ++i) {
      const auto& dof = model.dofs()[i];
      q[i] = dof.lower + (dof.upper - dof.lower) * (u(rng) + 1) / 2;
      v[i] = 0.8 * u(rng);
      f[i] = 0.5 * dof.effort * u(rng);
    }
    simbody.CalcAcceleration(q, v, f, &ref);
    plant.CalcAcceleration(q, v, f, &qddot);
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(qddot[i], ref[i], 1e-9 * (1 + std::abs(ref[i]))) << "state " << k << " dof " << i;
  }
}

// Passive pendulum without damping, integrated over 2 s with step h and h/2:
// the error against a tight error-controlled reference falls 16x (RK4,
// fourth order); Merson's error control holds the error near its accuracy.
TEST(FastPlant, Rk4IsFourthOrderAndMersonMeetsItsAccuracy) {
  model::RobotDescription d = model::ParseRobotDescription("pendulum.yaml", kPendulum);
  d.joints[0].damping = 0;
  const model::RobotModel model(d);
  const Eigen::VectorXd q0 = Vec({0.4}), v0 = Vec({0.0}), f = Vec({0.0});
  const auto run = [&](FastPlant::Method method, double accuracy, double h) {
    FastPlant p(model, method, accuracy, h);
    p.Reset(0, q0, v0);
    for (int k = 1; k <= 20; ++k) EXPECT_TRUE(p.AdvanceTo(0.1 * k, f)) << p.failure();
    return p.q()[0];
  };
  const double ref = run(FastPlant::Method::kRkMerson, 1e-13, 1e-3);
  const double e1 = std::abs(run(FastPlant::Method::kRk4, 1e-6, 0.02) - ref);
  const double e2 = std::abs(run(FastPlant::Method::kRk4, 1e-6, 0.01) - ref);
  EXPECT_GT(e1, 1e-9);
  EXPECT_NEAR(e1 / e2, 16.0, 3.0) << e1 << " " << e2;
  for (double acc : {1e-4, 1e-6, 1e-8}) {
    const double e = std::abs(run(FastPlant::Method::kRkMerson, acc, 0) - ref);
    EXPECT_LT(e, 50 * acc) << "accuracy " << acc;
  }
}

// A passive M545 run (f = 0, the arm falls and swings under gravity, into its
// end stops) keeps its energy balance: without damping (joint dampers and the
// stops' dissipation off) T + V_g + V_stop stays constant to 1e-6 of the
// kinetic energy reached, V_stop = sum k x^2 / 2 over the stops' penetration x;
// with dampers the energy lost equals the dissipated integral of qdot^T D qdot
// plus the power of the stops' dissipative part -(f_stop + k x) qdot.
TEST(FastPlant, PassiveEnergyBalanceOnM545) {
  const Eigen::VectorXd q0 = Vec({0.0, 0.5, -0.5, 0.5, -0.8});
  for (bool damped : {false, true}) {
    model::RobotDescription d = M545();
    if (!damped) {
      for (auto& j : d.joints) {
        j.damping = 0;
        j.stop_dissipation = 0.0;
      }
    }
    const model::RobotModel model(d);
    const int n = model.num_dofs();
    auto data = model.MakeData();
    const auto penetration = [&](int i, double q) {
      const model::Dof& dof = model.dofs()[i];
      return q > dof.upper ? q - dof.upper : q < dof.lower ? q - dof.lower : 0.0;
    };
    const auto energy = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
      model.SetState(q, v, data.get());
      double e = model.CalcKineticEnergy(*data) + model.CalcGravityPotential(*data);
      for (int i = 0; i < n; ++i) {
        const double x = penetration(i, q[i]);
        e += 0.5 * model.dofs()[i].stop_stiffness * x * x;
      }
      return e;
    };
    const auto dissipated_power = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
      double p = 0;
      for (int i = 0; i < n; ++i) {
        const double k = model.dofs()[i].stop_stiffness;
        const double f_stop = model.CalcStopForce(i, q[i], v[i]);
        p += model.dofs()[i].damping * v[i] * v[i] - (f_stop + k * penetration(i, q[i])) * v[i];
      }
      return p;
    };
    FastPlant plant(model, FastPlant::Method::kRkMerson, 1e-9, 1e-3);
    plant.Reset(0, q0, Eigen::VectorXd::Zero(n));
    const Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
    const double E0 = energy(plant.q(), plant.qdot());
    double dissipated = 0, max_T = 0, worst = 0, max_x = 0;
    double p_prev = 0;  // dissipated power at the last sample
    const double dt = 2e-5;  // the stops' dissipation is integrated by trapezoids
    for (int k = 1; k <= 150000; ++k) {  // 3 s
      ASSERT_TRUE(plant.AdvanceTo(k * dt, f)) << plant.failure();
      const Eigen::VectorXd& v = plant.qdot();
      const double p = dissipated_power(plant.q(), v);
      dissipated += 0.5 * (p + p_prev) * dt;
      p_prev = p;
      model.SetState(plant.q(), v, data.get());
      max_T = std::max(max_T, model.CalcKineticEnergy(*data));
      for (int i = 0; i < n; ++i) max_x = std::max(max_x, std::abs(penetration(i, plant.q()[i])));
      worst = std::max(worst, std::abs(energy(plant.q(), v) + dissipated - E0));
    }
    EXPECT_GT(max_x, 0.0) << "the run should reach an end stop";
    ASSERT_GT(max_T, 1e3) << "the arm moves";
    if (damped) {
      ASSERT_GT(dissipated, 1e2);
    }
    EXPECT_LT(worst, (damped ? 1e-4 : 1e-6) * max_T)
        << (damped ? "damped" : "undamped") << ": max T " << max_T << " J, dissipated "
        << dissipated << " J";
  }
}

// The Merson step factor, 0.9 (acc/err)^(1/4) within [0.1, 5], at error
// norms from 1e-20 to 1e4 times the accuracy (log-uniform), against the
// formula written out here; its shortcut below acc/1000 included. By hand:
// err = acc/16 gives 0.9 * 2 = 1.8.
TEST(FastPlant, StepFactorIsTheClampedFourthRoot) {
  EXPECT_DOUBLE_EQ(FastPlant::StepFactor(1e-6 / 16, 1e-6), 1.8);
  EXPECT_EQ(FastPlant::StepFactor(0, 1e-6), 5.0);
  EXPECT_EQ(FastPlant::StepFactor(1e-2, 1e-6), 0.1);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-20, 4), acc_exponent(-10, -2);
  int shortcut = 0;
  for (int k = 0; k < 200000; ++k) {
    const double acc = std::pow(10.0, acc_exponent(rng));
    const double err = acc * std::pow(10.0, exponent(rng));
    const double full = std::min(5.0, std::max(0.1, 0.9 * std::pow(acc / err, 0.25)));
    ASSERT_EQ(FastPlant::StepFactor(err, acc), full) << "err " << err << ", accuracy " << acc;
    shortcut += err < 1e-3 * acc;
  }
  EXPECT_GT(shortcut, 100000);  // the shortcut was taken, and agreed
}

// Bad use is reported: forces that are not finite fail the step (the state
// stays at the last good one), a step backwards in time throws.
TEST(FastPlant, BadInputIsReported) {
  const model::RobotModel model(model::ParseRobotDescription("pendulum.yaml", kPendulum));
  FastPlant plant(model, FastPlant::Method::kRkMerson, 1e-6, 1e-3);
  plant.Reset(0, Vec({0.3}), Vec({0.0}));
  ASSERT_TRUE(plant.AdvanceTo(0.01, Vec({0.0})));
  EXPECT_FALSE(plant.AdvanceTo(0.02, Vec({NAN})));
  EXPECT_NE(plant.failure().find("not finite"), std::string::npos) << plant.failure();
  EXPECT_DOUBLE_EQ(plant.time(), 0.01);
  EXPECT_TRUE(plant.q().allFinite());
  EXPECT_THROW(plant.AdvanceTo(0.005, Vec({0.0})), std::invalid_argument);
  EXPECT_THROW(FastPlant(model, FastPlant::Method::kRk4, 0.0, 1e-3), std::invalid_argument);
  EXPECT_THROW(plant.Reset(0, Vec({0.3, 0.1}), Vec({0.0})), std::invalid_argument);
}

// Once built, integrating allocates nothing.
TEST(FastPlant, AdvanceAllocatesNothing) {
  const model::RobotModel model(M545());
  for (FastPlant::Method method : {FastPlant::Method::kRkMerson, FastPlant::Method::kRk4}) {
    FastPlant plant(model, method, 1e-6, 1e-3);
    plant.Reset(0, Vec({0.0, 0.5, -0.5, 0.5, -0.8}), Eigen::VectorXd::Zero(5));
    const Eigen::VectorXd f = Vec({1e3, 2e4, -5e3, 1e3, 0});
    ASSERT_TRUE(plant.AdvanceTo(1e-3, f));
    bool ok = true;
    const long allocations = apverify::testing::CountAllocations([&] {
      for (int k = 2; k <= 200; ++k) ok = ok && plant.AdvanceTo(1e-3 * k, f);
    });
    EXPECT_TRUE(ok) << plant.failure();
    EXPECT_EQ(allocations, 0);
  }
}

Scenario TaskScenario(Method method, double duration) {
  Scenario s;
  s.name = "cross-check";
  s.model = std::make_shared<const model::RobotModel>(M545());
  s.q0 = Vec({0.0, 0.5, -0.2, 0.3, -0.6});
  s.qdot0 = Eigen::VectorXd::Zero(5);
  s.method = method;
  s.duration = duration;
  s.control_rate = 1000;
  s.trace_rate = 100;
  s.integrator.accuracy = 1e-6;
  s.integrator.max_step = 1e-3;
  s.controller.type = ControllerSpec::Type::kTaskPd;
  auto& t = s.controller.task_pd;
  t.body = s.robot().FindBody("shovel");
  t.p_B = Eigen::Vector3d(0.35, -0.3, 0);
  // The shovel swings down and sideways toward the front-left wheel.
  t.reference = Trajectory({0.0, 2.0},
                           {Eigen::Vector3d(4.53, -0.28, 0.0), Eigen::Vector3d(3.2, 1.4, -0.2)},
                           Interpolation::kPchip);
  return s;
}

struct Deviation {
  double q{0}, qdot{0}, d_star{0}, E_A{0};
};

// Largest differences of two traces sampled at the same times.
Deviation Compare(const SimulationResult& a, const SimulationResult& b) {
  Deviation dev;
  EXPECT_EQ(a.trace.size(), b.trace.size());
  for (size_t k = 0; k < std::min(a.trace.size(), b.trace.size()); ++k) {
    const TraceRow& x = a.trace[k];
    const TraceRow& y = b.trace[k];
    EXPECT_NEAR(x.t, y.t, 1e-12);
    dev.q = std::max(dev.q, (x.q - y.q).cwiseAbs().maxCoeff());
    dev.qdot = std::max(dev.qdot, (x.qdot - y.qdot).cwiseAbs().maxCoeff());
    dev.d_star = std::max(dev.d_star, std::abs(x.diag.d_star - y.diag.d_star));
    dev.E_A = std::max(dev.E_A, std::abs(x.diag.E_A - y.diag.E_A));
  }
  return dev;
}

// The closed loop (task-space PD, AP+, 1 kHz zero-order hold, 3 s, the arm
// swinging toward the front-left wheel and braked by AP+) on the fast plant
// follows the Simbody plant: q within 1e-6 rad or m, qdot within 1e-5 rad/s
// or m/s, d* within 1e-6 m and E_A within 0.01 J (of several kJ), for both
// methods (eigen-rk-merson repeats Simbody's RK-Merson steps, one per tick,
// to round-off; eigen-rk4 is another fourth-order method).
TEST(FastPlant, ClosedLoopAgreesWithSimbody) {
  const Scenario ref_s = TaskScenario(Method::kApPlus, 3.0);
  const SimulationResult ref = Simulate(ref_s);
  ASSERT_TRUE(ref.completed) << ref.failure;
  ASSERT_GT(ref.max_energy, 1e3) << "AP+ is active";
  std::printf("Simbody: min d* %.4f m, max E_A %.1f J, saturated %d\n", ref.min_distance,
              ref.max_energy, ref.saturated);
  for (const char* type : {"eigen-rk-merson", "eigen-rk4"}) {
    Scenario s = ref_s;
    ASSERT_TRUE(ParseIntegratorType(type, &s.integrator.type)) << type;
    const SimulationResult fast = Simulate(s);
    ASSERT_TRUE(fast.completed) << type << ": " << fast.failure;
    const Deviation dev = Compare(ref, fast);
    std::printf("%s: max |dq| %.3g, |dqdot| %.3g, |dd*| %.3g m, |dE_A| %.3g J\n", type, dev.q,
                dev.qdot, dev.d_star, dev.E_A);
    EXPECT_LT(dev.q, 1e-6) << type;
    EXPECT_LT(dev.qdot, 1e-5) << type;
    EXPECT_LT(dev.d_star, 1e-6) << type;
    EXPECT_LT(dev.E_A, 0.01) << type;
    EXPECT_NEAR(fast.min_distance, ref.min_distance, 1e-6) << type;
    EXPECT_NEAR(fast.max_energy, ref.max_energy, 0.01) << type;
    EXPECT_EQ(fast.collided, ref.collided) << type;
    EXPECT_EQ(fast.saturated, ref.saturated) << type;
    EXPECT_EQ(fast.integrator_steps, 3000) << type << ": one step per 1 ms tick";
  }
}

// At 10 Hz control with the step size left to the integrators (max_step 0)
// the error-controlled plants choose their own steps between the ticks (about
// 200 in 3 s, not the same ones): the fast plant still follows Simbody's, q
// within 1e-6, qdot within 1e-5, d* within 1e-6 m, E_A within 0.01 J, and
// RK4 (1 ms steps) as well.
TEST(FastPlant, SlowControlAgreesWithSimbody) {
  Scenario ref_s = TaskScenario(Method::kApPlus, 3.0);
  ref_s.control_rate = 10;
  ref_s.integrator.max_step = 0;
  const SimulationResult ref = Simulate(ref_s);
  ASSERT_TRUE(ref.completed) << ref.failure;
  for (const char* type : {"eigen-rk-merson", "eigen-rk4"}) {
    Scenario s = ref_s;
    ASSERT_TRUE(ParseIntegratorType(type, &s.integrator.type)) << type;
    const SimulationResult fast = Simulate(s);
    ASSERT_TRUE(fast.completed) << type << ": " << fast.failure;
    const Deviation dev = Compare(ref, fast);
    std::printf("10 Hz, %s: max |dq| %.3g, |dqdot| %.3g, |dd*| %.3g m, |dE_A| %.3g J; "
                "steps %ld of %ld attempted (Simbody %ld of %ld)\n",
                type, dev.q, dev.qdot, dev.d_star, dev.E_A, fast.integrator_steps,
                fast.integrator_attempts, ref.integrator_steps, ref.integrator_attempts);
    EXPECT_LT(dev.q, 1e-6) << type;
    EXPECT_LT(dev.qdot, 1e-5) << type;
    EXPECT_LT(dev.d_star, 1e-6) << type;
    EXPECT_LT(dev.E_A, 0.01) << type;
  }
}

// Saturation behaves the same on both plants: a constant torque schedule
// beyond the turn's and the boom's limits (80 and 240 kN m; a telescope push
// within its limit) is cut to the effort limits at every tick, recorded
// alike, and moves the arm alike, into an end stop.
TEST(FastPlant, SaturationAgreesWithSimbody) {
  Scenario s = TaskScenario(Method::kNone, 0.5);
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  s.controller.torque_schedule =
      Trajectory({0.0}, {Vec({1.2e5, 3e5, 0, 3e4, 0})}, Interpolation::kConstant);
  const SimulationResult ref = Simulate(s);
  s.integrator.type = IntegratorType::kEigenRkMerson;
  const SimulationResult fast = Simulate(s);
  ASSERT_TRUE(ref.completed && fast.completed) << ref.failure << fast.failure;
  EXPECT_TRUE(ref.saturated);
  EXPECT_TRUE(fast.saturated);
  EXPECT_EQ(fast.saturated_ticks, ref.saturated_ticks);
  EXPECT_EQ(fast.saturated_ticks, fast.ticks);
  EXPECT_DOUBLE_EQ(fast.max_saturation_ratio, 1.5);
  EXPECT_DOUBLE_EQ(ref.max_saturation_ratio, 1.5);
  EXPECT_DOUBLE_EQ(fast.trace.back().f_applied[0], 80000.0);
  EXPECT_DOUBLE_EQ(fast.trace.back().f_applied[1], 240000.0);
  EXPECT_DOUBLE_EQ(fast.trace.back().f_applied[3], 30000.0);
  const Deviation dev = Compare(ref, fast);
  EXPECT_GT((fast.trace.back().q - s.q0).norm(), 0.05) << "the arm moves";
  std::printf("saturated push: stops %ld/%ld ticks, first at %.4f/%.4f s, excursion %.3g/%.3g\n",
              ref.stop_ticks, fast.stop_ticks, ref.first_stop_time, fast.first_stop_time,
              ref.max_range_excursion, fast.max_range_excursion);
  // The push holds a joint in its end stop from 0.18 s on: both plants engage
  // it at the same tick and keep it engaged alike; inside the stiff stop the
  // velocities agree to 1e-4 (1e-5 in free motion, above).
  EXPECT_GT(ref.stop_ticks, 0);
  EXPECT_EQ(fast.stop_ticks, ref.stop_ticks);
  EXPECT_DOUBLE_EQ(fast.first_stop_time, ref.first_stop_time);
  EXPECT_NEAR(fast.max_range_excursion, ref.max_range_excursion, 1e-6);
  EXPECT_LT(dev.q, 1e-6);
  EXPECT_LT(dev.qdot, 1e-4);
}

// Under no safety module, the turn pushed at its full effort (80 kN m) from
// 2.9 rad into its upper end stop (pi, the other joints left to fall into
// theirs): both plants hold it within its range plus the tolerance, agree on
// when and how far, and once settled it rests at upper + effort / k = pi +
// 1 mrad (the stop's default deflection under full effort; the turn's axis is
// vertical, so gravity adds no torque). The trace marks the stop: zero
// excursion before the first engagement, positive once resting in it.
TEST(FastPlant, EndStopHoldsAJointPushedIntoIt) {
  Scenario s = TaskScenario(Method::kNone, 3.0);
  s.q0 = Vec({2.9, 0.5, -0.2, 0.3, -0.6});
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  s.controller.torque_schedule =
      Trajectory({0.0}, {Vec({8e4, 0, 0, 0, 0})}, Interpolation::kConstant);
  const SimulationResult ref = Simulate(s);
  s.integrator.type = IntegratorType::kEigenRkMerson;
  const SimulationResult fast = Simulate(s);
  ASSERT_TRUE(ref.completed && fast.completed) << ref.failure << fast.failure;
  const model::Dof& turn = s.model->dofs()[0];
  const double resting = turn.upper + turn.effort / turn.stop_stiffness;
  EXPECT_NEAR(resting - turn.upper, 1e-3, 1e-12) << "k = effort / 1 mrad by default";
  for (const SimulationResult* r : {&ref, &fast}) {
    EXPECT_GT(r->stop_ticks, 0);
    EXPECT_FALSE(r->left_joint_range);
    EXPECT_LE(r->max_range_excursion, model::kJointRangeTolerance);
    EXPECT_GE(r->max_range_excursion, resting - turn.upper - 1e-6);
    const TraceRow& last = r->trace.back();
    EXPECT_NEAR(last.q[0], resting, 1e-5);
    EXPECT_NEAR(last.qdot[0], 0.0, 1e-3);
    EXPECT_GT(last.range_excursion, 0.0);
    for (const TraceRow& row : r->trace) {
      if (row.t < r->first_stop_time - 1e-9) {
        EXPECT_EQ(row.range_excursion, 0.0) << row.t;
      }
    }
  }
  std::printf("turn into its stop: first at %.3f/%.3f s, overshoot %.4g/%.4g rad, rests at "
              "%.7f/%.7f (upper + 1 mrad = %.7f)\n",
              ref.first_stop_time, fast.first_stop_time, ref.max_range_excursion,
              fast.max_range_excursion, ref.trace.back().q[0], fast.trace.back().q[0], resting);
  EXPECT_DOUBLE_EQ(fast.first_stop_time, ref.first_stop_time);
  EXPECT_NEAR(fast.max_range_excursion, ref.max_range_excursion, 1e-6);
  const Deviation dev = Compare(ref, fast);
  EXPECT_LT(dev.q, 1e-5);
}

// Continuous control has no tick to end the fast plant's steps on: refused
// by Simulate and by the scenario loader, naming the key; sampled, it loads.
TEST(FastPlant, ContinuousControlIsRefused) {
  Scenario s = TaskScenario(Method::kApPlus, 0.1);
  s.control_rate = 0;
  s.integrator.type = IntegratorType::kEigenRk4;
  try {
    Simulate(s);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("integrator.type = eigen-rk4"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("control_rate"), std::string::npos) << e.what();
  }
  const std::string text = R"(name: c
duration: 1
control_rate: continuous
integrator: {type: eigen-rk-merson}
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]
controller:
  type: torque_schedule
  schedule:
    points:
      - {t: 0, f: [0, 41542, 8814, -5998, 1227]}
method:
  name: none
)";
  try {
    ParseScenario("c.yaml", text);
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    std::string all;
    for (const auto& m : e.messages()) all += m + "\n";
    EXPECT_NE(all.find("c.yaml:4:"), std::string::npos) << all;
    EXPECT_NE(all.find("integrator.type = eigen-rk-merson"), std::string::npos) << all;
    EXPECT_NE(all.find("sampled controller"), std::string::npos) << all;
  }
  // Sampled, the same scenario loads with the fast plant's type.
  const std::string sampled = [&] {
    std::string t = text;
    t.replace(t.find("continuous"), 10, "1000");
    return t;
  }();
  EXPECT_STREQ(ToString(ParseScenario("c.yaml", sampled).integrator.type), "eigen-rk-merson");
}

}  // namespace
}  // namespace apverify::analysis
