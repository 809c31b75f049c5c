// The M545 multibody model: mass matrix, Jacobians, gravity, energy.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "model/robot_model.h"
#include "model/simbody_access.h"

namespace apverify::model {
namespace {

class M545Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new RobotModel(LoadRobotDescription(BuiltinRobotPath()));
  }
  static void TearDownTestSuite() { delete model_; }

  static Eigen::VectorXd RandomQ(std::mt19937_64& rng) {
    Eigen::VectorXd q(model_->num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      std::uniform_real_distribution<double> u(model_->dofs()[i].lower, model_->dofs()[i].upper);
      q[i] = u(rng);
    }
    return q;
  }
  static Eigen::VectorXd RandomQdot(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    Eigen::VectorXd v(model_->num_dofs());
    for (int i = 0; i < v.size(); ++i) v[i] = u(rng);
    return v;
  }
  static RobotModel* model_;
};
RobotModel* M545Test::model_ = nullptr;

// The built-in excavator has the 5 arm dofs in order and weighs 10-14 t.
TEST_F(M545Test, LoadsWithFiveDofsAndPlausibleMass) {
  ASSERT_EQ(model_->num_dofs(), 5);
  const char* names[] = {"cabin_turn", "boom", "dipper", "telescope", "shovel"};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(model_->dofs()[i].name, names[i]);
  EXPECT_EQ(model_->dofs()[3].type, JointType::kPrismatic);
  EXPECT_GE(model_->total_mass(), 10000.0);
  EXPECT_LE(model_->total_mass(), 14000.0);
  EXPECT_GT(model_->moving_mass(), 3000.0);
  EXPECT_FALSE(model_->collision_pairs().empty());
}

// M(q) is symmetric positive definite and M * M^-1 = I at 1000 random
// configurations within the limits (M^-1 from Simbody's own operator).
TEST_F(M545Test, MassMatrixSymmetricPositiveDefinite) {
  const uint64_t seed = 1;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Eigen::MatrixXd M, Minv;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model_->num_dofs());
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    model_->SetState(q, zero, data.get());
    model_->CalcMassMatrix(*data, &M);
    model_->CalcMassMatrixInverse(*data, &Minv);
    ASSERT_LE((M - M.transpose()).norm(), 1e-9 * M.norm()) << "seed " << seed << " k " << k;
    Eigen::LLT<Eigen::MatrixXd> llt(M);
    ASSERT_EQ(llt.info(), Eigen::Success) << "seed " << seed << " k " << k;
    const Eigen::MatrixXd I = M * Minv;
    ASSERT_LE((I - Eigen::MatrixXd::Identity(5, 5)).norm(), 1e-9)
        << "seed " << seed << " k " << k << "\n" << I;
  }
}

// T = 1/2 qdot^T M qdot: Simbody's kinetic energy agrees with the mass matrix.
TEST_F(M545Test, KineticEnergyMatchesMassMatrix) {
  std::mt19937_64 rng(2);
  auto data = model_->MakeData();
  Eigen::MatrixXd M;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = RandomQ(rng), v = RandomQdot(rng);
    model_->SetState(q, v, data.get());
    model_->CalcMassMatrix(*data, &M);
    EXPECT_NEAR(model_->CalcKineticEnergy(*data), 0.5 * v.dot(M * v), 1e-9 * (1 + v.dot(M * v)));
  }
}

// Jacobians of body-fixed points match central finite differences of their
// world positions (relative error <= 1e-6) on every moving body.
TEST_F(M545Test, PointJacobianMatchesFiniteDifferences) {
  const uint64_t seed = 3;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto data = model_->MakeData();
  const int n = model_->num_dofs();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  Eigen::Matrix3Xd J;
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    for (int b = 0; b < model_->num_bodies(); ++b) {
      if (model_->is_base_body(b)) continue;
      const Eigen::Vector3d p_BQ(u(rng), u(rng), u(rng));
      model_->SetState(q, zero, data.get());
      model_->CalcPointJacobian(*data, b, model_->CalcPointPosition(*data, b, p_BQ), &J);
      Eigen::Matrix3Xd J_fd(3, n);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        model_->SetState(qp, zero, data.get());
        const Eigen::Vector3d pp = model_->CalcPointPosition(*data, b, p_BQ);
        model_->SetState(qm, zero, data.get());
        const Eigen::Vector3d pm = model_->CalcPointPosition(*data, b, p_BQ);
        J_fd.col(i) = (pp - pm) / (2 * h);
      }
      ASSERT_LE((J - J_fd).norm(), 1e-6 * std::max(1.0, J_fd.norm()))
          << "seed " << seed << " k " << k << " body " << model_->description().bodies[b].name
          << "\nJ\n" << J << "\nJ_fd\n" << J_fd;
    }
  }
}

// g(q) is the gradient of the gravitational potential: it matches central
// finite differences of V_g.
TEST_F(M545Test, GravityCompensationIsGradientOfPotential) {
  const uint64_t seed = 4;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  const int n = model_->num_dofs();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd g;
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    model_->SetState(q, zero, data.get());
    model_->CalcGravityCompensation(*data, &g);
    Eigen::VectorXd g_fd(n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      model_->SetState(qp, zero, data.get());
      const double vp = model_->CalcGravityPotential(*data);
      model_->SetState(qm, zero, data.get());
      g_fd[i] = (vp - model_->CalcGravityPotential(*data)) / (2 * h);
    }
    ASSERT_LE((g - g_fd).norm(), 1e-6 * std::max(1.0, g_fd.norm()))
        << "seed " << seed << " k " << k << "\ng " << g.transpose() << "\nfd " << g_fd.transpose();
  }
}

// The Coriolis/centrifugal term is Mdot qdot - dT/dq (Lagrange), checked by
// finite differences of M along qdot and of T.
TEST_F(M545Test, BiasForcesMatchLagrangeByFiniteDifferences) {
  std::mt19937_64 rng(5);
  auto data = model_->MakeData();
  const int n = model_->num_dofs();
  Eigen::MatrixXd Mp, Mm;
  Eigen::VectorXd c;
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = RandomQ(rng), v = RandomQdot(rng);
    model_->SetState(q, v, data.get());
    model_->CalcBiasForces(*data, &c);
    model_->SetState(q + h * v, v, data.get());
    model_->CalcMassMatrix(*data, &Mp);
    model_->SetState(q - h * v, v, data.get());
    model_->CalcMassMatrix(*data, &Mm);
    Eigen::VectorXd dTdq(n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      model_->SetState(qp, v, data.get());
      const double tp = model_->CalcKineticEnergy(*data);
      model_->SetState(qm, v, data.get());
      dTdq[i] = (tp - model_->CalcKineticEnergy(*data)) / (2 * h);
    }
    const Eigen::VectorXd expected = (Mp - Mm) / (2 * h) * v - dTdq;
    ASSERT_LE((c - expected).norm(), 1e-5 * std::max(1.0, expected.norm()))
        << "k " << k << "\nc " << c.transpose() << "\nexpected " << expected.transpose();
  }
}

// A passive simulation (gravity only, no torques, no damping, end stops
// without dissipation) over 5 s keeps T + V_g + V_stop constant to 1e-6 of the
// largest kinetic energy reached; the arm falls into its stops on the way.
TEST(M545Passive, ConservesEnergyWithoutDampingOrTorques) {
  RobotDescription d = LoadRobotDescription(BuiltinRobotPath());
  for (auto& j : d.joints) {
    j.damping = 0;
    j.stop_dissipation = 0.0;
  }
  RobotModel model(d);
  const SimbodyLease lease(model);
  const SimbodySystem& s = lease.get();
  SimTK::State state = s.default_state;
  const double q0[] = {0.3, 0.6, -0.4, 0.8, -0.5};
  for (int i = 0; i < 5; ++i) state.updQ()[s.q_index[i]] = q0[i];
  SimTK::RungeKuttaMersonIntegrator integ(s.system);
  integ.setAccuracy(1e-10);
  SimTK::TimeStepper ts(s.system, integ);
  ts.initialize(state);
  auto energy = [&](const SimTK::State& st, double* T) {
    s.system.realize(st, SimTK::Stage::Dynamics);
    *T = s.matter.calcKineticEnergy(st);
    return *T + s.system.calcPotentialEnergy(st);
  };
  double T = 0, T_max = 0;
  const double E0 = energy(ts.getState(), &T);
  double worst = 0;
  for (int k = 1; k <= 50; ++k) {
    ts.stepTo(0.1 * k);
    const double E = energy(ts.getState(), &T);
    T_max = std::max(T_max, T);
    worst = std::max(worst, std::abs(E - E0));
  }
  ASSERT_GT(T_max, 1000.0) << "the arm should fall and gain kinetic energy";
  EXPECT_LE(worst / T_max, 1e-6) << "drift " << worst << " J against T_max " << T_max << " J";
  std::printf("passive 5 s: |T + V_g - E0| <= %.3g J, T_max %.4g J (relative %.3g)\n", worst, T_max,
              worst / T_max);
}

// Our V_g agrees with Simbody's gravity potential up to a constant.
TEST_F(M545Test, GravityPotentialMatchesSimbody) {
  std::mt19937_64 rng(6);
  auto data = model_->MakeData();
  const SimbodyLease lease(*model_);
  const SimbodySystem& s = lease.get();
  double offset = NAN;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    model_->SetState(q, Eigen::VectorXd::Zero(5), data.get());
    SimTK::State st = s.default_state;
    for (int i = 0; i < 5; ++i) st.updQ()[s.q_index[i]] = q[i];
    s.system.realize(st, SimTK::Stage::Dynamics);
    const double diff = s.system.calcPotentialEnergy(st) - model_->CalcGravityPotential(*data);
    if (std::isnan(offset)) offset = diff;
    EXPECT_NEAR(diff, offset, 1e-6);
  }
}

// The project's recursive kinematics and dynamics agree with Simbody's
// (which integrates the plant): body poses, M(q), T and c(q, qdot).
TEST_F(M545Test, KinematicsAndDynamicsMatchSimbody) {
  const uint64_t seed = 7;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  const SimbodyLease lease(*model_);
  const SimbodySystem& s = lease.get();
  const int n = model_->num_dofs();
  Eigen::MatrixXd M;
  Eigen::VectorXd c;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = RandomQ(rng), v = RandomQdot(rng);
    model_->SetState(q, v, data.get());
    SimTK::State st = s.default_state;
    for (int i = 0; i < n; ++i) {
      st.updQ()[s.q_index[i]] = q[i];
      st.updU()[s.q_index[i]] = v[i];
    }
    s.system.realize(st, SimTK::Stage::Velocity);
    for (int b = 0; b < model_->num_bodies(); ++b) {
      if (model_->is_base_body(b)) continue;  // Simbody's Ground
      const SimTK::Transform X = s.matter.getMobilizedBody(s.mobod[b]).getBodyTransform(st);
      const Eigen::Isometry3d& Xe = model_->body_pose(*data, b);
      for (int i = 0; i < 3; ++i) {
        ASSERT_NEAR(Xe.translation()[i], X.p()[i], 1e-12) << "seed " << seed << " k " << k;
        for (int j = 0; j < 3; ++j) ASSERT_NEAR(Xe.linear()(i, j), X.R().asMat33()(i, j), 1e-12);
      }
    }
    SimTK::Matrix Ms;
    s.matter.calcM(st, Ms);
    model_->CalcMassMatrix(*data, &M);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        ASSERT_NEAR(M(i, j), Ms(s.q_index[i], s.q_index[j]), 1e-9 * (1 + std::abs(M(i, j))))
            << "seed " << seed << " k " << k << " M(" << i << "," << j << ")";
    EXPECT_NEAR(model_->CalcKineticEnergy(*data), s.matter.calcKineticEnergy(st),
                1e-9 * (1 + s.matter.calcKineticEnergy(st)));
    SimTK::Vector residual;
    s.matter.calcResidualForceIgnoringConstraints(st, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(),
                                                  SimTK::Vector(), residual);
    model_->CalcBiasForces(*data, &c);
    for (int i = 0; i < n; ++i)
      ASSERT_NEAR(c[i], residual[s.q_index[i]], 1e-9 * (1 + std::abs(c[i])))
          << "seed " << seed << " k " << k << " c[" << i << "]";
  }
}

// Setting a state of the wrong size is rejected with the sizes in the message.
TEST_F(M545Test, WrongStateSizeThrows) {
  auto data = model_->MakeData();
  try {
    model_->SetState(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), data.get());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("5 dofs"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace apverify::model
