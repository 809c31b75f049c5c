// What the tune report shows of a fit, against hand computations: the
// Jacobian Ceres used at the solution (linear metrics, so the difference
// quotients are exact), the interval widths that turn it into per-unit
// sensitivities, the residuals, the limits the fit sits on, and the voxels
// (their centres on the grid, nested consistently at two sizes).
#include <cmath>
#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/tuning/fit.h"
#include "analysis/tuning/reachability.h"
#include "model/description.h"
#include "model/robot_model.h"

namespace apverify::analysis {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// One parameter, E_A,trans in [1000, min(6500, 6800 - 200)] (E_A,max of
// Table 1 fixed), metric E_A,trans / 1000 with an unreachable target: the
// fit ends at s = 1, E_A,trans = 6500 J. Residuals r0 = 2 (6.5 - 100), r1 =
// 0.1 (6500 - 4800) / 4800; d r0/ds = 2 * 5500 / 1000 = 11, d r1/ds = 0.1 *
// 5500 / 4800.
TEST(FitReportTest, JacobianAtTheSolutionHandComputed) {
  TuningProblem p;
  p.free = {{TunedParam::kEATrans, 1000, 6500}};
  p.objectives = {{Metric::kConfigAccess, 100, 2}};
  p.prior_weight = 0.1;
  const MetricFunction f = [](Metric, const ApPlusParams& q) { return q.E_A_trans / 1000; };
  const TuneResult r = Tune(p, f);
  ASSERT_TRUE(r.usable) << r.termination;
  EXPECT_DOUBLE_EQ(r.fitted.E_A_trans, 6500);
  ASSERT_EQ(r.jacobian.rows(), 2);
  ASSERT_EQ(r.jacobian.cols(), 1);
  EXPECT_NEAR(r.jacobian(0, 0), 11.0, 1e-6);
  EXPECT_NEAR(r.jacobian(1, 0), 0.1 * 5500 / 4800, 1e-9);
  ASSERT_EQ(r.residuals.size(), 2);
  EXPECT_NEAR(r.residuals[0], 2 * (6.5 - 100), 1e-9);
  EXPECT_NEAR(r.residuals[1], 0.1 * 1700 / 4800, 1e-12);
  EXPECT_THAT(r.fraction_scale, ElementsAre(5500));
  EXPECT_THAT(ResidualNames(p), ElementsAre("config_access", "prior E_A_trans"));
}

// Two parameters whose intervals depend on each other: E_A,max in [5000,
// min(7500, 8000 - 500)], E_A,trans in [3000, min(7300, E_A,max - 200)];
// metric E_A,trans / 1000 pushes both to s = 1 (7500 J, 7300 J). Moving
// s_max moves E_A,trans's upper end with it: d E_A,trans / d s_max = s_trans
// * 2500 = 2500 J, d E_A,trans / d s_trans = 7300 - 3000 = 4300 J.
TEST(FitReportTest, JacobianFollowsTheDependentInterval) {
  TuningProblem p;
  p.free = {{TunedParam::kEAMax, 5000, 7500}, {TunedParam::kEATrans, 3000, 7300}};
  p.objectives = {{Metric::kPositionAccess, 100, 1}};
  const MetricFunction f = [](Metric, const ApPlusParams& q) { return q.E_A_trans / 1000; };
  const TuneResult r = Tune(p, f);
  ASSERT_TRUE(r.usable) << r.termination;
  EXPECT_DOUBLE_EQ(r.fitted.E_A_max, 7500);
  EXPECT_DOUBLE_EQ(r.fitted.E_A_trans, 7300);
  ASSERT_EQ(r.jacobian.rows(), 3);  // the objective and two prior rows (weight 0)
  EXPECT_NEAR(r.jacobian(0, 0), 2.5, 1e-6);
  EXPECT_NEAR(r.jacobian(0, 1), 4.3, 1e-6);
  EXPECT_NEAR(r.jacobian(1, 0), 0.0, 1e-15);
  EXPECT_THAT(r.fraction_scale, ElementsAre(2500, 4300));
  const auto limits = FindBindingLimits(p, r.fitted);
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_THAT(limits[0], ElementsAre("upper bound 7500", "E_A_max <= alpha d0 - energy_margin = 7500"));
  EXPECT_THAT(limits[1], ElementsAre("upper bound 7300", "E_A_trans <= E_A_max - energy_gap = 7300"));
}

// The limits at hand-made points: Table 1 is interior; the M545 fit's
// corner sits on the energy precondition, the gap and d_end's lower bound.
TEST(FitReportTest, BindingLimitsHandComputed) {
  TuningProblem p;
  p.free = {{TunedParam::kEATrans, 3000, 7800},
            {TunedParam::kEAMax, 5000, 8000},
            {TunedParam::kDEnd, 0.05, 0.18}};
  ApPlusParams q;
  for (const auto& l : FindBindingLimits(p, q)) EXPECT_THAT(l, IsEmpty());
  q.E_A_max = 7500;
  q.E_A_trans = 7300;
  q.d_end = 0.05;
  auto l = FindBindingLimits(p, q);
  EXPECT_THAT(l[0], ElementsAre("E_A_trans <= E_A_max - energy_gap = 7300"));
  EXPECT_THAT(l[1], ElementsAre("E_A_max <= alpha d0 - energy_margin = 7500"));
  EXPECT_THAT(l[2], ElementsAre("lower bound 0.05"));
  q.d_end = 0.18;  // d_start - gap = 0.2 - 0.02 and its upper bound
  l = FindBindingLimits(p, q);
  EXPECT_THAT(l[2], ElementsAre("upper bound 0.18", "d_end <= d_start - distance_gap = 0.18"));
  p.free = {{TunedParam::kAlpha, 5000, 20000}};
  q = ApPlusParams{};
  q.alpha = 7300 / q.d0;  // alpha d0 = E_A_max + 500
  EXPECT_THAT(FindBindingLimits(p, q)[0], ElementsAre(HasSubstr("alpha d0 >= E_A_max + energy_margin")));
}

// Voxel centres lie on the grid ((i + 1/2) edge), are distinct, and nest:
// with the same samples, each 0.25 m voxel lies in one 0.5 m voxel, and each
// 0.5 m voxel's largest d* is the largest of the 0.25 m voxels inside it.
// ReachableVoxels counts what position_access counts.
TEST(FitReportTest, VoxelCentresAreOnTheGridAndNest) {
  const model::RobotModel model(model::LoadRobotDescription(model::BuiltinRobotPath()));
  const int shovel = model.description().FindBody("shovel");
  const Eigen::Vector3d p(0.35, -0.3, 0);
  const StaticSamples fine = SampleConfigurations(model, shovel, p, 300, 0.25, 11);
  const StaticSamples coarse = SampleConfigurations(model, shovel, p, 300, 0.5, 11);
  ASSERT_EQ(fine.voxel_center.size(), fine.voxel_max_d_star.size());
  ASSERT_EQ(coarse.voxel_center.size(), coarse.voxel_max_d_star.size());
  const auto key = [](const Eigen::Vector3d& c, double edge) {
    return std::array<long, 3>{std::lround(c.x() / edge - 0.5), std::lround(c.y() / edge - 0.5),
                               std::lround(c.z() / edge - 0.5)};
  };
  std::map<std::array<long, 3>, double> coarse_max;
  for (size_t i = 0; i < coarse.voxel_center.size(); ++i) {
    const Eigen::Vector3d& c = coarse.voxel_center[i];
    const auto k = key(c, 0.5);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(c[a], (k[a] + 0.5) * 0.5, 1e-12);
    EXPECT_TRUE(coarse_max.emplace(k, coarse.voxel_max_d_star[i]).second) << "repeated voxel";
  }
  std::map<std::array<long, 3>, double> from_fine;
  for (size_t i = 0; i < fine.voxel_center.size(); ++i) {
    const auto k = key(fine.voxel_center[i], 0.25);
    const std::array<long, 3> parent{static_cast<long>(std::floor(k[0] / 2.0)),
                                     static_cast<long>(std::floor(k[1] / 2.0)),
                                     static_cast<long>(std::floor(k[2] / 2.0))};
    double& m = from_fine.emplace(parent, 0.0).first->second;
    m = std::max(m, fine.voxel_max_d_star[i]);
  }
  EXPECT_EQ(from_fine, coarse_max);
  ReachabilitySetup s;
  s.statics = fine;
  const ApPlusParams table1;
  const std::vector<bool> reach = ReachableVoxels(fine, table1);
  const double count = static_cast<double>(std::count(reach.begin(), reach.end(), true));
  EXPECT_DOUBLE_EQ(count / static_cast<double>(reach.size()),
                   EvaluateReachability(s, table1).Hard(Metric::kPositionAccess));
}

}  // namespace
}  // namespace apverify::analysis
