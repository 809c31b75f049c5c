// Cost of one safety-law Compute() for N = 5, on pre-built inputs (the
// distance query is not included). Run with the default repetitions and read
// the "_median" rows.

#include <cmath>
#include <memory>
#include <random>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "analysis/safety/safety_module.h"
#include "model/proximity.h"

namespace apverify::analysis {
namespace {

constexpr int kDofs = 5;

struct Inputs {
  Eigen::VectorXd q, qdot, f_o, g;
  Eigen::MatrixXd M;
  model::Proximity prox;
};

// A random 5-DOF state whose closest pair is at d_star, with kinetic energy T.
Inputs MakeInputs(double d_star, double T, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](int rows, int cols, double scale) {
    Eigen::MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) m(r, c) = scale * u(rng);
    return m;
  };
  Inputs in;
  in.q = random(kDofs, 1, 3.0);
  const Eigen::MatrixXd A = random(kDofs, kDofs, 1.0);
  in.M = 500.0 * A * A.transpose() +
         50.0 * Eigen::MatrixXd::Identity(kDofs, kDofs);
  in.g = random(kDofs, 1, 2e4);
  in.f_o = random(kDofs, 1, 1e5);
  in.qdot = random(kDofs, 1, 1.0);
  const Eigen::VectorXd M_qdot = in.M * in.qdot;
  in.qdot *= std::sqrt(T / (0.5 * in.qdot.dot(M_qdot)));
  model::PairProximity pair;
  pair.body_i = 4;
  pair.body_j = 1;
  pair.distance = d_star;
  pair.e_ij = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  pair.J_i = random(3, kDofs, 2.0);
  pair.J_j = random(3, kDofs, 2.0);
  in.prox.closest = pair;
  in.prox.within = {pair};
  in.prox.num_within = 1;
  return in;
}

void RunCompute(benchmark::State& state, Method method, double d_star,
                double T) {
  const Inputs in = MakeInputs(d_star, T, 11);
  const SafetyInput input{in.q, in.qdot, in.f_o, in.M, in.g, in.prox};
  std::unique_ptr<SafetyModule> module =
      MakeSafetyModule(method, SafetyParams{}, kDofs);
  Eigen::VectorXd f(kDofs);
  SafetyDiagnostics diag;
  for (auto _ : state) {
    module->Compute(input, &f, &diag);
    benchmark::DoNotOptimize(f.data());
    benchmark::DoNotOptimize(diag);
    benchmark::ClobberMemory();
  }
}

// AP+ with every stage active: d* = 0.15 m (<= d_start), V_A = 6500 J,
// T = 100 J -> E_A = 6600 J (transitional, stage 1 and 2 limiting).
void BM_ApPlusTransitionalLimited(benchmark::State& state) {
  RunCompute(state, Method::kApPlus, 0.15, 100.0);
}
// AP+ far and slow: d* = 0.5 m, E_A ~ 3010 J (nominal; no M^-1 needed).
void BM_ApPlusNominal(benchmark::State& state) {
  RunCompute(state, Method::kApPlus, 0.5, 10.0);
}
// AP+ above the ceiling: d* = 0.15 m, E_A = 7500 J (avoidance).
void BM_ApPlusAvoidance(benchmark::State& state) {
  RunCompute(state, Method::kApPlus, 0.15, 1000.0);
}
// Baseline AP with one pair, for comparison.
void BM_Ap(benchmark::State& state) {
  RunCompute(state, Method::kAp, 0.15, 100.0);
}

BENCHMARK(BM_ApPlusTransitionalLimited)->Repetitions(15)->ReportAggregatesOnly(true);
BENCHMARK(BM_ApPlusNominal)->Repetitions(15)->ReportAggregatesOnly(true);
BENCHMARK(BM_ApPlusAvoidance)->Repetitions(15)->ReportAggregatesOnly(true);
BENCHMARK(BM_Ap)->Repetitions(15)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace apverify::analysis

BENCHMARK_MAIN();
