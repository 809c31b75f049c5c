// The sampled-data precondition (analysis/bounds/sampled_data.h,
// docs/sampled_data.md): a slider whose maxima are known by hand, the M545's
// figures, and the bound held against the rises that closed-loop runs show.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "analysis/bounds/sampled_data.h"
#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/options.h"
#include "analysis/falsification/robustness.h"
#include "analysis/falsification/search.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/description.h"
#include "model/robot_model.h"
#include "model/robot_source.h"

namespace apverify::analysis {
namespace {

// A 100 kg slider along x beside a wall (tests/data/robots/slider.yaml).
model::RobotModel Slider() {
  return model::RobotModel(
      model::LoadRobotDescription(std::string(APVERIFY_TEST_DATA_DIR) + "/robots/slider.yaml"));
}

ApPlusParams SliderParams() {
  ApPlusParams p;
  p.alpha = 1000;  // V_c_hat = alpha d0 = 1000 J
  p.d0 = 1;
  p.d_start = 0.2;
  p.d_end = 0.1;
  p.kappa = 100;
  p.f_max = 500;
  p.E_A_trans = 500;
  p.E_A_max = 800;
  return p;
}

TEST(SampledData, SliderMaximaAndBoundByHand) {
  const model::RobotModel model = Slider();
  const ApPlusParams p = SliderParams();
  const double E = p.VcHat();
  const SampledDataMaxima m = SampleSampledDataMaxima(model, E, 7, 50);
  ASSERT_TRUE(m.computed) << m.why_not;
  // By hand: M = 100 kg everywhere; every point of the slider moves at qdot,
  // the wall not at all; J = (1, 0, 0) is constant; no gravity along x.
  const double v = std::sqrt(2 * E / 100);  // 4.4721 m/s
  EXPECT_EQ(m.configurations, 2 + 1 + 50);  // two corners, the centre, 50 samples
  EXPECT_NEAR(m.v_q, v, 1e-12);
  EXPECT_NEAR(m.v_d, v, 1e-12);
  EXPECT_NEAR(m.v_d_sq, v * v, 1e-9);
  EXPECT_NEAR(m.jacobian_lipschitz, 0, 1e-9);
  EXPECT_NEAR(m.g_lipschitz, 0, 1e-6);
  EXPECT_NEAR(m.free_power, 1000 * v, 1e-9);  // |f| <= 1000 N at qdot = v

  // The accelerations (S7): |f| <= 1000 N on 100 kg, no Coriolis, no
  // damping: A = |qddot| = 10 m/s^2; the held rate drifts by 10 h.
  EXPECT_NEAR(m.a_d, 10, 1e-9);
  EXPECT_NEAR(m.a_q, 10, 1e-9);

  // At 100 Hz (h = 0.01 s), B1-B3 by hand (epsilon = 10 s/m):
  //   rise above E_A,max: h alpha (1 / (4 epsilon) + 10 h + v) + h kappa (10 h)^2 / 4
  //                       = 45.97 J
  //   from below:         speeds grow as sqrt(E): dE/dt <= k sqrt(E) with
  //                       k = (1000 v + alpha v) / sqrt(1000 J), E(h) <=
  //                       (sqrt(500) + k h / 2)^2 = 565.25 J
  //   from the zone:      max(800, 500 + f_max v h = 522.36) + 45.97 = 845.97 J
  //   peak:               845.97 + 45.97 = 891.95 J < 1000 J: passes.
  const auto rise_at = [&](double h) {
    return h * 1000 * (0.025 + 10 * h + v) + h * 100 * (10 * h) * (10 * h) / 4;
  };
  const SampledDataBound b = BoundSampledData(m, Method::kApPlus, p, 100);
  const double h = 0.01, rise = rise_at(h);
  EXPECT_NEAR(b.rise_above_ceiling, rise, 1e-9);
  EXPECT_NEAR(rise, 45.97, 0.01);
  const double k = 2000 * v / std::sqrt(1000.0);
  EXPECT_NEAR(b.peak_from_below, std::pow(std::sqrt(500.0) + k * h / 2, 2), 1e-9);
  EXPECT_NEAR(b.peak_from_below, 565.25, 0.01);
  EXPECT_NEAR(b.peak_from_transition, 800 + rise, 1e-9);
  EXPECT_NEAR(b.peak, 800 + 2 * rise, 1e-9);
  EXPECT_NEAR(b.peak, 891.95, 0.01);
  EXPECT_TRUE(b.passes);
  // It passes where 800 + 2 rise(h) < 1000: rise(h) = 100 J, solved here by
  // bisection on h (rise grows with h): about 47.1 Hz.
  double lo = 1e-4, hi = 1;
  for (int i = 0; i < 200; ++i) (rise_at((lo + hi) / 2) < 100 ? lo : hi) = (lo + hi) / 2;
  const double min_rate = 1 / lo;
  EXPECT_NEAR(min_rate, 47.1, 0.02);
  EXPECT_NEAR(b.min_rate, min_rate, 1e-6 * min_rate);
  EXPECT_TRUE(BoundSampledData(m, Method::kApPlus, p, 1.001 * min_rate).passes);
  EXPECT_FALSE(BoundSampledData(m, Method::kApPlus, p, 0.999 * min_rate).passes);
  // Without damping the kappa term goes.
  ApPlusParams nd = p;
  nd.enable_damping = false;
  EXPECT_NEAR(BoundSampledData(m, Method::kApPlus, nd, 100).peak,
              800 + 2 * h * 1000 * (0.025 + 10 * h + v), 1e-9);
  // omega_A held at 1: the held potential force is bounded by v_d only.
  ApPlusParams held = p;
  held.hold_omega_one = true;
  const double rise_held = h * 1000 * 2 * v + h * 100 * (10 * h) * (10 * h) / 4;
  EXPECT_NEAR(BoundSampledData(m, Method::kApPlus, held, 100).rise_above_ceiling, rise_held, 1e-9);
  // The switching law (13) passes f_o up to E_A,max and scales no f_A: from
  // 800 J under any command, then a period above.
  EXPECT_NEAR(BoundSampledData(m, Method::kApPlusSwitch, p, 100).peak,
              std::pow(std::sqrt(800.0) + k * h / 2, 2) + rise_held, 1e-9);
  // E_A,max >= V_c_hat passes at no rate; AP has no energy law to bound.
  ApPlusParams over = p;
  over.E_A_max = 1000;
  EXPECT_TRUE(std::isinf(BoundSampledData(m, Method::kApPlus, over, 1e6).min_rate));
  EXPECT_TRUE(std::isnan(BoundSampledData(m, Method::kAp, p, 100).peak));
}

const model::RobotModel& M545() {
  static const model::RobotModel m(model::LoadRobotDescription(model::BuiltinRobotPath()));
  return m;
}

const SampledDataMaxima& M545Maxima() {
  static const SampledDataMaxima m = SampleSampledDataMaxima(M545(), ApPlusParams().VcHat(), 1);
  return m;
}

TEST(SampledData, M545Figures) {
  const SampledDataMaxima& m = M545Maxima();
  ASSERT_TRUE(m.computed) << m.why_not;
  std::printf("M545 maxima at T <= %.0f J over %d configurations: v_q %.4g, v_d %.4g m/s, "
              "L_J %.4g, L_g %.4g, free power %.4g W, a_d %.4g m/s^2, a_q %.4g\n",
              m.energy, m.configurations, m.v_q, m.v_d, m.jacobian_lipschitz, m.g_lipschitz,
              m.free_power, m.a_d, m.a_q);
  for (double rate : {100.0, 200.0, 500.0, 1000.0}) {
    const SampledDataBound b = BoundSampledData(m, Method::kApPlus, ApPlusParams(), rate);
    std::printf("  %s\n    rise above %.4g, from below %.6g, from the zone %.6g\n",
                DescribeSampledData(m, b).c_str(), b.rise_above_ceiling, b.peak_from_below,
                b.peak_from_transition);
  }
}

// How much the sampled maxima (S6) move with the sample: other seeds and
// ten times the samples, at Table 1 and 1 kHz. Printed for the docs; the
// maxima can only grow with more samples.
TEST(SampledData, M545PeakAcrossSeedsAndSampleCounts) {
  const ApPlusParams p;
  const SampledDataBound base = BoundSampledData(M545Maxima(), Method::kApPlus, p, 1000);
  double worst = 0;
  for (uint64_t seed : {2u, 3u, 4u}) {
    const SampledDataBound b = BoundSampledData(
        SampleSampledDataMaxima(M545(), p.VcHat(), seed), Method::kApPlus, p, 1000);
    worst = std::max(worst, b.peak);
  }
  const SampledDataMaxima big = SampleSampledDataMaxima(M545(), p.VcHat(), 1, 20000);
  const SampledDataBound b20 = BoundSampledData(big, Method::kApPlus, p, 1000);
  EXPECT_GE(b20.peak, base.peak);  // the same stream, extended: the maxima can only grow
  std::printf("Table 1 at 1 kHz: peak %.6g J (seed 1, 2033 configurations), largest of seeds 2-4 "
              "%.6g J, %.6g J with 20033 configurations (passes from %.5g Hz)\n",
              base.peak, worst, b20.peak, b20.min_rate);
}

// The bound held against what closed-loop runs show, tick to tick: seeded
// random torque schedules at the full actuator box on the fast plant, at
// 1 kHz (the control scenario) and at 120 Hz (the moderate-rate mutant,
// falsified there). Three checks per run, each on the ticks its assumptions
// cover (a tick whose command saturated is outside B1 and B3, assumption S3):
//  - from every tick, E_A at the next is below (sqrt(E_k) + k h / 2)^2 (B2);
//  - from a tick at or above E_A,max, the rise to the next is below B1's;
//  - no tick's E_A is above the bound's peak.
// The ratio bound / largest rise seen says how conservative it is.
void ExpectRisesWithinTheBound(const char* file, int runs, uint64_t seed) {
  Scenario s = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/mutants/" + file);
  s.integrator.type = IntegratorType::kEigenRkMerson;
  const ApPlusParams& p = s.params.ap_plus;
  const SampledDataBound b = BoundSampledData(M545Maxima(), s.method, p, s.control_rate);
  const SampledDataMaxima& m = M545Maxima();
  const double h = 1 / s.control_rate;
  const double k_s = (m.free_power + p.alpha * m.v_d) / std::sqrt(m.energy);
  SearchSpace space;
  space.control_points = 3;
  space.effort_fraction = 1.0;
  const InputMapping mapping(s, *s.model, space);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  double worst_any = 0, worst_any_bound = 0, worst_above = 0, max_E = 0;
  long ticks_above = 0, crossings = 0;
  for (int r = 0; r < runs; ++r) {
    Eigen::VectorXd x(mapping.dim());
    for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
    auto controller = mapping.MakeController(x);
    SimulationOptions o;
    o.controller = controller.get();
    double prev_E = NAN;
    bool prev_saturated = false;
    o.on_tick = [&](const TraceRow& row) {
      const double E = row.diag.E_A;
      if (std::isfinite(prev_E) && std::isfinite(E)) {
        const double any = std::pow(std::sqrt(prev_E) + k_s * h / 2, 2);
        EXPECT_LE(E, any) << file << " run " << r << " t " << row.t;
        if (E - prev_E > worst_any) worst_any = E - prev_E, worst_any_bound = any - prev_E;
        if (prev_E >= p.E_A_max && !prev_saturated) {
          ++ticks_above;
          worst_above = std::max(worst_above, E - prev_E);
          EXPECT_LE(E - prev_E, b.rise_above_ceiling) << file << " run " << r << " t " << row.t;
        }
        if (prev_E < p.E_A_max && E >= p.E_A_max) ++crossings;
      }
      max_E = std::max(max_E, E);
      prev_E = E;
      prev_saturated = row.f != row.f_applied;
    };
    const SimulationResult res = Simulate(s, o);
    EXPECT_TRUE(res.completed) << res.failure;
  }
  std::printf("%s at %.0f Hz, %d runs: largest rise in one period %.4g J (B2's bound there %.4g "
              "J, ratio %.3g); %ld ticks at or above E_A,max, largest rise %.4g J (B1: %.4g J); "
              "%ld crossings of E_A,max; max E_A %.6g J (bound %.6g J)\n",
              file, s.control_rate, runs, worst_any, worst_any_bound,
              worst_any_bound / std::max(worst_any, 1e-300), ticks_above, worst_above,
              b.rise_above_ceiling, crossings, max_E, b.peak);
  EXPECT_LT(max_E, b.peak);
  EXPECT_GT(worst_any, 0);
}

TEST(SampledData, RisesOfSeededRunsStayWithinTheBound) {
  ExpectRisesWithinTheBound("ap_plus_control.yaml", 30, 11);
  ExpectRisesWithinTheBound("ap_plus_moderate_rate.yaml", 30, 12);
}

// The same against the falsification benchmark's own runs: every simulation
// of its NLopt search (the benchmark preset: Nelder-Mead from one uniform
// sample, restarts, the saturation-shaped rho, 3 linear control points at
// half the actuator box, the fast plant), the whole budget spent. Each run's
// largest one-period rise from a tick below V_c_hat must stay below the
// largest B2 allows from any energy below V_c_hat, k h sqrt(V_c_hat) +
// (k h / 2)^2, and from an unsaturated tick at or above E_A,max below B1's.
void ExpectBenchmarkRisesWithinTheBound(const char* file, long budget, uint64_t seed) {
  const Scenario s = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/mutants/" + file);
  const ApPlusParams& p = s.params.ap_plus;
  const SampledDataMaxima& m = M545Maxima();
  const SampledDataBound b = BoundSampledData(m, s.method, p, s.control_rate);
  const double h = 1 / s.control_rate, vc = p.VcHat();
  const double k = (m.free_power + p.alpha * m.v_d) / std::sqrt(m.energy);
  const double below = k * h * std::sqrt(vc) + (k * h / 2) * (k * h / 2);
  FalsifierOptions o = PresetOptions(Preset::kBenchmark);
  o.plant = PlantChoice::kFast;
  o.budget = budget;
  o.seed = seed;
  o.keep_going = true;
  double worst = -INFINITY, worst_above = -INFINITY;
  long runs = 0, above = 0, violations = 0;
  o.on_simulation = [&](const Evaluation& ev) {
    ++runs;
    violations += ev.violates();
    worst = std::max(worst, ev.robustness.max_period_rise);
    if (ev.robustness.max_rise_above_ceiling > -INFINITY) {
      ++above;
      worst_above = std::max(worst_above, ev.robustness.max_rise_above_ceiling);
    }
  };
  const FalsifierResult r = Falsify(s, o);
  EXPECT_EQ(runs, r.simulations);
  EXPECT_GT(worst, 0) << file;
  EXPECT_LE(worst, below) << file;
  if (above > 0) {
    EXPECT_LE(worst_above, b.rise_above_ceiling) << file;
  }
  std::printf("%s at %.0f Hz, the benchmark search (seed %llu, %ld simulations, %ld violating): "
              "largest rise in one period %.4g J (B2 allows %.4g J, ratio %.3g); %ld runs with "
              "unsaturated ticks at or above E_A,max, largest rise from them %.4g J (B1 %.4g J)\n",
              file, s.control_rate, static_cast<unsigned long long>(seed), runs, violations,
              worst, below, below / worst, above, worst_above, b.rise_above_ceiling);
}

TEST(SampledData, RisesOfTheBenchmarkSearchStayWithinTheBound) {
  ExpectBenchmarkRisesWithinTheBound("ap_plus_control.yaml", 20, 7);
  ExpectBenchmarkRisesWithinTheBound("ap_plus_moderate_rate.yaml", 20, 7);
}

}  // namespace
}  // namespace apverify::analysis
