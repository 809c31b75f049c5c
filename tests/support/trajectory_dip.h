#pragma once
// A run of a robot with a dip of d* between two of its ticks, built
// independently of the code under test: a start state moving one joint, one
// command held over the whole run (gravity compensation at the start), the
// trajectory integrated by the fast plant's classic RK4 at a fixed 0.1 ms
// step (not the resampler's error-controlled Merson pair), d* by the fast
// tier at every fine sample. The ticks are the states at every tick_dt.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "analysis/falsification/trajectory_resampler.h"
#include "analysis/simulation/plant.h"
#include "model/robot_model.h"

namespace apverify::test_support {

struct DipRun {
  bool found{false};
  std::vector<analysis::TickState> ticks;
  std::vector<double> tick_d;   // d* at the ticks [m]
  int k{-1};                    // the dip lies between ticks k and k + 1
  double true_min{INFINITY};    // smallest d* over the fine samples of that interval [m]
  double t_true_min{NAN};
  Eigen::VectorXd q_true_min;
  double run_min{INFINITY};     // smallest d* over every fine sample of the run [m]
  Eigen::VectorXd q_run_min;
  int attempts{0};
};

inline double FastDistance(const model::RobotModel& model, model::ModelData* data,
                           model::Proximity* prox, const Eigen::VectorXd& q,
                           geometry::Backend backend = geometry::Backend::kFast) {
  model.SetState(q, Eigen::VectorXd::Zero(q.size()), data);
  model.CalcProximity(data, INFINITY, backend, prox);
  return prox->closest.distance;
}

// Searches seeded random starts for a run of `num_ticks` intervals of
// `tick_dt` [s] whose fine samples (`fine` per interval) dip at least
// `depth` [m] below both ticks of an interval, at a d* in [lo, hi] [m], the
// joints within their ranges throughout.
inline DipRun FindDip(const model::RobotModel& model, uint64_t seed, double tick_dt,
                      int num_ticks, int fine, double depth = 0.005, double lo = 0.02,
                      double hi = 0.8, int max_attempts = 400) {
  DipRun run;
  const int n = model.num_dofs();
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  analysis::FastPlant plant(model, analysis::FastPlant::Method::kRk4, 1e-6, 1e-4);
  std::mt19937_64 rng(seed);
  const Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  for (run.attempts = 1; run.attempts <= max_attempts; ++run.attempts) {
    Eigen::VectorXd q(n), v = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      const double m = 0.1 * (upper[i] - lower[i]);
      q[i] = std::uniform_real_distribution<double>(lower[i] + m, upper[i] - m)(rng);
    }
    const int joint = static_cast<int>(rng() % static_cast<uint64_t>(n));
    v[joint] = (rng() % 2 ? 1 : -1) * std::uniform_real_distribution<double>(0.5, 1.5)(rng);
    Eigen::VectorXd f;
    model.SetState(q, v, data.get());
    model.CalcGravityCompensation(*data, &f);
    plant.Reset(0, q, v);
    std::vector<analysis::TickState> ticks;
    std::vector<double> tick_d;
    ticks.push_back({0, q, v, f});
    tick_d.push_back(FastDistance(model, data.get(), &prox, q));
    int best_k = -1;
    double best = INFINITY, t_best = NAN, run_min = tick_d[0];
    Eigen::VectorXd q_best, q_run_min = q;
    bool ok = true;
    for (int k = 0; k < num_ticks && ok; ++k) {
      double interval_min = INFINITY, t_min = NAN;
      Eigen::VectorXd q_min;
      for (int s = 1; s <= fine && ok; ++s) {
        const double t = (k + static_cast<double>(s) / fine) * tick_dt;
        ok = plant.AdvanceTo(t, f) && model.CalcRangeExcursion(plant.q()) == 0;
        const double d = FastDistance(model, data.get(), &prox, plant.q());
        if (d < run_min) run_min = d, q_run_min = plant.q();
        if (s < fine && d < interval_min) interval_min = d, t_min = t, q_min = plant.q();
      }
      ticks.push_back({(k + 1) * tick_dt, plant.q(), plant.qdot(), f});
      tick_d.push_back(FastDistance(model, data.get(), &prox, plant.q()));
      const double ends = std::min(tick_d[k], tick_d[k + 1]);
      if (ok && best_k < 0 && interval_min >= lo && interval_min <= hi &&
          interval_min < ends - depth)
        best_k = k, best = interval_min, t_best = t_min, q_best = q_min;
    }
    if (!ok || best_k < 0 || !(run_min > 0)) continue;
    run.found = true;
    run.ticks = std::move(ticks);
    run.tick_d = std::move(tick_d);
    run.k = best_k;
    run.true_min = best;
    run.t_true_min = t_best;
    run.q_true_min = q_best;
    run.run_min = run_min;
    run.q_run_min = q_run_min;
    return run;
  }
  return run;
}

}  // namespace apverify::test_support
