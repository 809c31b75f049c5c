// Benchmarks of the full d* query on the built-in M545 at 1000 random
// configurations within the joint limits (cycled through):
//   Query_Fast          CollisionWorld::Query, fast tier, cutoff d0 = 0.8 m
//                       (geometry only, poses precomputed)
//   CalcProximity_Fast  RobotModel::CalcProximity, fast tier, with the
//                       closest points' Jacobians (state set beforehand)
//   CalcProximity_Exact the same in the exact tier
//   SetState            RobotModel::SetState alone
//   ControlTickModel    SetState + CalcMassMatrix + CalcGravityCompensation
// Run with --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// to get medians.
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <benchmark/benchmark.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/collision_world.h"
#include "model/proximity.h"
#include "model/robot_model.h"

namespace apverify::model {
namespace {

using geometry::Backend;

constexpr int kConfigurations = 1000;
constexpr double kCutoff = 0.8;

// The model, its random configurations and their body poses, built once.
struct M545 {
  M545() : model(LoadRobotDescription(BuiltinRobotPath())) {
    std::mt19937_64 rng(545);
    const int n = model.num_dofs();
    auto data = model.MakeData();
    for (int k = 0; k < kConfigurations; ++k) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) {
        q[i] = std::uniform_real_distribution<double>(model.dofs()[i].lower,
                                                      model.dofs()[i].upper)(rng);
      }
      model.SetState(q, Eigen::VectorXd::Zero(n), data.get());
      std::vector<Eigen::Isometry3d> X(model.num_bodies());
      for (int b = 0; b < model.num_bodies(); ++b) X[b] = model.body_pose(*data, b);
      configurations.push_back(q);
      poses.push_back(std::move(X));
    }
  }

  RobotModel model;
  std::vector<Eigen::VectorXd> configurations;
  std::vector<std::vector<Eigen::Isometry3d>> poses;  // X_WB of every body
};

const M545& Robot() {
  static const M545* robot = new M545();
  return *robot;
}

// One data per configuration, its state set, so that CalcProximity is timed
// alone; every data's query result is sized by a first call.
std::vector<std::unique_ptr<ModelData>> DataAtEveryConfiguration(Backend backend) {
  const M545& r = Robot();
  std::vector<std::unique_ptr<ModelData>> data;
  Proximity prox = r.model.MakeProximity();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(r.model.num_dofs());
  for (int k = 0; k < kConfigurations; ++k) {
    data.push_back(r.model.MakeData());
    r.model.SetState(r.configurations[k], zero, data.back().get());
    r.model.CalcProximity(data.back().get(), kCutoff, backend, &prox);
  }
  return data;
}

void BM_Query_Fast(benchmark::State& state) {
  const M545& r = Robot();
  const geometry::CollisionWorld& world = r.model.collision_world();
  geometry::QueryResult out;
  world.Query(r.poses[0], kCutoff, Backend::kFast, &out);
  int k = 0;
  for (auto _ : state) {
    world.Query(r.poses[k], kCutoff, Backend::kFast, &out);
    benchmark::DoNotOptimize(out.closest.distance);
    k = (k + 1) % kConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Query_Fast)->Unit(benchmark::kMicrosecond);

void CalcProximityBench(benchmark::State& state, Backend backend) {
  const M545& r = Robot();
  static std::vector<std::unique_ptr<ModelData>> data_fast, data_exact;
  auto& data = backend == Backend::kFast ? data_fast : data_exact;
  if (data.empty()) data = DataAtEveryConfiguration(backend);
  Proximity prox = r.model.MakeProximity();
  int k = 0;
  for (auto _ : state) {
    r.model.CalcProximity(data[k].get(), kCutoff, backend, &prox);
    benchmark::DoNotOptimize(prox.closest.distance);
    benchmark::DoNotOptimize(prox.closest.J_i.data());
    k = (k + 1) % kConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_CalcProximity_Fast(benchmark::State& state) { CalcProximityBench(state, Backend::kFast); }
BENCHMARK(BM_CalcProximity_Fast)->Unit(benchmark::kMicrosecond);

void BM_CalcProximity_Exact(benchmark::State& state) {
  CalcProximityBench(state, Backend::kExact);
}
BENCHMARK(BM_CalcProximity_Exact)->Unit(benchmark::kMicrosecond);

void BM_SetState(benchmark::State& state) {
  const M545& r = Robot();
  auto data = r.model.MakeData();
  const Eigen::VectorXd qdot = Eigen::VectorXd::Constant(r.model.num_dofs(), 0.1);
  int k = 0;
  for (auto _ : state) {
    r.model.SetState(r.configurations[k], qdot, data.get());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SetState)->Unit(benchmark::kMicrosecond);

void BM_ControlTickModel(benchmark::State& state) {
  const M545& r = Robot();
  auto data = r.model.MakeData();
  const int n = r.model.num_dofs();
  const Eigen::VectorXd qdot = Eigen::VectorXd::Constant(n, 0.1);
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n);
  int k = 0;
  for (auto _ : state) {
    r.model.SetState(r.configurations[k], qdot, data.get());
    r.model.CalcMassMatrix(*data, &M);
    r.model.CalcGravityCompensation(*data, &g);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(g.data());
    k = (k + 1) % kConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ControlTickModel)->Unit(benchmark::kMicrosecond);

// One evaluation of the fast plant's qddot at a state: by the mass matrix
// (SetState, the Jacobians' M, g, c, Eigen's LLT) and by CalcForwardDynamics
// (its own kinematics, CRBA, RNEA, L D L^T).
void BM_QddotByMassMatrix(benchmark::State& state) {
  const M545& r = Robot();
  auto data = r.model.MakeData();
  const int n = r.model.num_dofs();
  const Eigen::VectorXd qdot = Eigen::VectorXd::Constant(n, 0.1);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(n, 1000);
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n), c(n), qddot(n);
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  int k = 0;
  for (auto _ : state) {
    r.model.SetState(r.configurations[k], qdot, data.get());
    r.model.CalcDynamicsTerms(*data, &M, &g, &c);
    qddot = tau - c - g;
    llt.compute(M);
    llt.solveInPlace(qddot);
    benchmark::DoNotOptimize(qddot.data());
    k = (k + 1) % kConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QddotByMassMatrix)->Unit(benchmark::kMicrosecond);

void BM_QddotByRecursive(benchmark::State& state) {
  const M545& r = Robot();
  auto data = r.model.MakeData();
  const int n = r.model.num_dofs();
  const Eigen::VectorXd qdot = Eigen::VectorXd::Constant(n, 0.1);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(n, 1000);
  Eigen::VectorXd qddot(n);
  int k = 0;
  for (auto _ : state) {
    r.model.CalcForwardDynamics(r.configurations[k], qdot, tau, data.get(), &qddot);
    benchmark::DoNotOptimize(qddot.data());
    k = (k + 1) % kConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QddotByRecursive)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace apverify::model

BENCHMARK_MAIN();
