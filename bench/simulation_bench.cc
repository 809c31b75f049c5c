// The AP/AP+ control tick on the M545 (distance query included) and the
// closed-loop real-time factor at 1 kHz on each plant (Simbody, the fast
// plant with eigen-rk-merson and eigen-rk4), against bare runs of the same
// plants with a plain joint PD controller.
#include <time.h>

#include <algorithm>
#include <random>

#include <benchmark/benchmark.h>

#include "analysis/simulation/control_loop.h"
#include "analysis/simulation/plant.h"
#include "analysis/simulation/simulator.h"
#include "model/simbody_plant.h"

namespace apverify::analysis {
namespace {

// CPU time of the calling thread [s]: the real-time factor "on one core"
// without the time the thread waits for a core on a shared machine.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Counters of a real-time benchmark: simulated seconds per wall-clock second
// and per CPU second of the thread.
void SetRateCounters(benchmark::State& state, double sim, double cpu) {
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_cpu_s"] = sim / cpu;
}

const Eigen::VectorXd kQ0 = (Eigen::VectorXd(5) << 0.0, 0.5, -0.2, 0.3, -0.6).finished();

Scenario TaskScenario(Method method) {
  Scenario s;
  s.name = "bench";
  s.model = std::make_shared<const model::RobotModel>(model::LoadRobotDescription(model::BuiltinRobotPath()));
  s.q0 = kQ0;
  s.qdot0 = Eigen::VectorXd::Zero(5);
  s.method = method;
  s.duration = 2.0;
  s.control_rate = 1000;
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

void Tick(benchmark::State& state, Method method) {
  const Scenario s = TaskScenario(method);
  const auto controller = MakeTaskPdController(s.controller.task_pd, 5);
  ControlLoop loop(s, *controller);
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

// The tick as a simulation sees it: the states of a 2 s closed-loop run at
// 1 kHz (fast plant), ticked in their order, so that what a query carries to
// the next one (bounds, GJK's warm start) is as in a run.
void TickAlongRun(benchmark::State& state, Method method) {
  const Scenario s = TaskScenario(method);
  const auto controller = MakeTaskPdController(s.controller.task_pd, 5);
  std::vector<Eigen::VectorXd> qs, vs;
  {
    ControlLoop loop(s, *controller);
    FastPlant plant(loop.model(), FastPlant::Method::kRkMerson, 1e-6, 1e-3);
    plant.Reset(0, s.q0, s.qdot0);
    for (int k = 0; k < 2000; ++k) {
      qs.push_back(plant.q());
      vs.push_back(plant.qdot());
      loop.Tick(1e-3 * k, plant.q(), plant.qdot());
      if (!plant.AdvanceTo(1e-3 * (k + 1), loop.f_applied())) break;
    }
  }
  ControlLoop loop(s, *controller);
  size_t k = 0;
  for (auto _ : state) {
    loop.Tick(0.001 * static_cast<double>(k), qs[k % qs.size()], vs[k % qs.size()]);
    benchmark::DoNotOptimize(loop.f_applied().data());
    ++k;
  }
}
void BM_TickApPlusAlongRun(benchmark::State& state) { TickAlongRun(state, Method::kApPlus); }
void BM_TickApAlongRun(benchmark::State& state) { TickAlongRun(state, Method::kAp); }
BENCHMARK(BM_TickApPlusAlongRun);
BENCHMARK(BM_TickApAlongRun);

// 2 s of the closed loop at 1 kHz: task-space controller, AP+, on the plant
// the integrator type selects (Simbody's RK-Merson by default; eigen-*: the
// fast plant of analysis/plant.h). Counters: the real-time factor, and per
// 1 ms tick the integrator's steps, attempts and dynamics evaluations.
void ClosedLoop(benchmark::State& state, const char* integrator) {
  Scenario s = TaskScenario(Method::kApPlus);
  ParseIntegratorType(integrator, &s.integrator.type);
  SimulationOptions o;
  o.record_trace = false;
  double sim = 0;
  SimulationResult last;
  const double cpu0 = ThreadCpuSeconds();
  for (auto _ : state) {
    last = Simulate(s, o);
    if (!last.completed) state.SkipWithError(last.failure.c_str());
    sim += last.sim_time_s;
  }
  SetRateCounters(state, sim, ThreadCpuSeconds() - cpu0);
  const double ticks = std::max(1L, last.ticks - 1);
  state.counters["steps_per_tick"] = last.integrator_steps / ticks;
  state.counters["attempts_per_tick"] = last.integrator_attempts / ticks;
  state.counters["evals_per_tick"] = last.dynamics_evaluations / ticks;
}
void BM_ClosedLoopApPlus1kHz(benchmark::State& state) { ClosedLoop(state, "rk-merson"); }
void BM_ClosedLoopApPlus1kHzFastRkMerson(benchmark::State& state) {
  ClosedLoop(state, "eigen-rk-merson");
}
void BM_ClosedLoopApPlus1kHzFastRk4(benchmark::State& state) { ClosedLoop(state, "eigen-rk4"); }
BENCHMARK(BM_ClosedLoopApPlus1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ClosedLoopApPlus1kHzFastRkMerson)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ClosedLoopApPlus1kHzFastRk4)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same plant and integrator, bare: a joint PD with the model's gravity
// compensation on the Simbody plant, at 1 kHz with a zero-order hold.
void BM_BareSimbodyPd1kHz(benchmark::State& state) {
  const model::RobotModel model(model::LoadRobotDescription(model::BuiltinRobotPath()));
  const int n = model.num_dofs();
  auto data = model.MakeData();
  model::SimbodyPlant plant(model, model::SimbodyIntegrator::kRkMerson, 1e-6, 1e-3);
  Eigen::VectorXd q(n), qdot(n), f(n), grav(n);
  double sim = 0;
  const double cpu0 = ThreadCpuSeconds();
  for (auto _ : state) {
    plant.Reset(kQ0, Eigen::VectorXd::Zero(n), 2.0, false);
    for (int k = 1; k <= 2000; ++k) {
      plant.GetState(&q, &qdot);
      model.SetState(q, qdot, data.get());
      model.CalcGravityCompensation(*data, &grav);
      f = 2e5 * (kQ0 - q) - 5e4 * qdot + grav;
      if (plant.AdvanceTo(1e-3 * k, f) != model::SimbodyPlant::Status::kOk)
        state.SkipWithError(plant.failure().c_str());
    }
    sim += plant.time();
  }
  SetRateCounters(state, sim, ThreadCpuSeconds() - cpu0);
}
BENCHMARK(BM_BareSimbodyPd1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();

// The fast plant, bare: the same joint PD with the model's gravity
// compensation, 1 kHz zero-order hold, eigen-rk-merson (the arg 0) or
// eigen-rk4 (1), accuracy 1e-6, max_step 1e-3.
void BM_BareFastPlantPd1kHz(benchmark::State& state) {
  const model::RobotModel model(model::LoadRobotDescription(model::BuiltinRobotPath()));
  const int n = model.num_dofs();
  auto data = model.MakeData();
  FastPlant plant(model, state.range(0) == 0 ? FastPlant::Method::kRkMerson
                                             : FastPlant::Method::kRk4,
                  1e-6, 1e-3);
  Eigen::VectorXd f(n), grav(n);
  double sim = 0;
  const double cpu0 = ThreadCpuSeconds();
  for (auto _ : state) {
    plant.Reset(0, kQ0, Eigen::VectorXd::Zero(n));
    for (int k = 1; k <= 2000; ++k) {
      model.SetState(plant.q(), plant.qdot(), data.get());
      model.CalcGravityCompensation(*data, &grav);
      f = 2e5 * (kQ0 - plant.q()) - 5e4 * plant.qdot() + grav;
      if (!plant.AdvanceTo(1e-3 * k, f)) state.SkipWithError(plant.failure().c_str());
    }
    sim += plant.time();
  }
  SetRateCounters(state, sim, ThreadCpuSeconds() - cpu0);
}
BENCHMARK(BM_BareFastPlantPd1kHz)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace apverify::analysis

BENCHMARK_MAIN();
