// The nominal controllers on the M545 model: their equations against
// hand-computed cases, closed-loop convergence with a plant integrated here
// from the model API, and allocation-free Compute().
//
// This file replaces the global operator new and malloc with a counting
// allocator; it must stay the only file of its test executable that does.

#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "tests/support/counting_allocator.h"

#include "analysis/simulation/nominal_controller.h"
#include "analysis/simulation/trajectory.h"
#include "model/description.h"
#include "model/robot_model.h"

namespace apverify::analysis {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

using apverify::testing::CountAllocations;

VectorXd V(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index k = 0;
  for (double x : values) v[k++] = x;
  return v;
}

Trajectory ConstantPoint(const Vector3d& p) {
  return Trajectory({0.0}, {VectorXd(p)}, Interpolation::kConstant);
}

// The M545 and the dynamics terms at one state, as a simulator would hand them over.
class ControllerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new model::RobotModel(model::LoadRobotDescription(model::BuiltinRobotPath()));
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }

  void SetUp() override {
    data_ = model_->MakeData();
    shovel_ = model_->description().FindBody("shovel");
    ASSERT_GE(shovel_, 0);
    SetState(Q0(), VectorXd::Zero(5));
  }

  // A posture in the middle of the workspace (the plant of these tests has
  // no contacts, so self-collisions play no part).
  static VectorXd Q0() { return V({0.4, 0.5, -0.6, 0.5, -0.8}); }

  void SetState(const VectorXd& q, const VectorXd& qdot) {
    q_ = q;
    qdot_ = qdot;
    model_->SetState(q_, qdot_, data_.get());
    model_->CalcMassMatrix(*data_, &M_);
    model_->CalcGravityCompensation(*data_, &g_);
    model_->CalcBiasForces(*data_, &c_);
  }
  ControlContext Context(double t) const {
    return ControlContext{t, q_, qdot_, M_, g_, c_, *model_, *data_};
  }
  Vector3d ShovelPoint() const { return model_->CalcPointPosition(*data_, shovel_, kPoint); }
  Eigen::Matrix3Xd ShovelJacobian() const {
    Eigen::Matrix3Xd J;
    model_->CalcPointJacobian(*data_, shovel_, ShovelPoint(), &J);
    return J;
  }
  VectorXd RandomQ(std::mt19937_64* rng) const {
    VectorXd q(5);
    for (int i = 0; i < 5; ++i) {
      const auto& d = model_->dofs()[i];
      std::uniform_real_distribution<double> u(d.lower + 0.1, d.upper - 0.1);
      q[i] = u(*rng);
    }
    return q;
  }

  // Integrates M qddot = f_o - c - g - D qdot (the plant's gravity force is
  // -g, D the joints' viscous damping) by semi-implicit Euler at 1 kHz.
  void Simulate(NominalController* controller, double duration) {
    const double dt = 1e-3;
    VectorXd D(5), f(5);
    for (int i = 0; i < 5; ++i) D[i] = model_->dofs()[i].damping;
    const int steps = static_cast<int>(std::lround(duration / dt));
    for (int k = 0; k < steps; ++k) {
      controller->Compute(Context(k * dt), &f);
      const VectorXd rhs = f - c_ - g_ - D.cwiseProduct(qdot_);
      const VectorXd qddot = M_.ldlt().solve(rhs);
      const VectorXd qdot = qdot_ + dt * qddot;
      const VectorXd q = q_ + dt * qdot;
      SetState(q, qdot);
    }
  }

  static inline const Vector3d kPoint{0.35, -0.3, 0};  // on the shovel, body frame [m]
  static model::RobotModel* model_;
  std::unique_ptr<model::ModelData> data_;
  int shovel_{-1};
  VectorXd q_, qdot_, g_, c_;
  MatrixXd M_;
};
model::RobotModel* ControllerTest::model_ = nullptr;

// ===========================================================================
// JointPd and TorqueSchedule
// ===========================================================================

// JointPd against hand-computed numbers, with and without gravity compensation.
TEST_F(ControllerTest, JointPdHandComputed) {
  JointPdParams p;
  p.reference = Trajectory({0, 2}, {V({0, 0, 0, 0, 0}), V({2, 1, -1, 0.4, 0})},
                           Interpolation::kLinear);
  p.kp = V({100, 200, 300, 400, 500});
  p.kd = V({10, 20, 30, 40, 50});
  // At t = 1: q_ref = [1, .5, -.5, .2, 0] = q_ref'.
  q_ = V({0.5, 0.5, 0, 0.1, -0.2});
  qdot_ = V({0, 1, -1, 0, 0.5});
  g_ = V({1, 2, 3, 4, 5});
  VectorXd f;
  MakeJointPdController(p)->Compute(Context(1.0), &f);
  const VectorXd expected = V({61, -8, -132, 52, 80});
  EXPECT_LE((f - expected).norm(), 1e-12) << f.transpose();
  p.gravity_compensation = false;
  MakeJointPdController(p)->Compute(Context(1.0), &f);
  EXPECT_LE((f - (expected - g_)).norm(), 1e-12) << f.transpose();
  // A JointPd tracks no point.
  Vector3d a, b;
  EXPECT_FALSE(MakeJointPdController(p)->TrackedPoint(Context(1.0), &a, &b));
}

// TorqueSchedule returns the schedule's value at t.
TEST_F(ControllerTest, TorqueScheduleFollowsSchedule) {
  const Trajectory s({0, 1}, {V({0, 0, 0, 0, 0}), V({10, -20, 30, -40, 50})},
                     Interpolation::kLinear);
  auto c = MakeTorqueScheduleController(s);
  VectorXd f;
  c->Compute(Context(0.25), &f);
  EXPECT_LE((f - V({2.5, -5, 7.5, -10, 12.5})).norm(), 1e-12);
  c->Clone()->Compute(Context(3.0), &f);
  EXPECT_LE((f - V({10, -20, 30, -40, 50})).norm(), 1e-12);
}

// The factories refuse parameters of the wrong size, and Compute a context of the wrong size.
TEST_F(ControllerTest, FactoriesRejectBadParams) {
  JointPdParams jp;
  EXPECT_THROW(MakeJointPdController(jp), std::invalid_argument);  // empty reference
  jp.reference = Trajectory({0}, {Q0()}, Interpolation::kConstant);
  jp.kp = VectorXd::Ones(4);
  jp.kd = VectorXd::Ones(5);
  EXPECT_THROW(MakeJointPdController(jp), std::invalid_argument);
  jp.kp = VectorXd::Ones(5);
  auto joint = MakeJointPdController(jp);
  const VectorXd q4 = VectorXd::Zero(4);
  const ControlContext bad{0, q4, qdot_, M_, g_, c_, *model_, *data_};
  VectorXd f;
  EXPECT_THROW(joint->Compute(bad, &f), std::invalid_argument);

  TaskPdParams tp;
  tp.body = shovel_;
  EXPECT_THROW(MakeTaskPdController(tp, 5), std::invalid_argument);  // empty reference
  tp.reference = Trajectory({0}, {Q0()}, Interpolation::kConstant);  // dimension 5, not 3
  EXPECT_THROW(MakeTaskPdController(tp, 5), std::invalid_argument);
  tp.reference = ConstantPoint(Vector3d(3, 0, 0));
  tp.posture = VectorXd::Zero(3);
  EXPECT_THROW(MakeTaskPdController(tp, 5), std::invalid_argument);
  tp.posture.resize(0);
  tp.body = -1;
  EXPECT_THROW(MakeTaskPdController(tp, 5), std::invalid_argument);
  tp.body = 999;  // caught at Compute, where the model is known
  EXPECT_THROW(MakeTaskPdController(tp, 5)->Compute(Context(0), &f), std::invalid_argument);
  EXPECT_THROW(MakeTorqueScheduleController(Trajectory()), std::invalid_argument);
}

// ===========================================================================
// TaskPd
// ===========================================================================

// On the reference at rest (reference at rest too): f_o = g + M N null_kp (posture - q).
TEST_F(ControllerTest, TaskPdOnReferenceIsGravityPlusNullSpace) {
  TaskPdParams p;
  p.body = shovel_;
  p.p_B = kPoint;
  p.reference = ConstantPoint(ShovelPoint());
  p.posture = Q0() + V({0.1, -0.2, 0.05, 0.1, 0.3});
  VectorXd f;
  MakeTaskPdController(p, 5)->Compute(Context(2.0), &f);

  const Eigen::Matrix3Xd J = ShovelJacobian();
  const double l2 = p.dls_damping * p.dls_damping;
  const MatrixXd J_pinv =
      J.transpose() * (J * J.transpose() + l2 * Eigen::Matrix3d::Identity()).inverse();
  const MatrixXd N = MatrixXd::Identity(5, 5) - J_pinv * J;
  const VectorXd expected = g_ + M_ * (N * (p.null_kp * (p.posture - q_)));
  EXPECT_LE((f - expected).norm(), 1e-9 * expected.norm()) << f.transpose() << "\n"
                                                            << expected.transpose();
  // The null-space term is not zero (the test would be void otherwise).
  EXPECT_GT((f - g_).norm(), 1e-3 * g_.norm());
  // With the posture at q, the command is exactly the gravity compensation.
  p.posture = q_;
  MakeTaskPdController(p, 5)->Compute(Context(2.0), &f);
  EXPECT_LE((f - g_).norm(), 1e-9 * g_.norm());
}

// Off the reference at rest, posture at q: f_o = M J^+ Kp (p_ref - p) + c + g.
TEST_F(ControllerTest, TaskPdProportionalTerm) {
  TaskPdParams p;
  p.body = shovel_;
  p.p_B = kPoint;
  p.kp = Vector3d(16, 9, 25);
  const Vector3d e(0.1, -0.05, 0.2);
  p.reference = ConstantPoint(ShovelPoint() + e);
  p.posture = q_;
  VectorXd f;
  MakeTaskPdController(p, 5)->Compute(Context(0.0), &f);
  const Eigen::Matrix3Xd J = ShovelJacobian();
  const double l2 = p.dls_damping * p.dls_damping;
  const MatrixXd J_pinv =
      J.transpose() * (J * J.transpose() + l2 * Eigen::Matrix3d::Identity()).inverse();
  const Vector3d a = p.kp.cwiseProduct(e);
  const VectorXd expected = M_ * (J_pinv * a) + c_ + g_;
  EXPECT_LE((f - expected).norm(), 1e-9 * expected.norm());
}

// The general law at random states and a moving pchip reference, against the
// formula with the explicit pseudo-inverse and null-space projector.
TEST_F(ControllerTest, TaskPdGeneralStateMatchesFormula) {
  const uint64_t seed = 21;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int trial = 0; trial < 20; ++trial) {
    SetState(RandomQ(&rng), V({u(rng), u(rng), u(rng), u(rng), u(rng)}));
    const Vector3d p0 = ShovelPoint();
    TaskPdParams p;
    p.body = shovel_;
    p.p_B = kPoint;
    p.kp = Vector3d(16, 20, 12);
    p.kd = Vector3d(8, 6, 9);
    p.null_kp = 3;
    p.null_kd = 5;
    p.dls_damping = 0.1;
    p.posture = RandomQ(&rng);
    p.reference = Trajectory(
        {0, 1, 2.5},
        {VectorXd(p0 + Vector3d(u(rng), u(rng), u(rng))), VectorXd(p0),
         VectorXd(p0 + Vector3d(u(rng), u(rng), u(rng)))},
        Interpolation::kPchip);
    const double t = 0.7;
    VectorXd f;
    MakeTaskPdController(p, 5)->Compute(Context(t), &f);

    VectorXd p_ref, v_ref, a_ref;
    p.reference.Evaluate(t, &p_ref, &v_ref, &a_ref);
    const Eigen::Matrix3Xd J = ShovelJacobian();
    const Vector3d a = a_ref + p.kp.cwiseProduct(p_ref - p0) +
                       p.kd.cwiseProduct(v_ref - J * qdot_);
    const MatrixXd J_pinv =
        J.transpose() * (J * J.transpose() + 0.01 * Eigen::Matrix3d::Identity()).inverse();
    const MatrixXd N = MatrixXd::Identity(5, 5) - J_pinv * J;
    const VectorXd qddot = J_pinv * a + N * (3 * (p.posture - q_) - 5 * qdot_);
    const VectorXd expected = M_ * qddot + c_ + g_;
    EXPECT_LE((f - expected).norm(), 1e-9 * expected.norm())
        << "trial " << trial << " seed " << seed;
  }
}

// Without damping the commanded joint acceleration realizes the task acceleration: J qddot = a.
TEST_F(ControllerTest, TaskPdUndampedRealizesTaskAcceleration) {
  const uint64_t seed = 22;
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 10; ++trial) {
    SetState(RandomQ(&rng), VectorXd::Zero(5));
    TaskPdParams p;
    p.body = shovel_;
    p.p_B = kPoint;
    p.dls_damping = 0;
    p.posture = RandomQ(&rng);
    const Vector3d e(0.05, 0.1, -0.08);
    p.reference = ConstantPoint(ShovelPoint() + e);
    VectorXd f;
    MakeTaskPdController(p, 5)->Compute(Context(0), &f);
    const VectorXd qddot = M_.ldlt().solve(f - c_ - g_);
    const Vector3d a = p.kp.cwiseProduct(e);
    EXPECT_LE((ShovelJacobian() * qddot - a).norm(), 1e-8 * a.norm())
        << "trial " << trial << " seed " << seed;
  }
}

// An empty posture is latched at the first Compute; a clone latches afresh.
TEST_F(ControllerTest, TaskPdLatchesPosture) {
  TaskPdParams p;
  p.body = shovel_;
  p.p_B = kPoint;
  const Vector3d p1 = ShovelPoint();
  p.reference = ConstantPoint(p1);
  auto controller = MakeTaskPdController(p, 5);
  auto fresh = controller->Clone();  // before any Compute
  VectorXd f;
  const VectorXd q1 = q_;
  controller->Compute(Context(0), &f);  // latches q1; on the reference at rest: f = g
  EXPECT_LE((f - g_).norm(), 1e-9 * g_.norm());

  const VectorXd q2 = q1 + V({0.1, 0.05, -0.05, 0.1, 0.2});
  SetState(q2, VectorXd::Zero(5));
  const Eigen::Matrix3Xd J = ShovelJacobian();
  const double l2 = p.dls_damping * p.dls_damping;
  const MatrixXd J_pinv =
      J.transpose() * (J * J.transpose() + l2 * Eigen::Matrix3d::Identity()).inverse();
  const MatrixXd N = MatrixXd::Identity(5, 5) - J_pinv * J;
  const VectorXd task = J_pinv * p.kp.cwiseProduct(p1 - ShovelPoint());
  // The original keeps pulling towards q1 in the null space ...
  controller->Compute(Context(0), &f);
  const VectorXd expected = M_ * (task + N * (p.null_kp * (q1 - q2))) + c_ + g_;
  EXPECT_LE((f - expected).norm(), 1e-9 * expected.norm());
  // ... while the clone latches q2 and has no null-space term.
  fresh->Compute(Context(0), &f);
  const VectorXd expected_fresh = M_ * task + c_ + g_;
  EXPECT_LE((f - expected_fresh).norm(), 1e-9 * expected_fresh.norm());
  EXPECT_GT((expected - expected_fresh).norm(), 1e-3 * g_.norm());
}

// TrackedPoint returns the shovel point's world position and its reference at t.
TEST_F(ControllerTest, TaskPdTrackedPoint) {
  TaskPdParams p;
  p.body = shovel_;
  p.p_B = kPoint;
  const Vector3d p0 = ShovelPoint();
  p.reference = Trajectory({0, 2}, {VectorXd(p0), VectorXd(p0 + Vector3d(0, 0, 1))},
                           Interpolation::kLinear);
  auto c = MakeTaskPdController(p, 5);
  Vector3d p_W, p_ref;
  ASSERT_TRUE(c->TrackedPoint(Context(0.5), &p_W, &p_ref));
  EXPECT_LE((p_W - p0).norm(), 1e-12);
  EXPECT_LE((p_ref - (p0 + Vector3d(0, 0, 0.25))).norm(), 1e-12);
  // The shovel point is where the body pose puts it.
  EXPECT_LE((p_W - model_->body_pose(*data_, shovel_) * kPoint).norm(), 1e-12);
}

// ===========================================================================
// Closed loop on the M545 (plant integrated here, with joint damping)
// ===========================================================================

// TaskPd drives the shovel point to a reachable target within 2 cm in 5 s.
TEST_F(ControllerTest, TaskPdClosedLoopReachesTarget) {
  const VectorXd q_target = V({0.3, 0.7, -0.4, 0.8, -0.5});
  SetState(q_target, VectorXd::Zero(5));
  const Vector3d target = ShovelPoint();
  SetState(Q0(), VectorXd::Zero(5));
  const Vector3d start = ShovelPoint();
  ASSERT_GT((target - start).norm(), 0.3);  // a real move

  TaskPdParams p;
  p.body = shovel_;
  p.p_B = kPoint;
  p.reference = Trajectory({0, 2}, {VectorXd(start), VectorXd(target)}, Interpolation::kPchip);
  auto controller = MakeTaskPdController(p, 5);
  Simulate(controller.get(), 5.0);
  EXPECT_LT((ShovelPoint() - target).norm(), 0.02)
      << "p " << ShovelPoint().transpose() << " target " << target.transpose();
  EXPECT_LT((ShovelJacobian() * qdot_).norm(), 0.05);
  EXPECT_TRUE(q_.allFinite());
}

// JointPd with gravity compensation drives the joints to a joint target.
TEST_F(ControllerTest, JointPdClosedLoopReachesTarget) {
  const VectorXd q_target = V({0.3, 0.7, -0.4, 0.8, -0.5});
  JointPdParams p;
  p.reference = Trajectory({0, 2}, {Q0(), q_target}, Interpolation::kPchip);
  // Critically damped at 10 rad/s on the mass matrix's diagonal at the start
  // (the joints' own damping slows it further).
  p.kp = 100 * M_.diagonal();
  p.kd = 20 * M_.diagonal();
  auto controller = MakeJointPdController(p);
  Simulate(controller.get(), 6.0);
  EXPECT_LT((q_ - q_target).cwiseAbs().maxCoeff(), 1e-3)
      << "q " << q_.transpose() << " target " << q_target.transpose();
  EXPECT_LT(qdot_.cwiseAbs().maxCoeff(), 1e-2);
}

// ===========================================================================
// Allocation-free Compute
// ===========================================================================

// The counter sees Eigen's heap allocations (it hooks malloc) and operator new.
TEST(ControllerAllocation, CounterSeesEigenAndNew) {
  EXPECT_GE(CountAllocations([] {
              VectorXd v(64);
              v.setZero();
              EXPECT_EQ(v.sum(), 0.0);
            }),
            1);
  EXPECT_GE(CountAllocations([] {
              auto* p = new std::vector<int>(10);
              apverify::testing::DoNotOptimize(p);
              apverify::testing::DoNotOptimize(p->data());
              delete p;
            }),
            2);
}

// Trajectory::Evaluate allocates nothing once the outputs are sized.
TEST(ControllerAllocation, TrajectoryEvaluateDoesNotAllocate) {
  for (Interpolation interp :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kPchip}) {
    const Trajectory traj({0, 1, 2.5, 4}, {V({0, 1}), V({1, 3}), V({2, -1}), V({0, 0})}, interp);
    VectorXd x(2), v(2), a(2);
    const long count = CountAllocations([&] {
      for (double t = -1; t < 5; t += 0.01) traj.Evaluate(t, &x, &v, &a);
    });
    EXPECT_EQ(count, 0) << ToString(interp);
  }
}

// Compute of every controller (and TrackedPoint) allocates nothing after the first call.
TEST_F(ControllerTest, ComputeDoesNotAllocate) {
  const uint64_t seed = 23;
  std::mt19937_64 rng(seed);
  TaskPdParams tp;
  tp.body = shovel_;
  tp.p_B = kPoint;
  const Vector3d p0 = ShovelPoint();
  tp.reference = Trajectory({0, 1, 2}, {VectorXd(p0), VectorXd(p0 + Vector3d(0.2, 0, 0.1)),
                                        VectorXd(p0 + Vector3d(0, 0.1, 0.3))},
                            Interpolation::kPchip);
  JointPdParams jp;
  jp.reference = Trajectory({0, 2}, {Q0(), Q0() + VectorXd::Constant(5, 0.1)},
                            Interpolation::kPchip);
  jp.kp = VectorXd::Constant(5, 1e4);
  jp.kd = VectorXd::Constant(5, 1e3);
  std::vector<std::unique_ptr<NominalController>> controllers;
  controllers.push_back(MakeTaskPdController(tp, 5));  // latches its posture
  tp.posture = Q0();
  controllers.push_back(MakeTaskPdController(tp, 5));
  controllers.push_back(MakeJointPdController(jp));
  controllers.push_back(MakeTorqueScheduleController(jp.reference));
  controllers.push_back(controllers[0]->Clone());

  std::vector<VectorXd> q, qdot;
  for (int k = 0; k < 10; ++k) {
    q.push_back(RandomQ(&rng));
    qdot.push_back(VectorXd::Random(5));
  }
  VectorXd f(5);
  Vector3d p_W, p_ref;
  for (size_t i = 0; i < controllers.size(); ++i) {
    long count = 0;
    for (size_t k = 0; k < q.size(); ++k) {
      SetState(q[k], qdot[k]);
      const ControlContext ctx = Context(0.3 * k);
      count += CountAllocations([&] {
        for (int rep = 0; rep < 20; ++rep) {
          controllers[i]->Compute(ctx, &f);
          controllers[i]->TrackedPoint(ctx, &p_W, &p_ref);
        }
      });
    }
    EXPECT_EQ(count, 0) << "controller " << i << " seed " << seed;
  }
}

}  // namespace
}  // namespace apverify::analysis
