// The AP/AP+ control tick on the M545 (distance query included) and the
// closed-loop real-time factor at 1 kHz, against a bare Simbody run of the
// same plant with a plain joint PD controller.
#include <random>

#include <benchmark/benchmark.h>

#include "analysis/control_loop.h"
#include "analysis/simulator.h"
#include "model/simbody_access.h"

namespace apverify::analysis {
namespace {

const Eigen::VectorXd kQ0 = (Eigen::VectorXd(5) << 0.0, 0.5, -0.2, 0.3, -0.6).finished();

Scenario TaskScenario(Method method) {
  Scenario s;
  s.name = "bench";
  s.robot = model::LoadRobotDescription(model::BuiltinRobotPath());
  s.q0 = kQ0;
  s.qdot0 = Eigen::VectorXd::Zero(5);
  s.method = method;
  s.duration = 2.0;
  s.control_rate = 1000;
  s.integrator.accuracy = 1e-6;
  s.integrator.max_step = 1e-3;
  s.controller.type = ControllerSpec::Type::kTaskPd;
  auto& t = s.controller.task_pd;
  t.body = s.robot.FindBody("shovel");
  t.p_B = Eigen::Vector3d(0.35, -0.3, 0);
  // The shovel swings down and sideways toward the front-left wheel.
  t.reference = Trajectory({0.0, 2.0},
                           {Eigen::Vector3d(4.53, -0.28, 0.0), Eigen::Vector3d(3.2, 1.4, -0.2)},
                           Interpolation::kPchip);
  return s;
}

void Tick(benchmark::State& state, Method method) {
  const Scenario s = TaskScenario(method);
  const auto controller = MakeTaskPdController(s.controller.task_pd, 5);
  ControlLoop loop(s, *controller, false);
  std::mt19937_64 rng(7);
  std::vector<Eigen::VectorXd> qs, vs;
  const auto& dofs = loop.model().dofs();
  while (qs.size() < 1000) {
    Eigen::VectorXd q(5), v(5);
    for (int i = 0; i < 5; ++i) {
      q[i] = std::uniform_real_distribution<double>(dofs[i].lower, dofs[i].upper)(rng);
      v[i] = std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
    }
    loop.Tick(0, q, v);
    if (loop.proximity().closest.distance > 0) qs.push_back(q), vs.push_back(v);
  }
  size_t k = 0;
  for (auto _ : state) {
    loop.Tick(0.001 * k, qs[k % qs.size()], vs[k % qs.size()]);
    benchmark::DoNotOptimize(loop.f_applied().data());
    ++k;
  }
}
void BM_TickApPlus(benchmark::State& state) { Tick(state, Method::kApPlus); }
void BM_TickAp(benchmark::State& state) { Tick(state, Method::kAp); }
BENCHMARK(BM_TickApPlus);
BENCHMARK(BM_TickAp);

// 2 s of the closed loop at 1 kHz: task-space controller, AP+, Simbody plant.
void BM_ClosedLoopApPlus1kHz(benchmark::State& state) {
  const Scenario s = TaskScenario(Method::kApPlus);
  SimulationOptions o;
  o.record_trace = false;
  double sim = 0;
  for (auto _ : state) sim += Simulate(s, o).sim_time_s;
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(sim, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopApPlus1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same plant and integrator, bare: a joint PD with gravity compensation
// written straight against Simbody, at 1 kHz with a zero-order hold.
void BM_BareSimbodyPd1kHz(benchmark::State& state) {
  const model::RobotModel model(model::LoadRobotDescription(model::BuiltinRobotPath()));
  const auto& s = model.impl();
  const int n = model.num_dofs();
  double sim = 0;
  for (auto _ : state) {
    SimTK::State st = s.default_state;
    for (int i = 0; i < n; ++i) st.updQ()[s.q_index[i]] = kQ0[i];
    SimTK::RungeKuttaMersonIntegrator integ(s.system);
    integ.setAccuracy(1e-6);
    integ.setMaximumStepSize(1e-3);
    integ.initialize(st);
    SimTK::Vector f(s.matter.getNumMobilities(), 0.0), grav(s.matter.getNumMobilities());
    for (int k = 1; k <= 2000; ++k) {
      const SimTK::State& cur = integ.getState();
      // Gravity compensation from Simbody: the residual of zero acceleration
      // at zero velocity with gravity applied.
      s.system.realize(cur, SimTK::Stage::Dynamics);
      s.matter.multiplyBySystemJacobianTranspose(
          cur, s.system.getRigidBodyForces(cur, SimTK::Stage::Dynamics), grav);
      for (int i = 0; i < n; ++i) {
        const int j = s.q_index[i];
        f[j] = 2e5 * (kQ0[i] - cur.getQ()[j]) - 5e4 * cur.getU()[j] - grav[j];
      }
      s.actuators->setAllMobilityForces(integ.updAdvancedState(), f);
      integ.reinitialize(SimTK::Stage::Dynamics, false);
      // After a reinitialize the integrator first reports the start of a
      // continuous interval; step until the tick's end.
      while (integ.getTime() < 1e-3 * k - 1e-12) integ.stepTo(1e-3 * k, 1e-3 * k);
    }
    sim += integ.getTime();
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(sim, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareSimbodyPd1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace apverify::analysis

BENCHMARK_MAIN();
