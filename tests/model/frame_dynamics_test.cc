// The body-frame terms (model/frame_dynamics.h) in double against the
// model's own (RobotModel: its Jacobians, M, g and c by an independent
// formulation in world coordinates) and against central differences of
// those, at seeded random states of the M545, a tree on a tilted pedestal,
// an arm with a continuous joint (URDF) and the UR5 where it is present.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model/frame_dynamics.h"
#include "model/robot_model.h"
#include "model/robot_source.h"
#include "tests/support/test_robot_models.h"

namespace apverify::model {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::unique_ptr<RobotModel> Robot(const std::string& which) { return test::LoadTestRobot(which); }

Eigen::VectorXd RandomQ(const RobotModel& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::VectorXd q(model.num_dofs());
  for (int k = 0; k < model.num_dofs(); ++k) {
    const Dof& d = model.dofs()[k];
    q[k] = d.lower + u(rng) * (d.upper - d.lower);
  }
  return q;
}

// The terms at q: M, g, dg/dq, Gamma, dM/dq.
struct Terms {
  FrameDynamics::Frames<double> frames;
  std::vector<double> M, g, dg, gamma, dM;
};
Terms TermsAt(const FrameDynamics& fd, const Eigen::VectorXd& q) {
  Terms t;
  fd.CalcFrames(fd.JointsAt(q), &t.frames);
  fd.CalcTerms(t.frames, &t.M, &t.g, &t.dg, &t.gamma, &t.dM);
  return t;
}

// RobotModel's point Jacobian of body-frame point p_B of `body` at q, world frame.
Eigen::Matrix3Xd WorldJacobian(const RobotModel& model, ModelData* data, const Eigen::VectorXd& q,
                               int body, const Eigen::Vector3d& p_B) {
  model.SetState(q, Eigen::VectorXd::Zero(q.size()), data);
  Eigen::Matrix3Xd J;
  model.CalcPointJacobian(*data, body, model.CalcPointPosition(*data, body, p_B), &J);
  return J;
}

class FrameDynamicsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FrameDynamicsTest, MassMatrixGravityAndCoriolisAreTheModels) {
  const auto model = Robot(GetParam());
  if (!model) GTEST_SKIP() << "the UR5 of ../shared/robots is not there";
  const FrameDynamics fd(*model);
  const int n = model->num_dofs();
  auto data = model->MakeData();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_M = 0, worst_g = 0, worst_c = 0;
  for (int s = 0; s < 200; ++s) {
    const Eigen::VectorXd q = RandomQ(*model, rng);
    Eigen::VectorXd qdot(n);
    for (int k = 0; k < n; ++k) qdot[k] = 2 * u(rng);
    const Terms t = TermsAt(fd, q);
    model->SetState(q, qdot, data.get());
    Eigen::MatrixXd M;
    Eigen::VectorXd g, c;
    model->CalcDynamicsTerms(*data, &M, &g, &c);
    const Matrix Mf = Eigen::Map<const Matrix>(t.M.data(), n, n);
    const Eigen::VectorXd gf = Eigen::Map<const Eigen::VectorXd>(t.g.data(), n);
    Eigen::VectorXd cf = Eigen::VectorXd::Zero(n);  // sum_ij Gamma_r,ij qdot_i qdot_j
    for (int r = 0; r < n; ++r)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) cf[r] += t.gamma[(r * n + i) * n + j] * qdot[i] * qdot[j];
    worst_M = std::max(worst_M, (Mf - M).norm() / M.norm());
    worst_g = std::max(worst_g, (gf - g).norm() / (1 + g.norm()));
    worst_c = std::max(worst_c, (cf - c).norm() / (1e-9 + c.norm()));
  }
  std::printf("%s: largest relative difference M %.2e, g %.2e, c %.2e\n", GetParam().c_str(),
              worst_M, worst_g, worst_c);
  EXPECT_LT(worst_M, 1e-12);
  EXPECT_LT(worst_g, 1e-12);
  EXPECT_LT(worst_c, 1e-10);
}

// The body-frame Jacobian of every hull vertex, turned into the world by the
// body's pose, is RobotModel's; its Hessian (the world derivative in the body
// frame) is the central difference of RobotModel's world Jacobians.
TEST_P(FrameDynamicsTest, PointJacobiansAndTheirHessians) {
  const auto model = Robot(GetParam());
  if (!model) GTEST_SKIP() << "the UR5 of ../shared/robots is not there";
  const FrameDynamics fd(*model);
  const int n = model->num_dofs();
  auto data = model->MakeData();
  std::mt19937_64 rng(12);
  double worst_J = 0, worst_H = 0;
  int points = 0;
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = RandomQ(*model, rng);
    const Terms t = TermsAt(fd, q);
    for (size_t b = 0; b < fd.bodies().size(); ++b) {
      const FrameDynamics::Body& body = fd.bodies()[b];
      model->SetState(q, Eigen::VectorXd::Zero(n), data.get());
      const Eigen::Matrix3d R_WB = model->body_pose(*data, body.body).linear();
      const size_t m = body.chain.size();
      // Every third hull vertex, the centre of mass and a point off the body.
      std::vector<Eigen::Vector3d> pts;
      for (size_t v = 0; v < body.points.size(); v += 3) pts.push_back(body.points[v]);
      pts.push_back(body.com);
      pts.push_back(Eigen::Vector3d(0.3, -0.2, 0.5));
      for (const Eigen::Vector3d& p : pts) {
        std::vector<Vec3<double>> J, H;
        fd.CalcPointJacobian(t.frames, static_cast<int>(b), {p[0], p[1], p[2]}, &J);
        fd.CalcJacobianHessian(t.frames, static_cast<int>(b), J, &H);
        const Eigen::Matrix3Xd Jw = WorldJacobian(*model, data.get(), q, body.body, p);
        for (size_t c = 0; c < m; ++c) {
          const Eigen::Vector3d col = R_WB * Eigen::Vector3d(J[c][0], J[c][1], J[c][2]);
          worst_J = std::max(worst_J, (col - Jw.col(body.chain[c])).norm() / (1 + Jw.norm()));
        }
        for (size_t e = 0; e < m; ++e) {
          const int i = body.chain[e];
          const double h = 1e-6;
          Eigen::VectorXd qp = q, qm = q;
          qp[i] += h;
          qm[i] -= h;
          const Eigen::Matrix3Xd dJ = (WorldJacobian(*model, data.get(), qp, body.body, p) -
                                       WorldJacobian(*model, data.get(), qm, body.body, p)) /
                                      (2 * h);
          for (size_t c = 0; c < m; ++c) {
            const Vec3<double>& hc = H[c * m + e];
            const Eigen::Vector3d col = R_WB * Eigen::Vector3d(hc[0], hc[1], hc[2]);
            worst_H = std::max(worst_H, (col - dJ.col(body.chain[c])).norm() / (1 + dJ.norm()));
          }
        }
        ++points;
      }
    }
  }
  std::printf("%s: %d points, largest difference J %.2e, dJ/dq %.2e\n", GetParam().c_str(), points,
              worst_J, worst_H);
  EXPECT_GT(points, 0);
  EXPECT_LT(worst_J, 1e-12);
  EXPECT_LT(worst_H, 1e-7);
}

// dg/dq and dM/dq against central differences of the model's g and M.
TEST_P(FrameDynamicsTest, GravityAndMassMatrixDerivatives) {
  const auto model = Robot(GetParam());
  if (!model) GTEST_SKIP() << "the UR5 of ../shared/robots is not there";
  const FrameDynamics fd(*model);
  const int n = model->num_dofs();
  auto data = model->MakeData();
  std::mt19937_64 rng(13);
  const auto model_terms = [&](const Eigen::VectorXd& q, Eigen::MatrixXd* M, Eigen::VectorXd* g) {
    model->SetState(q, Eigen::VectorXd::Zero(n), data.get());
    model->CalcDynamicsTerms(*data, M, g, nullptr);
  };
  double worst_dg = 0, worst_dM = 0;
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = RandomQ(*model, rng);
    const Terms t = TermsAt(fd, q);
    for (int k = 0; k < n; ++k) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      Eigen::MatrixXd Mp, Mm;
      Eigen::VectorXd gp, gm;
      model_terms(qp, &Mp, &gp);
      model_terms(qm, &Mm, &gm);
      const Eigen::VectorXd dg = (gp - gm) / (2 * h);
      const Eigen::MatrixXd dM = (Mp - Mm) / (2 * h);
      Eigen::VectorXd dg_f(n);
      for (int i = 0; i < n; ++i) dg_f[i] = t.dg[i * n + k];
      const Matrix dM_f = Eigen::Map<const Matrix>(t.dM.data() + k * n * n, n, n);
      worst_dg = std::max(worst_dg, (dg_f - dg).norm() / (1 + gp.norm()));
      worst_dM = std::max(worst_dM, (dM_f - dM).norm() / (1 + Mp.norm()));
    }
  }
  std::printf("%s: largest relative difference dg/dq %.2e, dM/dq %.2e\n", GetParam().c_str(),
              worst_dg, worst_dM);
  EXPECT_LT(worst_dg, 1e-7);
  EXPECT_LT(worst_dM, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Robots, FrameDynamicsTest,
                         ::testing::Values("m545", "tree", "arm", "ur5"));

}  // namespace
}  // namespace apverify::model
