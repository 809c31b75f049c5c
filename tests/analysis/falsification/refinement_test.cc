// The dense refinement of d* between control ticks follows the simulated
// trajectory (analysis/falsification/trajectory_resampler.h), checked
// against resamplings integrated independently (the fast plant's classic RK4
// at a fixed 0.1 ms step) and, to measure what it changed, against the
// straight joint-space chord it replaced.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/options.h"
#include "analysis/falsification/robustness.h"
#include "analysis/falsification/trajectory_resampler.h"
#include "analysis/simulation/plant.h"
#include "analysis/simulation/simulator.h"
#include "tests/analysis/falsification/falsify_fixtures.h"
#include "tests/support/trajectory_dip.h"

namespace apverify::analysis {
namespace {

using test_fixtures::M545;
using test_fixtures::MutantPath;

// Two ticks of a run, 0.1 s apart (10 Hz), on either side of a dip of d*
// along the simulated trajectory: the refinement re-integrates the interval
// from the first tick's state under its held command and finds the dip that
// the ticks' own values miss, at the dense resampling's minimum.
TEST(Refinement, FollowsTheTrajectoryToTheDipBetweenTicks) {
  const model::RobotModel model(M545());
  const uint64_t seed = 7;
  const test_support::DipRun run = test_support::FindDip(model, seed, 0.1, 6, 200);
  ASSERT_TRUE(run.found) << "no dip between ticks found, seed " << seed;
  const TickState& a = run.ticks[run.k];
  const TickState& b = run.ticks[run.k + 1];
  const double da = run.tick_d[run.k], db = run.tick_d[run.k + 1];
  TrajectoryResampler resampler(model);
  Eigen::VectorXd q_min;
  double t_min = NAN;
  const double refined =
      RefineSegmentAlongTrajectory(&resampler, a, da, b, db, true, 32, &q_min, &t_min);
  EXPECT_LT(refined, std::min(da, db) - 0.004) << "seed " << seed << " attempt " << run.attempts;
  EXPECT_NEAR(refined, run.true_min, 1e-3) << "seed " << seed << " attempt " << run.attempts;
  EXPECT_GE(refined, run.run_min - 1e-6) << "seed " << seed;  // never below the trajectory's
  EXPECT_GT(t_min, a.t);
  EXPECT_LT(t_min, b.t);
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  EXPECT_NEAR(test_support::FastDistance(model, data.get(), &prox, q_min), refined, 1e-9);
}

// The resampled interval is the trajectory: under the held command its
// samples match an independent fixed-step RK4 integration (0.01 ms) to 1e-7
// and it lands on the next state; for a continuous-control run the Hermite
// interpolant reproduces a cubic q(t) exactly.
TEST(Refinement, ResamplerFollowsTheIntegratedTrajectory) {
  const model::RobotModel model(M545());
  const int n = model.num_dofs();
  TickState a;
  a.t = 0.3;
  a.q = (Eigen::VectorXd(n) << 0.2, 0.6, -0.5, 0.4, -0.8).finished();
  a.qdot = (Eigen::VectorXd(n) << 0.3, -0.4, 0.5, -0.2, 0.6).finished();
  auto data = model.MakeData();
  model.SetState(a.q, a.qdot, data.get());
  model.CalcGravityCompensation(*data, &a.f_applied);
  a.f_applied *= 0.9;
  FastPlant rk4(model, FastPlant::Method::kRk4, 1e-6, 1e-5);
  rk4.Reset(a.t, a.q, a.qdot);
  TickState b = a;
  const double h = 0.02;
  ASSERT_TRUE(rk4.AdvanceTo(a.t + h, a.f_applied));
  b.t = a.t + h;
  b.q = rk4.q();
  b.qdot = rk4.qdot();
  TrajectoryResampler resampler(model);
  ASSERT_TRUE(resampler.Resample(a, b, true, 8));
  rk4.Reset(a.t, a.q, a.qdot);
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(rk4.AdvanceTo(resampler.time(i), a.f_applied));
    EXPECT_LT((resampler.q().col(i) - rk4.q()).lpNorm<Eigen::Infinity>(), 1e-7) << "sample " << i;
    EXPECT_LT((resampler.qdot().col(i) - rk4.qdot()).lpNorm<Eigen::Infinity>(), 1e-6)
        << "sample " << i;
  }
  EXPECT_LT(resampler.end_gap().lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_DOUBLE_EQ(resampler.time(7), b.t);

  // q(t) = c0 + c1 t + c2 t^2 + c3 t^3 per dof, sampled at both ends.
  const Eigen::VectorXd c0 = a.q, c1 = a.qdot, c2 = Eigen::VectorXd::Constant(n, 0.7),
                        c3 = Eigen::VectorXd::Constant(n, -1.3);
  const auto q_at = [&](double t) { return Eigen::VectorXd(c0 + t * c1 + t * t * c2 + t * t * t * c3); };
  const auto v_at = [&](double t) { return Eigen::VectorXd(c1 + 2 * t * c2 + 3 * t * t * c3); };
  TickState c{0.0, q_at(0), v_at(0), a.f_applied}, d{0.25, q_at(0.25), v_at(0.25), a.f_applied};
  ASSERT_TRUE(resampler.Resample(c, d, false, 5));
  for (int i = 0; i < 5; ++i) {
    EXPECT_LT((resampler.q().col(i) - q_at(resampler.time(i))).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_LT((resampler.qdot().col(i) - v_at(resampler.time(i))).lpNorm<Eigen::Infinity>(),
              1e-11);
  }
}

// The chord refinement this replaced (golden section on q_a + s (q_b - q_a)),
// kept here only to measure against.
double ChordMinimum(const model::RobotModel& model, model::ModelData* data,
                    model::Proximity* prox, const Eigen::VectorXd& qa, double da,
                    const Eigen::VectorXd& qb, double db, int steps) {
  double best = std::min(da, db);
  auto f = [&](double s) {
    const double d = test_support::FastDistance(model, data, prox, qa + s * (qb - qa));
    best = std::min(best, d);
    return d;
  };
  const double r = (std::sqrt(5.0) - 1) / 2;
  double lo = 0, hi = 1, s1 = hi - r * (hi - lo), s2 = lo + r * (hi - lo);
  double f1 = f(s1), f2 = f(s2);
  for (int i = 2; i < steps; ++i) {
    if (f1 <= f2) hi = s2, s2 = s1, f2 = f1, s1 = hi - r * (hi - lo), f1 = f(s1);
    else lo = s1, s1 = s2, f1 = f2, s2 = lo + r * (hi - lo), f2 = f(s2);
  }
  return best;
}

// 30 seeded random inputs of the 10 Hz mutant (the measurement): at
// every interval the refinement refines (both around each local minimum of
// the ticks' d* below d0), its minimum is never below a 100x finer
// resampling of the trajectory, and misses that resampling's minimum by at
// most 1 mm (at 12 samples per interval; the chord missed it by more than
// 1 mm in most runs, by centimetres in some). Printed: both refinements'
// misses.
TEST(Refinement, TenHertzMutantRefinedAlongTheTrajectory) {
  Scenario s = LoadScenario(MutantPath("ap_plus_low_rate.yaml"));
  FalsifierOptions fo;
  fo.plant = PlantChoice::kFast;
  fo.space.control_points = 3;
  fo.space.effort_fraction = 0.5;
  s = SearchScenario(s, fo);
  const model::RobotModel& model = *s.model;
  const InputMapping mapping(s, model, fo.space);
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  FastPlant fine(model, FastPlant::Method::kRk4, 1e-6, 1e-4);
  const double d0 = MethodD0(s);
  constexpr int kRuns = 30, kFiner = 100, kSteps = 12;
  int chord_misses = 0, trajectory_misses = 0, refined_runs = 0;
  double worst_chord = 0, worst_trajectory = 0;
  std::mt19937_64 rng(3);
  for (int run = 0; run < kRuns; ++run) {
    Eigen::VectorXd x(mapping.dim());
    for (int i = 0; i < x.size(); ++i) x[i] = std::uniform_real_distribution<double>(0, 1)(rng);
    auto controller = mapping.MakeController(x);
    std::vector<TickState> ticks;
    std::vector<double> d;
    RefinedDistance refined(&model, d0, kSteps);
    SimulationOptions so;
    so.record_trace = false;
    so.controller = controller.get();
    so.on_tick = [&](const TraceRow& row) {
      ticks.push_back({row.t, row.q, row.qdot, row.f_applied});
      d.push_back(row.diag.d_star);
      refined.Observe(row.t, row.q, row.qdot, row.f_applied, row.diag.d_star);
    };
    const SimulationResult r = Simulate(s, so);
    if (!r.completed || refined.refinements() == 0) continue;
    ++refined_runs;
    // The refined intervals, as RefinedDistance picks them; per interval the
    // trajectory's minimum by the fine resampling, and the chord's.
    double fine_min = INFINITY, chord_min = INFINITY;
    for (size_t k = 1; k + 1 < ticks.size(); ++k) {
      if (!(d[k] < d0 && d[k] <= d[k - 1] && d[k] <= d[k + 1])) continue;
      for (size_t j : {k - 1, k}) {
        fine.Reset(ticks[j].t, ticks[j].q, ticks[j].qdot);
        for (int i = 1; i < kFiner; ++i) {
          ASSERT_TRUE(fine.AdvanceTo(ticks[j].t + (ticks[j + 1].t - ticks[j].t) * i / kFiner,
                                     ticks[j].f_applied));
          fine_min = std::min(fine_min,
                              test_support::FastDistance(model, data.get(), &prox, fine.q()));
        }
        chord_min = std::min(chord_min, ChordMinimum(model, data.get(), &prox, ticks[j].q, d[j],
                                                     ticks[j + 1].q, d[j + 1], kSteps));
      }
    }
    const double ticks_min = *std::min_element(d.begin(), d.end());
    fine_min = std::min(fine_min, ticks_min);
    chord_min = std::min(chord_min, ticks_min);
    EXPECT_GE(refined.min_distance(), fine_min - 1e-6) << "run " << run;
    EXPECT_LE(refined.min_distance(), fine_min + 1e-3) << "run " << run;
    const double miss_t = refined.min_distance() - fine_min, miss_c = chord_min - fine_min;
    trajectory_misses += miss_t > 1e-3;
    chord_misses += miss_c > 1e-3;
    worst_trajectory = std::max(worst_trajectory, miss_t);
    worst_chord = std::max(worst_chord, miss_c);
  }
  EXPECT_GE(refined_runs, 20);
  std::printf("10 Hz mutant, %d runs refined of %d: more than 1 mm above the 100x finer "
              "resampling's minimum: chord %d (worst %.4f m), trajectory %d (worst %.5f m)\n",
              refined_runs, kRuns, chord_misses, worst_chord, trajectory_misses,
              worst_trajectory);
}

}  // namespace
}  // namespace apverify::analysis
