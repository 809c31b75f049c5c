// The control tick on the M545 (distance query, model terms, nominal
// controller, safety module, saturation) allocates nothing on the heap.
#include <random>

#include <gtest/gtest.h>

#include "analysis/simulation/control_loop.h"
#include "tests/support/counting_allocator.h"

namespace apverify::analysis {
namespace {

Scenario TaskScenario(Method method) {
  Scenario s;
  s.model = std::make_shared<const model::RobotModel>(model::LoadRobotDescription(model::BuiltinRobotPath()));
  s.q0 = (Eigen::VectorXd(5) << 0.0, 0.5, -0.2, 0.3, -0.6).finished();
  s.qdot0 = Eigen::VectorXd::Zero(5);
  s.method = method;
  s.controller.type = ControllerSpec::Type::kTaskPd;
  auto& t = s.controller.task_pd;
  t.body = s.robot().FindBody("shovel");
  t.p_B = Eigen::Vector3d(0.35, -0.3, 0);
  t.reference = Trajectory({0.0, 5.0},
                           {Eigen::Vector3d(4.5, -0.3, 0.0), Eigen::Vector3d(2.4, 1.3, -0.3)},
                           Interpolation::kPchip);
  return s;
}

// For every method, ticks at random states (far from and close to the
// undercarriage) allocate nothing once the loop is built.
TEST(ControlTick, AllocatesNothing) {
  for (Method method : {Method::kNone, Method::kAp, Method::kApPlus, Method::kApPlusSwitch}) {
    const Scenario s = TaskScenario(method);
    const auto controller = MakeTaskPdController(s.controller.task_pd, 5);
    ControlLoop loop(s, *controller);
    const auto& dofs = loop.model().dofs();
    std::mt19937_64 rng(99);
    std::vector<Eigen::VectorXd> qs, vs;
    for (int k = 0; k < 300; ++k) {
      Eigen::VectorXd q(5), v(5);
      for (int i = 0; i < 5; ++i) {
        q[i] = std::uniform_real_distribution<double>(dofs[i].lower, dofs[i].upper)(rng);
        v[i] = std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
      }
      loop.Tick(0.0, q, v);
      // Keep states whose hulls do not overlap: FCL's penetration depth (EPA)
      // allocates inside FCL, which the geometry tests account for.
      if (loop.proximity().closest.distance > 0) {
        qs.push_back(q);
        vs.push_back(v);
      }
    }
    ASSERT_GT(qs.size(), 200u);
    loop.Tick(0.0, qs[0], vs[0]);
    const long allocations = apverify::testing::CountAllocations([&] {
      for (size_t k = 0; k < qs.size(); ++k) loop.Tick(0.001 * k, qs[k], vs[k]);
    });
    EXPECT_EQ(allocations, 0) << ToString(method) << ": " << allocations << " allocations in "
                              << qs.size() << " ticks";
  }
}

}  // namespace
}  // namespace apverify::analysis
