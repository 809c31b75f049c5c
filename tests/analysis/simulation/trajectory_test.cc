// Reference trajectories: zero-order hold, linear and pchip (Fritsch-Carlson)
// interpolation, their derivatives, the hold outside the range, bad input.
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/simulation/trajectory.h"

namespace apverify::analysis {
namespace {

using Eigen::VectorXd;

VectorXd V(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index k = 0;
  for (double x : values) v[k++] = x;
  return v;
}

// Random waypoints: increasing times with random gaps, values in [-2, 2].
Trajectory RandomTrajectory(std::mt19937_64* rng, int n, int dim, Interpolation interp) {
  std::uniform_real_distribution<double> gap(0.2, 1.5), val(-2, 2);
  std::vector<double> t;
  std::vector<VectorXd> v;
  double now = gap(*rng);
  for (int k = 0; k < n; ++k) {
    t.push_back(now);
    now += gap(*rng);
    VectorXd x(dim);
    for (int i = 0; i < dim; ++i) x[i] = val(*rng);
    v.push_back(x);
  }
  return Trajectory(t, v, interp);
}

// The names round-trip and unknown names are refused.
TEST(Trajectory, InterpolationNames) {
  for (Interpolation i :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kPchip}) {
    Interpolation out = Interpolation::kConstant;
    ASSERT_TRUE(ParseInterpolation(ToString(i), &out));
    EXPECT_EQ(out, i);
  }
  Interpolation out = Interpolation::kLinear;
  EXPECT_FALSE(ParseInterpolation("spline", &out));
  EXPECT_EQ(out, Interpolation::kLinear);
}

// Every interpolation passes through every waypoint.
TEST(Trajectory, PassesThroughWaypoints) {
  const uint64_t seed = 11;
  std::mt19937_64 rng(seed);
  for (Interpolation interp :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kPchip}) {
    for (int n : {1, 2, 3, 7}) {
      const Trajectory traj = RandomTrajectory(&rng, n, 3, interp);
      VectorXd x(3);
      for (int k = 0; k < n; ++k) {
        traj.Evaluate(traj.times()[k], &x);
        EXPECT_LE((x - traj.values()[k]).norm(), 1e-12)
            << ToString(interp) << " n " << n << " k " << k << " seed " << seed;
      }
    }
  }
}

// Rate and acceleration match central finite differences of the value inside segments.
TEST(Trajectory, DerivativesMatchFiniteDifferences) {
  const uint64_t seed = 12;
  std::mt19937_64 rng(seed);
  const double h = 1e-5;
  for (Interpolation interp : {Interpolation::kLinear, Interpolation::kPchip}) {
    for (int n : {2, 3, 6}) {
      const Trajectory traj = RandomTrajectory(&rng, n, 2, interp);
      VectorXd x(2), xp(2), xm(2), v(2), a(2), vp(2), vm(2);
      for (int k = 0; k + 1 < n; ++k) {
        for (double s : {0.1, 0.35, 0.5, 0.8}) {
          const double t = traj.times()[k] + s * (traj.times()[k + 1] - traj.times()[k]);
          traj.Evaluate(t, &x, &v, &a);
          traj.Evaluate(t + h, &xp, &vp);
          traj.Evaluate(t - h, &xm, &vm);
          const VectorXd v_fd = (xp - xm) / (2 * h);
          const VectorXd a_fd = (vp - vm) / (2 * h);
          EXPECT_LE((v - v_fd).norm(), 1e-6 * (1 + v.norm()))
              << ToString(interp) << " n " << n << " t " << t << " seed " << seed;
          EXPECT_LE((a - a_fd).norm(), 1e-5 * (1 + a.norm()))
              << ToString(interp) << " n " << n << " t " << t << " seed " << seed;
        }
      }
    }
  }
}

// pchip is monotone on monotone data and stays within each segment's end values.
TEST(Trajectory, PchipMonotoneWithoutOvershoot) {
  const uint64_t seed = 13;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> gap(0.1, 2.0), step(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> t;
    std::vector<VectorXd> v;
    double now = 0, y = 0;
    for (int k = 0; k < 8; ++k) {
      t.push_back(now);
      v.push_back(V({y, -y}));  // increasing and decreasing components
      now += gap(rng);
      // Plateaus and jumps of very different sizes.
      y += (k % 3 == 1) ? 0.0 : std::pow(step(rng), 3) * 5;
    }
    const Trajectory traj(t, v, Interpolation::kPchip);
    VectorXd x(2), rate(2), prev = v.front();
    for (int k = 0; k + 1 < 8; ++k) {
      for (int j = 1; j <= 50; ++j) {
        const double tt = t[k] + (t[k + 1] - t[k]) * j / 50.0;
        traj.Evaluate(tt, &x, &rate);
        EXPECT_GE(x[0], prev[0] - 1e-12) << "trial " << trial << " seed " << seed;
        EXPECT_LE(x[1], prev[1] + 1e-12) << "trial " << trial << " seed " << seed;
        EXPECT_GE(x[0], v[k][0] - 1e-12) << "trial " << trial << " seed " << seed;
        EXPECT_LE(x[0], v[k + 1][0] + 1e-12) << "trial " << trial << " seed " << seed;
        EXPECT_GE(rate[0], -1e-9) << "trial " << trial << " seed " << seed;
        prev = x;
      }
    }
  }
}

// pchip's slope is zero at a local extremum of the data, so it does not overshoot there.
TEST(Trajectory, PchipFlatAtExtremum) {
  const Trajectory traj({0, 1, 2}, {V({0}), V({1}), V({0})}, Interpolation::kPchip);
  VectorXd x(1), v(1);
  traj.Evaluate(1.0, &x, &v);
  EXPECT_DOUBLE_EQ(x[0], 1.0);
  EXPECT_NEAR(v[0], 0.0, 1e-12);
  for (double t = 0; t <= 2; t += 0.01) {
    traj.Evaluate(t, &x);
    EXPECT_LE(x[0], 1.0 + 1e-12) << "t " << t;
    EXPECT_GE(x[0], -1e-12) << "t " << t;
  }
}

// Hand-computed pchip slopes (MATLAB's pchip): interior harmonic mean, end formula.
TEST(Trajectory, PchipSlopesHandComputed) {
  // h = [1, 2], secants [1, 0.5]; interior: w1 = 2*2 + 1 = 5, w2 = 2 + 2 = 4,
  // d1 = 9 / (5/1 + 4/0.5) = 9/13. Start: ((2+2)*1 - 1*0.5)/3 = 7/6.
  // End: ((2*2+1)*0.5 - 2*1)/3 = 1/6.
  const Trajectory traj({0, 1, 3}, {V({0}), V({1}), V({2})}, Interpolation::kPchip);
  VectorXd x(1), v(1);
  traj.Evaluate(0.0, &x, &v);
  EXPECT_NEAR(v[0], 7.0 / 6.0, 1e-12);
  traj.Evaluate(1.0, &x, &v);
  EXPECT_NEAR(v[0], 9.0 / 13.0, 1e-12);
  traj.Evaluate(3.0 - 1e-9, &x, &v);
  EXPECT_NEAR(v[0], 1.0 / 6.0, 1e-7);
}

// With two waypoints pchip is the straight line between them.
TEST(Trajectory, PchipTwoPointsIsLinear) {
  const Trajectory traj({1, 3}, {V({0, 2}), V({4, -2})}, Interpolation::kPchip);
  VectorXd x(2), v(2), a(2);
  traj.Evaluate(2.5, &x, &v, &a);
  EXPECT_NEAR(x[0], 3.0, 1e-12);
  EXPECT_NEAR(x[1], -1.0, 1e-12);
  EXPECT_NEAR(v[0], 2.0, 1e-12);
  EXPECT_NEAR(a.norm(), 0.0, 1e-12);
}

// Linear interpolation: hand-computed value and rate, zero acceleration.
TEST(Trajectory, LinearHandComputed) {
  const Trajectory traj({0, 2, 3}, {V({0}), V({4}), V({1})}, Interpolation::kLinear);
  VectorXd x(1), v(1), a(1);
  traj.Evaluate(0.5, &x, &v, &a);
  EXPECT_DOUBLE_EQ(x[0], 1.0);
  EXPECT_DOUBLE_EQ(v[0], 2.0);
  EXPECT_DOUBLE_EQ(a[0], 0.0);
  traj.Evaluate(2.5, &x, &v, &a);
  EXPECT_DOUBLE_EQ(x[0], 2.5);
  EXPECT_DOUBLE_EQ(v[0], -3.0);
}

// Zero-order hold: the last waypoint passed, zero rate.
TEST(Trajectory, ConstantHolds) {
  const Trajectory traj({0, 1, 2}, {V({5}), V({7}), V({-1})}, Interpolation::kConstant);
  VectorXd x(1), v(1), a(1);
  for (double t : {0.0, 0.3, 0.999}) {
    traj.Evaluate(t, &x, &v, &a);
    EXPECT_EQ(x[0], 5) << "t " << t;
    EXPECT_EQ(v[0], 0) << "t " << t;
    EXPECT_EQ(a[0], 0) << "t " << t;
  }
  traj.Evaluate(1.0, &x);
  EXPECT_EQ(x[0], 7);
  traj.Evaluate(1.7, &x);
  EXPECT_EQ(x[0], 7);
  traj.Evaluate(2.0, &x);
  EXPECT_EQ(x[0], -1);
}

// Before the first and after the last waypoint the value holds, at zero rate and acceleration.
TEST(Trajectory, HoldsOutsideTheRange) {
  const uint64_t seed = 14;
  std::mt19937_64 rng(seed);
  for (Interpolation interp :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kPchip}) {
    const Trajectory traj = RandomTrajectory(&rng, 4, 3, interp);
    VectorXd x(3), v(3), a(3);
    for (double t : {traj.start_time() - 5, traj.start_time() - 1e-9}) {
      traj.Evaluate(t, &x, &v, &a);
      EXPECT_EQ(x, traj.values().front()) << ToString(interp) << " seed " << seed;
      EXPECT_EQ(v.norm(), 0) << ToString(interp);
      EXPECT_EQ(a.norm(), 0) << ToString(interp);
    }
    for (double t : {traj.end_time(), traj.end_time() + 100}) {
      traj.Evaluate(t, &x, &v, &a);
      EXPECT_EQ(x, traj.values().back()) << ToString(interp) << " seed " << seed;
      EXPECT_EQ(v.norm(), 0) << ToString(interp);
      EXPECT_EQ(a.norm(), 0) << ToString(interp);
    }
  }
}

// A single waypoint is a constant; outputs of the wrong size are resized; null outputs are skipped.
TEST(Trajectory, SingleWaypointAndOutputs) {
  const Trajectory traj({1}, {V({1, 2, 3})}, Interpolation::kPchip);
  EXPECT_EQ(traj.dim(), 3);
  VectorXd x, v;  // size 0: resized
  traj.Evaluate(-4, &x, &v, nullptr);
  EXPECT_EQ(x, V({1, 2, 3}));
  EXPECT_EQ(v, V({0, 0, 0}));
  traj.Evaluate(7, nullptr, nullptr, &v);
  EXPECT_EQ(v, V({0, 0, 0}));
}

// Bad input throws: no waypoints, non-increasing times, size mismatches, non-finite values.
TEST(Trajectory, RejectsBadInput) {
  const auto lin = Interpolation::kLinear;
  EXPECT_THROW(Trajectory({}, {}, lin), std::invalid_argument);
  EXPECT_THROW(Trajectory({0, 1}, {V({1})}, lin), std::invalid_argument);
  EXPECT_THROW(Trajectory({0, 0}, {V({1}), V({2})}, lin), std::invalid_argument);
  EXPECT_THROW(Trajectory({1, 0}, {V({1}), V({2})}, lin), std::invalid_argument);
  EXPECT_THROW(Trajectory({0, 1}, {V({1}), V({2, 3})}, lin), std::invalid_argument);
  EXPECT_THROW(Trajectory({0, NAN}, {V({1}), V({2})}, lin), std::invalid_argument);
  EXPECT_THROW(Trajectory({0, 1}, {V({1}), V({INFINITY})}, lin), std::invalid_argument);
  const Trajectory empty;
  EXPECT_TRUE(empty.empty());
  VectorXd x;
  EXPECT_THROW(empty.Evaluate(0, &x), std::logic_error);
}

}  // namespace
}  // namespace apverify::analysis
