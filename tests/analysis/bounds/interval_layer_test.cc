// The interval layer of the verified enclosures, checked independently:
// sin and cos over intervals against libm, the interval Cholesky test and
// the eigenvalue bounds against Eigen's eigenvalues of matrices drawn from
// the interval matrix, Taylor forms against double evaluation, and the
// enclosures of M, g and the point Jacobians (plain intervals and the Taylor
// forms the branch and bound uses) against the model's own double values
// (RobotModel, another formulation) at 10,000 random points of random boxes,
// their widths shrinking as the boxes do.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "analysis/bounds/box_terms.h"
#include "analysis/bounds/enclosures.h"
#include "analysis/bounds/linalg.h"
#include "analysis/bounds/taylor2.h"
#include "model/frame_dynamics.h"
#include "model/interval.h"
#include "model/robot_source.h"
#include "tests/support/test_robot_models.h"

namespace apverify::analysis::bounds {
namespace {

using model::Interval;

// A double known to lie in [x.inf, x.sup] up to its own rounding: `slack`
// units in the last place of the value's magnitude.
bool Holds(const Interval& x, double v, double slack_ulps = 64) {
  const double slack = slack_ulps * std::numeric_limits<double>::epsilon() * (1 + std::abs(v));
  return v >= x.inf() - slack && v <= x.sup() + slack;
}
bool Holds(const FastInterval& x, double v, double slack_ulps = 64) {
  return Holds(Interval(x.inf(), x.sup()), v, slack_ulps);
}

TEST(IntervalLayer, SinAndCosOverIntervalsHoldEveryAngle) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  long checks = 0;
  for (int s = 0; s < 20000; ++s) {
    const double lo = -12 + 24 * u(rng);
    const double w = std::pow(10.0, -8 + 9 * u(rng));  // 1e-8 .. 10 rad
    const double hi = lo + w;
    Interval si, ci;
    model::EncloseSinCos(lo, hi, &si, &ci);
    ASSERT_LE(si.sup(), 1);
    ASSERT_GE(si.inf(), -1);
    for (int k = 0; k < 5; ++k) {
      const double t = lo + (hi - lo) * u(rng);
      // libm is within an ulp of the exact value; the enclosure rounds
      // outward, so 2 ulp of slack covers libm's own error.
      ASSERT_TRUE(Holds(si, std::sin(t), 2)) << lo << " " << hi << " " << t;
      ASSERT_TRUE(Holds(ci, std::cos(t), 2)) << lo << " " << hi << " " << t;
      ++checks;
    }
  }
  // Exactness where the extrema are known: [0, pi] holds sin's maximum 1
  // and cos's minimum -1 (pi lies above the double nearest it).
  Interval s, c;
  model::EncloseSinCos(0, 3.141592653589793, &s, &c);
  EXPECT_EQ(s.sup(), 1);
  EXPECT_EQ(c.inf(), -1);
  EXPECT_LE(s.inf(), 0);
  // A narrow interval is narrow: a few ulp.
  model::EncloseSinCos(0.5, 0.5, &s, &c);
  EXPECT_LT(s.sup() - s.inf(), 4e-16);
  std::printf("%ld angles inside their enclosures\n", checks);
}

TEST(IntervalLayer, CholeskyTestAndEigenvalueBoundsByHandAndAgainstSamples) {
  // By hand: [[4, 2], [2, 3]] is positive definite (eigenvalues 1.438 and
  // 5.562); [[1, 2], [2, 1]] is not (eigenvalues -1 and 3).
  std::vector<Interval> A = {Interval(4), Interval(2), Interval(2), Interval(3)}, L;
  EXPECT_TRUE(CholeskyTest(A, 2, 0, &L));
  EXPECT_NEAR(LambdaMinLowerBound(A, 2, 1.4384), (7 - std::sqrt(17.0)) / 2, 1e-3);
  EXPECT_LE(LambdaMinLowerBound(A, 2, 1.4384), (7 - std::sqrt(17.0)) / 2);
  EXPECT_GE(LambdaMaxUpperBound(A, 2, 5.56), (7 + std::sqrt(17.0)) / 2);
  EXPECT_NEAR(LambdaMaxUpperBound(A, 2, 5.56, 20), (7 + std::sqrt(17.0)) / 2, 1e-3);
  std::vector<Interval> B = {Interval(1), Interval(2), Interval(2), Interval(1)};
  EXPECT_FALSE(CholeskyTest(B, 2, 0, &L));
  EXPECT_EQ(LambdaMinLowerBound(B, 2, -1), -INFINITY);
  EXPECT_GE(SymmetricNormUpperBound(B, 2, 3), 3);
  // Random interval matrices: the bounds hold for matrices drawn from them.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    Eigen::MatrixXd G = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
    const Eigen::MatrixXd C = G * G.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const double rad = 0.02 * std::abs(u(rng));
    std::vector<Interval> X(n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double c = 0.5 * (C(i, j) + C(j, i));
        X[i * n + j] = Interval(c - rad, c + rad);
      }
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C, Eigen::EigenvaluesOnly).eigenvalues();
    const double lo = LambdaMinLowerBound(X, n, ev[0]);
    const double hi = LambdaMaxUpperBound(X, n, ev[n - 1]);
    for (int d = 0; d < 20; ++d) {
      Eigen::MatrixXd S = C;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) S(i, j) = S(j, i) = 0.5 * (C(i, j) + C(j, i)) + rad * u(rng);
      const Eigen::VectorXd e =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
      ASSERT_LE(lo, e[0] * (1 + 1e-12)) << trial;
      ASSERT_GE(hi, e[n - 1] * (1 - 1e-12)) << trial;
    }
  }
}

// An expression of three coordinates of a box, in Taylor forms and in
// double: every value at a point of the box lies in the form's range, and
// the forms' excess over the range sampled on a grid falls faster than the
// box's size (a third-order remainder, less the grid's own shortfall).
TEST(IntervalLayer, TaylorFormsHoldTheirExpressions) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const auto f = [](double x, double y, double z) {
    return x * y + z * z / (1 + x * x) + std::sqrt(2 + y * z) - 1 / (3 + x * y * z);
  };
  double excess_prev = INFINITY;
  for (double r : {0.4, 0.2, 0.1, 0.05}) {
    double worst_excess = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const double c[3] = {2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1};
      FastInterval range;
      {
        RoundingGuard guard;
        Taylor2 v[3];
        for (int k = 0; k < 3; ++k) v[k] = Taylor2::Variable(FastInterval(c[k]), FastInterval(r), FastInterval(0), k, FastInterval(0));
        const Taylor2 t = v[0] * v[1] + Square(v[2]) / (Taylor2(1) + Square(v[0])) +
                          Sqrt(Taylor2(2) + v[1] * v[2]) -
                          Taylor2(1) / (Taylor2(3) + v[0] * v[1] * v[2]);
        range = t.Range();
      }
      double smin = INFINITY, smax = -INFINITY;
      for (int s = 0; s < 11 * 11 * 11; ++s) {  // a grid with the box's corners
        const double x = c[0] + r * (s % 11 / 5.0 - 1), y = c[1] + r * (s / 11 % 11 / 5.0 - 1),
                     z = c[2] + r * (s / 121 / 5.0 - 1);
        const double v = f(x, y, z);
        ASSERT_TRUE(Holds(range, v)) << r << " " << x << " " << y << " " << z;
        smin = std::min(smin, v);
        smax = std::max(smax, v);
      }
      worst_excess = std::max(worst_excess, (range.sup() - range.inf()) - (smax - smin));
    }
    std::printf("half width %.2f: largest excess of the range over the samples' %.3g\n", r,
                worst_excess);
    if (std::isfinite(excess_prev)) {
      EXPECT_LT(worst_excess, excess_prev / 2.5) << r;
    }
    excess_prev = worst_excess;
  }
}

// Plain interval joints over the box [lo, hi]: sin and cos of a revolute
// joint enclosed, a prismatic joint's position its interval.
model::FrameDynamics::Joints<Interval> BoxJoints(const model::RobotModel& model,
                                                 const std::vector<double>& lo,
                                                 const std::vector<double>& hi) {
  const int n = model.num_dofs();
  model::FrameDynamics::Joints<Interval> ji;
  ji.sin.assign(n, Interval(0));
  ji.cos.assign(n, Interval(1));
  ji.q.assign(n, Interval(0));
  for (int k = 0; k < n; ++k) {
    if (model.dofs()[k].type == model::JointType::kRevolute)
      model::EncloseSinCos(lo[k], hi[k], &ji.sin[k], &ji.cos[k]);
    else
      ji.q[k] = Interval(lo[k], hi[k]);
  }
  return ji;
}

std::unique_ptr<model::RobotModel> Robot(const std::string& which) { return test::LoadTestRobot(which); }

// A random box of the joint box: its centre uniform, each half width
// log-uniform in [1e-4, max_half] (clipped to the joint box).
void RandomBox(const std::vector<double>& lo, const std::vector<double>& hi, double max_half,
               std::mt19937_64& rng, std::vector<double>* blo, std::vector<double>* bhi) {
  std::uniform_real_distribution<double> u(0, 1);
  const size_t n = lo.size();
  blo->resize(n);
  bhi->resize(n);
  for (size_t k = 0; k < n; ++k) {
    const double c = lo[k] + u(rng) * (hi[k] - lo[k]);
    const double h = std::exp(std::log(1e-4) + u(rng) * (std::log(max_half) - std::log(1e-4)));
    (*blo)[k] = std::max(lo[k], c - h);
    (*bhi)[k] = std::min(hi[k], c + h);
  }
}

// M, g and every hull vertex's Jacobian (in its body's frame) of the model
// at 10,000 random points, each of a random box, inside the enclosures of the
// box: plain intervals and the Taylor forms.
TEST(IntervalLayer, EnclosuresOfMGAndJacobiansHoldTheModelsValues) {
  std::vector<std::unique_ptr<model::RobotModel>> robots;
  for (const char* name : {"m545", "tree", "arm", "ur5"})
    if (auto r = Robot(name)) robots.push_back(std::move(r));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  long points = 0, values = 0;
  for (int s = 0; s < 10000; ++s) {
    const model::RobotModel& model = *robots[s % robots.size()];
    const model::FrameDynamics fd(model);
    const int n = model.num_dofs();
    std::vector<double> lo, hi, blo, bhi;
    std::string why;
    ASSERT_TRUE(JointBox(model, &lo, &hi, &why)) << why;
    RandomBox(lo, hi, 0.1, rng, &blo, &bhi);
    Eigen::VectorXd q(n);
    for (int k = 0; k < n; ++k) q[k] = blo[k] + u(rng) * (bhi[k] - blo[k]);
    // The model's values at q.
    auto data = model.MakeData();
    model.SetState(q, Eigen::VectorXd::Zero(n), data.get());
    Eigen::MatrixXd M;
    Eigen::VectorXd g;
    model.CalcDynamicsTerms(*data, &M, &g, nullptr);
    // Plain intervals over the box.
    const model::FrameDynamics::Joints<Interval> ji = BoxJoints(model, blo, bhi);
    model::FrameDynamics::Frames<Interval> fi;
    fd.CalcFrames(ji, &fi);
    std::vector<Interval> Mi, gi;
    fd.CalcTerms(fi, &Mi, &gi, nullptr, nullptr);
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(Holds(gi[i], g[i])) << "g_" << i << " box " << s;
      for (int j = 0; j < n; ++j) ASSERT_TRUE(Holds(Mi[i * n + j], M(i, j))) << "M " << s;
    }
    // Taylor forms over the box.
    const BoxAngles angles = EncloseBoxAngles(model, blo.data(), bhi.data());
    std::vector<FastInterval> Mt(n * n), gt(n);
    std::vector<std::vector<std::vector<FastInterval>>> Jt(fd.bodies().size());
    {
      RoundingGuard guard;
      const auto joints = JointFormsOverBox<Taylor2>(model, blo.data(), bhi.data(), angles);
      model::FrameDynamics::Frames<Taylor2> ft;
      fd.CalcFrames(joints, &ft);
      std::vector<Taylor2> M2, g2;
      fd.CalcTerms(ft, &M2, &g2, nullptr, nullptr);
      for (int e = 0; e < n * n; ++e) Mt[e] = M2[e].Range();
      for (int i = 0; i < n; ++i) gt[i] = g2[i].Range();
      for (size_t b = 0; b < fd.bodies().size(); ++b)
        for (const Eigen::Vector3d& p : fd.bodies()[b].points) {
          std::vector<model::Vec3<Taylor2>> J;
          fd.CalcPointJacobian(ft, static_cast<int>(b), {Taylor2(p[0]), Taylor2(p[1]), Taylor2(p[2])}, &J);
          std::vector<FastInterval> flat;
          for (const auto& col : J)
            for (int x = 0; x < 3; ++x) flat.push_back(col[x].Range());
          Jt[b].push_back(flat);
        }
    }
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(Holds(gt[i], g[i])) << "Taylor g_" << i << " box " << s;
      for (int j = 0; j < n; ++j) ASSERT_TRUE(Holds(Mt[i * n + j], M(i, j))) << "Taylor M " << s;
    }
    values += 2 * (n * n + n);
    // Jacobians: the model's world Jacobian turned into the body's frame.
    std::vector<model::Vec3<Interval>> J;
    for (size_t b = 0; b < fd.bodies().size(); ++b) {
      const model::FrameDynamics::Body& body = fd.bodies()[b];
      const Eigen::Matrix3d R_WB = model.body_pose(*data, body.body).linear();
      for (size_t v = 0; v < body.points.size(); ++v) {
        const Eigen::Vector3d& p = body.points[v];
        Eigen::Matrix3Xd Jw;
        model.CalcPointJacobian(*data, body.body, model.CalcPointPosition(*data, body.body, p), &Jw);
        const Eigen::Matrix3Xd Jb = R_WB.transpose() * Jw;
        fd.CalcPointJacobian(fi, static_cast<int>(b), {Interval(p[0]), Interval(p[1]), Interval(p[2])}, &J);
        for (size_t c = 0; c < body.chain.size(); ++c)
          for (int x = 0; x < 3; ++x) {
            ASSERT_TRUE(Holds(J[c][x], Jb(x, body.chain[c]))) << "J box " << s;
            ASSERT_TRUE(Holds(Jt[b][v][c * 3 + x], Jb(x, body.chain[c]))) << "Taylor J box " << s;
            values += 2;
          }
      }
    }
    ++points;
  }
  std::printf("%ld points of random boxes over %zu robots: %ld values inside their enclosures\n",
              points, robots.size(), values);
  EXPECT_EQ(points, 10000);
}

// As boxes shrink about a point, the enclosures of M shrink: the plain
// intervals' widths at least as fast as the box (first order), the Taylor
// forms' excess over the sampled range of M faster than the box (second
// order and up, less the samples' own shortfall).
TEST(IntervalLayer, EnclosureWidthsShrinkWithTheBox) {
  const auto model = model::RobotModel(model::LoadRobotDescription(model::BuiltinRobotPath()));
  const model::FrameDynamics fd(model);
  const int n = model.num_dofs();
  const std::vector<double> c = {0.3, 0.5, 0.1, 0.8, -0.5};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  double prev_width = INFINITY, prev_excess = INFINITY;
  for (double r : {0.08, 0.04, 0.02, 0.01}) {
    std::vector<double> lo(n), hi(n);
    for (int k = 0; k < n; ++k) lo[k] = c[k] - r, hi[k] = c[k] + r;
    const model::FrameDynamics::Joints<Interval> ji = BoxJoints(model, lo, hi);
    model::FrameDynamics::Frames<Interval> fi;
    fd.CalcFrames(ji, &fi);
    std::vector<Interval> Mi;
    fd.CalcTerms(fi, &Mi, nullptr, nullptr, nullptr);
    const BoxAngles angles = EncloseBoxAngles(model, lo.data(), hi.data());
    std::vector<FastInterval> Mt(n * n);
    {
      RoundingGuard guard;
      const auto joints = JointFormsOverBox<Taylor2>(model, lo.data(), hi.data(), angles);
      model::FrameDynamics::Frames<Taylor2> ft;
      fd.CalcFrames(joints, &ft);
      std::vector<Taylor2> M2;
      fd.CalcTerms(ft, &M2, nullptr, nullptr, nullptr);
      for (int e = 0; e < n * n; ++e) Mt[e] = M2[e].Range();
    }
    // The sampled range of each entry: the box's corners and random points.
    std::vector<double> smin(n * n, INFINITY), smax(n * n, -INFINITY);
    auto data = model.MakeData();
    for (int s = 0; s < 3000 + (1 << n); ++s) {
      Eigen::VectorXd q(n);
      for (int k = 0; k < n; ++k) q[k] = c[k] + r * (s < (1 << n) ? ((s >> k) & 1 ? 1 : -1) : u(rng));
      model.SetState(q, Eigen::VectorXd::Zero(n), data.get());
      Eigen::MatrixXd M;
      model.CalcMassMatrix(*data, &M);
      for (int e = 0; e < n * n; ++e) {
        smin[e] = std::min(smin[e], M(e / n, e % n));
        smax[e] = std::max(smax[e], M(e / n, e % n));
      }
    }
    double width = 0, excess = 0;
    for (int e = 0; e < n * n; ++e) {
      width = std::max(width, Mi[e].sup() - Mi[e].inf());
      excess = std::max(excess, (Mt[e].sup() - Mt[e].inf()) - (smax[e] - smin[e]));
    }
    std::printf("half width %.3f: intervals' widest entry of M %.4g kg m^2, Taylor forms' "
                "largest excess over the samples %.4g\n", r, width, excess);
    EXPECT_LT(width, prev_width / 1.9) << r;
    EXPECT_LT(excess, prev_excess / 2.5) << r;
    prev_width = width;
    prev_excess = excess;
  }
}

// BoxTerms: the bound of every quantity over a box is at least its value at
// every point of the box.
TEST(IntervalLayer, BoxBoundsHoldAtEveryPointOfTheBox) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0, 1);
  for (const char* name : {"m545", "arm", "tree"}) {
    const auto model = Robot(name);
    const BoxTerms terms(*model, 1000);
    const int n = model->num_dofs();
    std::vector<double> lo, hi, blo, bhi;
    std::string why;
    ASSERT_TRUE(JointBox(*model, &lo, &hi, &why));
    const std::vector<char> active(terms.num_objectives(), 1);
    int boxes = 0;
    for (int b = 0; b < 150; ++b) {
      RandomBox(lo, hi, 0.05, rng, &blo, &bhi);
      Eigen::VectorXd c(n);
      for (int k = 0; k < n; ++k) c[k] = 0.5 * (blo[k] + bhi[k]);
      std::vector<double> values, upper(terms.num_objectives(), -1);
      BoxTerms::Estimates est;
      ASSERT_TRUE(terms.EvaluatePoint(c, &values, &est));
      terms.EvaluateBox(blo.data(), bhi.data(), active, est, &upper);
      if (!std::isfinite(upper[0])) continue;  // a box too wide to show M positive definite
      ++boxes;
      for (int s = 0; s < 20; ++s) {
        Eigen::VectorXd q(n);
        for (int k = 0; k < n; ++k) q[k] = blo[k] + u(rng) * (bhi[k] - blo[k]);
        ASSERT_TRUE(terms.EvaluatePoint(q, &values, &est));
        for (int j = 0; j < terms.num_objectives(); ++j)
          ASSERT_LE(values[j], upper[j] * (1 + 1e-12) + 1e-12)
              << name << " " << terms.ObjectiveName(j) << " box " << b;
      }
    }
    std::printf("%s: %d boxes bounded at 20 points each\n", name, boxes);
    EXPECT_GT(boxes, 100) << name;
  }
}

}  // namespace
}  // namespace apverify::analysis::bounds
