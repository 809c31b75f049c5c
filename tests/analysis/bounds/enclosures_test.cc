// The verified enclosures (analysis/bounds/enclosures.h) against the sampled
// estimator (analysis/bounds/sampled_data.h: the model's own Jacobians,
// central differences, polarization of c; code independent of the
// enclosures'): every bound at least the largest of 100,000 random samples
// and of a local ascent from the best of them, on the M545 at Table 1's
// V_c_hat and on an arm with a continuous joint; the same result on any
// number of threads; the peak of the sampled-data bound they give at 1 kHz.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/bounds/enclosures.h"
#include "analysis/bounds/sampled_data.h"
#include "model/description.h"
#include "model/robot_model.h"
#include "model/robot_source.h"

namespace apverify::analysis {
namespace {

using bounds::EncloseModel;
using bounds::EnclosureOptions;
using bounds::ModelEnclosure;

// The fields of SampledDataMaxima a bound is taken of, by name.
struct Field {
  const char* name;
  double SampledDataMaxima::*value;
};
const Field kFields[] = {{"v_q", &SampledDataMaxima::v_q},
                         {"v_d", &SampledDataMaxima::v_d},
                         {"L_J", &SampledDataMaxima::jacobian_lipschitz},
                         {"L_g", &SampledDataMaxima::g_lipschitz},
                         {"a_d", &SampledDataMaxima::a_d},
                         {"a_q", &SampledDataMaxima::a_q},
                         {"P", &SampledDataMaxima::free_power}};

SampledDataMaxima At(const model::RobotModel& model, double E, const Eigen::VectorXd& q) {
  return MaximaOverConfigurations(model, E, {q});
}

// Holds the verified maxima against 100,000 seeded samples and a coordinate
// ascent (step halving, within the joint box) from the three best samples
// of each quantity. The sampled Lipschitz constants are central
// differences (step 1e-6): within 1e-6 of the derivative's norm.
void ExpectAboveSamplesAndAscent(const model::RobotModel& model, double E, const ModelEnclosure& e,
                                 int samples, uint64_t seed) {
  const SampledDataMaxima verified = MaximaFromEnclosure(e, model);
  ASSERT_TRUE(verified.computed) << verified.why_not;
  const int n = model.num_dofs();
  std::vector<double> lo, hi;
  std::string why;
  ASSERT_TRUE(bounds::JointBox(model, &lo, &hi, &why));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int nf = static_cast<int>(std::size(kFields));
  std::vector<double> best(nf, 0);
  std::vector<std::vector<std::pair<double, Eigen::VectorXd>>> top(nf);
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd q(n);
    for (int k = 0; k < n; ++k) q[k] = lo[k] + u(rng) * (hi[k] - lo[k]);
    const SampledDataMaxima m = At(model, E, q);
    for (int f = 0; f < nf; ++f) {
      const double v = m.*kFields[f].value;
      best[f] = std::max(best[f], v);
      auto& t = top[f];
      if (t.size() < 3 || v > t.back().first) {
        t.push_back({v, q});
        std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        if (t.size() > 3) t.pop_back();
      }
    }
  }
  std::vector<double> ascent = best;
  for (int f = 0; f < nf; ++f)
    for (auto [v, q] : top[f]) {
      double step = 0.1;
      while (step > 1e-5) {
        bool moved = false;
        for (int k = 0; k < n; ++k)
          for (double sign : {1.0, -1.0}) {
            Eigen::VectorXd x = q;
            x[k] = std::clamp(x[k] + sign * step * (hi[k] - lo[k]), lo[k], hi[k]);
            const double w = At(model, E, x).*kFields[f].value;
            if (w > v) v = w, q = x, moved = true;
          }
        if (!moved) step /= 2;
      }
      ascent[f] = std::max(ascent[f], v);
    }
  for (int f = 0; f < nf; ++f) {
    const double bound = verified.*kFields[f].value;
    const double slack = (f == 2 || f == 3) ? 1e-6 : 1e-9;
    std::printf("  %-4s largest sample %-12.6g ascent %-12.6g verified bound %-12.6g (+%.2f %%)\n",
                kFields[f].name, best[f], ascent[f], bound, 100 * (bound / ascent[f] - 1));
    EXPECT_GE(bound, best[f] * (1 - slack)) << kFields[f].name;
    EXPECT_GE(bound, ascent[f] * (1 - slack)) << kFields[f].name;
  }
}

TEST(Enclosures, M545AtTable1AboveEverySampleAndAscent) {
  const model::RobotModel model(model::LoadRobotDescription(model::BuiltinRobotPath()));
  const ApPlusParams p;  // Table 1
  const double E = p.VcHat();
  const auto t0 = std::chrono::steady_clock::now();
  const ModelEnclosure e = EncloseModel(model, E);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(e.computed) << e.why_not;
  EXPECT_EQ(e.open_boxes, 0);
  std::printf("M545 at E = %g J: %ld boxes, %.1f s, largest gap bound / sample %.3f\n", E, e.boxes,
              seconds, e.largest_gap);
  ExpectAboveSamplesAndAscent(model, E, e, 100000, 21);
  const SampledDataMaxima m = MaximaFromEnclosure(e, model);
  const SampledDataBound b = BoundSampledData(m, Method::kApPlus, p, 1000);
  std::printf("  %s\n", DescribeSampledData(m, b).c_str());
  EXPECT_TRUE(std::isfinite(b.peak));
  EXPECT_GT(b.min_rate, 0);
}

model::RobotModel ContinuousArm() {
  model::RobotSource s;
  s.path = std::string(APVERIFY_TEST_DATA_DIR) + "/urdf/arm.urdf";
  s.package_paths = {std::string(APVERIFY_TEST_DATA_DIR) + "/urdf/arm_pkg"};
  s.use_ros_package_path = false;
  return model::RobotModel(model::LoadRobot(s));
}

// tests/data/urdf/arm.urdf: j1 continuous (enclosed over one turn through its
// sine and cosine), j2 revolute, j3 prismatic.
TEST(Enclosures, ArmWithAContinuousJointAboveEverySampleAndAscent) {
  const model::RobotModel model = ContinuousArm();
  ASSERT_EQ(model.num_dofs(), 3);
  std::vector<double> lo, hi;
  std::string why;
  ASSERT_TRUE(bounds::JointBox(model, &lo, &hi, &why));
  EXPECT_DOUBLE_EQ(lo[0], -3.14159265358979323846);  // +-2 pi: one turn
  EXPECT_DOUBLE_EQ(hi[0], 3.14159265358979323846);
  const ModelEnclosure e = EncloseModel(model, 20);
  ASSERT_TRUE(e.computed) << e.why_not;
  EXPECT_EQ(e.open_boxes, 0);
  std::printf("arm at E = 20 J: %ld boxes, %.2f s, largest gap %.3f\n", e.boxes, e.seconds,
              e.largest_gap);
  ExpectAboveSamplesAndAscent(model, 20, e, 100000, 22);
}

// The UR5 of ../shared/robots (skipped where that folder is absent), its
// joints restricted to `half` [rad] about a pose of the workspace, as a
// robot's position_limits would (half <= 0: its own +-2 pi ranges, one turn
// each for the enclosure).
std::unique_ptr<model::RobotModel> Ur5(double half) {
  const std::string robots = APVERIFY_SHARED_ROBOTS_DIR;
  const std::string ur = robots + "/example-robot-data/robots/ur_description";
  if (!std::filesystem::is_directory(ur)) return nullptr;
  model::RobotSource s;
  s.use_ros_package_path = false;
  s.path = ur + "/urdf/ur5_robot.urdf";
  s.srdf = ur + "/srdf/ur5.srdf";
  s.package_paths = {robots};
  model::RobotDescription d = model::LoadRobot(s);
  const double pose[] = {0.3, -1.2, 1.5, -1.9, -1.57, 0.4};
  int k = 0;
  for (model::JointDescription& j : d.joints) {
    if (j.type == model::JointType::kFixed) continue;
    if (half > 0) j.lower = pose[k] - half, j.upper = pose[k] + half;
    ++k;
  }
  return std::make_unique<model::RobotModel>(d);
}

// In a box of +-0.15 rad per joint the UR5's six dofs are resolved (M shown
// positive definite on every box, every bound within its tolerance of the
// largest sample), at the shipped UR5 parameters' V_c_hat = 10 J.
TEST(Enclosures, Ur5InAWorkCellBoxAboveEverySampleAndAscent) {
  const auto model = Ur5(0.15);
  if (!model) GTEST_SKIP() << "../shared/robots is absent";
  ASSERT_EQ(model->num_dofs(), 6);
  const ModelEnclosure e = EncloseModel(*model, 10);
  ASSERT_TRUE(e.computed) << e.why_not;
  EXPECT_FALSE(e.gave_up);
  EXPECT_EQ(e.open_boxes, 0);
  std::printf("UR5 (+-0.15 rad) at E = 10 J: %ld boxes, %.2f s, largest gap %.3f\n", e.boxes,
              e.seconds, e.largest_gap);
  ExpectAboveSamplesAndAscent(*model, 10, e, 30000, 23);  // 100,000: 70 s, in the benchmark
}

// Over its own joint box (six turns of 2 pi) the UR5 is not resolved: the
// interval Cholesky needs boxes below about 0.4 rad in five dofs (a million
// of them), so the branch and bound stops, says so, and bounds nothing (the
// certification then labels the precondition "estimated").
TEST(Enclosures, Ur5OverItsWholeJointBoxIsNotResolvedAndSaysSo) {
  const auto model = Ur5(0);
  if (!model) GTEST_SKIP() << "../shared/robots is absent";
  const ModelEnclosure e = EncloseModel(*model, 10);
  ASSERT_TRUE(e.computed) << e.why_not;
  EXPECT_TRUE(e.gave_up);
  EXPECT_GT(e.open_boxes, 0);
  std::printf("UR5 (own ranges) at E = 10 J: stopped after %ld boxes, %.1f s, %ld open\n",
              e.boxes, e.seconds, e.open_boxes);
  const SampledDataMaxima m = MaximaFromEnclosure(e, *model);
  EXPECT_FALSE(std::isfinite(m.v_q) && std::isfinite(m.free_power));
  EXPECT_THAT(bounds::DescribeEnclosure(e), ::testing::HasSubstr("stopped: after "));
}

// The branch and bound's generations are merged in a fixed order: the same
// boxes and bounds, bit for bit, on one thread or two.
TEST(Enclosures, TheResultDoesNotDependOnTheThreads) {
  const model::RobotModel model = ContinuousArm();
  EnclosureOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const ModelEnclosure a = EncloseModel(model, 20, one), b = EncloseModel(model, 20, two);
  ASSERT_EQ(a.quantities.size(), b.quantities.size());
  EXPECT_EQ(a.boxes, b.boxes);
  for (size_t j = 0; j < a.quantities.size(); ++j) {
    EXPECT_EQ(a.quantities[j].bound, b.quantities[j].bound) << a.quantities[j].name;
    EXPECT_EQ(a.quantities[j].sampled, b.quantities[j].sampled) << a.quantities[j].name;
  }
}

}  // namespace
}  // namespace apverify::analysis
