// Heap use of RobotModel::CalcProximity (fast tier) on the M545, counted by
// replacing global operator new/delete and glibc's malloc family (Eigen's
// aligned_malloc and libccd call malloc directly, never operator new).

#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <new>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/geometry_internal.h"
#include "model/proximity.h"
#include "model/robot_model.h"
#include "tests/support/fcl_allocations.h"


namespace apverify::model {
namespace {

using geometry::Backend;

// The counter sees operator new and malloc (sanity check of the instrument).
TEST(ProximityAllocation, CounterWorks) {
  StartCounting();
  auto* v = new std::vector<double>(100);
  apverify::testing::DoNotOptimize(v);
  apverify::testing::DoNotOptimize(v->data());
  void* m = std::malloc(16);
  apverify::testing::DoNotOptimize(m);
  StopCounting();
  delete v;
  std::free(m);
  EXPECT_GE(g_ours, 3);
}

// After the first call, CalcProximity (fast tier, cutoff 0.8 m, Jacobians
// included) at random M545 configurations allocates nothing when no hulls
// touch; where some touch, only FCL's EPA allocates (counted and printed).
TEST(ProximityAllocation, RepeatedFastCalcProximityAllocatesNothing) {
  const std::uint64_t seed = 21;
  std::mt19937_64 rng(seed);
  const RobotModel model(LoadRobotDescription(BuiltinRobotPath()));
  const int n = model.num_dofs();
  auto data = model.MakeData();
  Proximity prox = model.MakeProximity();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::VectorXd> separated, touching;
  while (separated.size() < 200 || (touching.size() < 50 && separated.size() < 5000)) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      q[i] = std::uniform_real_distribution<double>(model.dofs()[i].lower,
                                                    model.dofs()[i].upper)(rng);
    }
    model.SetState(q, zero, data.get());
    model.CalcProximity(data.get(), 0.8, Backend::kFast, &prox);
    (prox.closest.distance > 0 ? separated : touching).push_back(q);
  }
  // First calls: size everything (a fresh data and proximity, as a controller would).
  data = model.MakeData();
  prox = model.MakeProximity();
  model.SetState(separated[0], zero, data.get());
  model.CalcProximity(data.get(), 0.8, Backend::kFast, &prox);

  long set_state = 0, ours = 0, fcl = 0, max_within = 0;
  for (int rep = 0; rep < 2; ++rep) {
    for (const Eigen::VectorXd& q : separated) {
      StartCounting();
      model.SetState(q, zero, data.get());
      StopCounting();
      set_state += g_ours + g_fcl;
      StartCounting();
      model.CalcProximity(data.get(), 0.8, Backend::kFast, &prox);
      StopCounting();
      ours += g_ours;
      fcl += g_fcl;
      max_within = std::max<long>(max_within, prox.num_within);
    }
  }
  // The rest of the model part of a control tick, for the record (printed).
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n);
  model.CalcMassMatrix(*data, &M);
  model.CalcGravityCompensation(*data, &g);
  long mass_matrix = 0, gravity = 0;
  for (const Eigen::VectorXd& q : separated) {
    model.SetState(q, zero, data.get());
    StartCounting();
    model.CalcMassMatrix(*data, &M);
    StopCounting();
    mass_matrix += g_ours + g_fcl;
    StartCounting();
    model.CalcGravityCompensation(*data, &g);
    StopCounting();
    gravity += g_ours + g_fcl;
  }
  long touch_ours = 0, touch_fcl = 0;
  for (const Eigen::VectorXd& q : touching) {
    model.SetState(q, zero, data.get());
    StartCounting();
    model.CalcProximity(data.get(), 0.8, Backend::kFast, &prox);
    StopCounting();
    touch_ours += g_ours;
    touch_fcl += g_fcl;
  }
  const double calls = 2.0 * separated.size();
  std::cout << separated.size() << " separated configurations (up to " << max_within
            << " pairs within 0.8 m): " << (ours + fcl) / calls
            << " allocations per CalcProximity, " << set_state / calls << " per SetState, "
            << mass_matrix / double(separated.size()) << " per CalcMassMatrix, "
            << gravity / double(separated.size()) << " per CalcGravityCompensation\n"
            << touching.size() << " touching configurations: "
            << (touching.empty() ? 0.0 : touch_ours / double(touching.size()))
            << " allocations per CalcProximity in apverify code, "
            << (touching.empty() ? 0.0 : touch_fcl / double(touching.size()))
            << " inside FCL's EPA\n";
  EXPECT_EQ(ours, 0) << "seed " << seed;
  EXPECT_EQ(fcl, 0) << "seed " << seed;
  EXPECT_EQ(touch_ours, 0) << "seed " << seed;
  EXPECT_GE(separated.size(), 200u) << "seed " << seed;
}

}  // namespace
}  // namespace apverify::model
