// The NLopt searches: coarse-to-fine restarts from uniform samples, rho
// shaped by the saturation, the box widened by a margin.
#include <cmath>
#include <limits>
#include <vector>

#include <nlopt.hpp>

#include "analysis/falsification/search_internal.h"

namespace apverify::analysis::internal {

namespace {

nlopt::algorithm AlgorithmOf(Optimizer o) {
  switch (o) {
    case Optimizer::kCrs2: return nlopt::GN_CRS2_LM;
    case Optimizer::kIsres: return nlopt::GN_ISRES;
    case Optimizer::kDirectL: return nlopt::GN_DIRECT_L;
    case Optimizer::kMlsl: return nlopt::G_MLSL_LDS;
    case Optimizer::kBobyqa: return nlopt::LN_BOBYQA;
    case Optimizer::kSbplx: return nlopt::LN_SBPLX;
    case Optimizer::kNelderMead:
    case Optimizer::kRandom: break;
  }
  return nlopt::LN_NELDERMEAD;
}

}  // namespace

FalsifierResult NloptSearch(const Scenario& scenario, const InputMapping& mapping,
                            const FalsifierOptions& o) {
  const model::RobotModel& model = *scenario.model;
  const int n = mapping.dim();
  FalsifierResult out;
  auto stop = [&] { return out.simulations >= o.budget || (!o.keep_going && out.violations > 0); };
  // One simulation, folded into the result.
  // Returns what NLopt minimizes: rho, shaped by the saturation if asked.
  auto evaluate = [&](const Eigen::VectorXd& x, bool uniform) -> double {
    Evaluation ev = EvaluateInput(scenario, mapping, x, o.max_wall_s, o.refine_steps);
    const long index = out.simulations++;
    if (!ev.completed) ++out.numerical_failures;
    if (ev.left_joint_range) ++out.invalid_runs;
    if (ev.saturated) ++out.saturated_runs;
    const double rho = ev.robustness.rho;
    // An invalid run (it left a joint range) is no violation: it ranks worse
    // than any valid one the optimizer can reach.
    const double shaped =
        ev.classification == Violation::kInvalid
            ? 1.0 + ev.max_range_excursion
            : rho - o.saturation_weight * std::max(0.0, ev.max_saturation_ratio - 1.0);
    if (uniform) ++out.uniform_samples;
    if (uniform && Inconclusive(ev)) ++out.uniform_incomplete;
    if (ev.violates()) {
      ++out.violations;
      if (uniform) ++out.uniform_violations;
      if (out.first_violation_simulations < 0) out.first_violation_simulations = out.simulations;
    }
    if (o.on_simulation) o.on_simulation(ev);
    if (out.best_index < 0 || Better(ev, out.best)) {
      out.best = std::move(ev);
      out.best_index = index;
    }
    if (o.on_progress) o.on_progress(out.simulations, out.best.robustness.rho);
    return shaped;
  };
  // The optimizer's start: its value is known (the best init sample), so
  // NLopt's first evaluation there is not simulated again.
  Eigen::VectorXd known_x;
  double known_value = NAN;
  UniformStream stream(mapping, model, o.seed, o.budget);
  auto start_data = model.MakeData();
  Eigen::VectorXd q0_scratch, qdot0_scratch;
  const long max_rejections = MaxRejections(o.budget);
  bool rejections_exhausted = false;
  // A coarse run searches the constant schedules only (every control point
  // equal): y = [one control point, start dims], embedded into x.
  const int P = mapping.coordinates(), K = mapping.control_points();
  const int coarse_dim = P + mapping.start_dim();
  bool coarse = false;
  auto embed = [&](const double* y) {
    Eigen::VectorXd x(n);
    if (!coarse) {
      x = Eigen::Map<const Eigen::VectorXd>(y, n);
    } else {
      for (int k = 0; k < K; ++k) x.segment(k * P, P) = Eigen::Map<const Eigen::VectorXd>(y, P);
      x.tail(mapping.start_dim()) =
          Eigen::Map<const Eigen::VectorXd>(y + P, mapping.start_dim());
    }
    return Eigen::VectorXd(x.cwiseMax(0.0).cwiseMin(1.0));
  };
  auto objective = [&](const std::vector<double>& yv) -> double {
    if (stop()) throw nlopt::forced_stop();
    const Eigen::VectorXd x = embed(yv.data());
    // (within round-off: BOBYQA rescales its variables)
    if (known_x.size() == n && (x - known_x).cwiseAbs().maxCoeff() <= 1e-12)
      return std::isfinite(known_value) ? known_value : 1e3;
    if (mapping.searches_start()) {
      // Outside the safe start set: not simulated; worse than any run (rho <= 1).
      const double outside =
          mapping.StartState(x, model, start_data.get(), &q0_scratch, &qdot0_scratch);
      if (outside > 0) {
        if (++out.rejected_starts > max_rejections) {
          rejections_exhausted = true;
          throw nlopt::forced_stop();
        }
        return 1e4 + outside;  // worse than any run, failed runs (1e3) included
      }
    }
    const double value = evaluate(x, false);
    if (stop()) throw nlopt::forced_stop();
    // NLopt cannot use a NaN (a failed run without samples): worst value.
    return std::isfinite(value) ? value : 1e3;
  };
  using Objective = decltype(objective);
  auto trampoline = [](const std::vector<double>& xv, std::vector<double>& grad,
                       void* data) -> double { return (*static_cast<Objective*>(data))(xv); };

  const nlopt::algorithm algorithm = AlgorithmOf(o.optimizer);
  Eigen::VectorXd best_coarse;  // the coarse runs' best x, for the first fine run
  double best_coarse_rho = INFINITY, best_coarse_sat = 0;
  for (uint64_t restart = 0; !stop(); ++restart) {
    coarse = static_cast<long>(restart) < o.coarse_restarts && K > 1;
    const int m = coarse ? coarse_dim : n;
    // Fresh uniform samples first; the optimizer starts from the best. A
    // coarse run starts from a uniform point of its subspace instead.
    Eigen::VectorXd start;
    double start_value = INFINITY;
    for (long i = 0; i < o.init_samples && !coarse && !stop(); ++i) {
      const Eigen::VectorXd x = stream.Next();
      const double value = evaluate(x, true);
      if (start.size() == 0 || value < start_value || std::isnan(start_value))
        start = x, start_value = value;
    }
    // The first fine run refines the coarse runs' best (its value known),
    // unless an init sample is better.
    if (!coarse && best_coarse.size() == n) {
      const double coarse_value =
          best_coarse_rho - o.saturation_weight * std::max(0.0, best_coarse_sat - 1.0);
      if (start.size() == 0 || coarse_value < start_value) start = best_coarse, start_value = coarse_value;
      best_coarse.resize(0);
    }
    if (stop()) break;
    const uint64_t seed = DeriveSeed(o.seed, restart + (1ull << 32));  // apart from samples
    out.restart_seeds.push_back(seed);
    nlopt::srand(static_cast<unsigned long>(seed));
    nlopt::opt opt(algorithm, m);
    opt.set_lower_bounds(std::vector<double>(m, -o.box_margin));
    opt.set_upper_bounds(std::vector<double>(m, 1.0 + o.box_margin));
    opt.set_min_objective(trampoline, &objective);
    long maxeval = o.budget - out.simulations;
    if (o.restart_after > 0) maxeval = std::min(maxeval, o.restart_after);
    // NLopt counts its evaluation of the start, which is not simulated again.
    if (start.size() == n) ++maxeval;
    opt.set_maxeval(static_cast<int>(std::min<long>(maxeval, std::numeric_limits<int>::max())));
    if (o.initial_step > 0 && algorithm != nlopt::GN_DIRECT_L && algorithm != nlopt::GN_CRS2_LM &&
        algorithm != nlopt::GN_ISRES && algorithm != nlopt::G_MLSL_LDS)
      opt.set_initial_step(o.initial_step);
    // A shaped value <= 0 need not be a violation: stop() decides then.
    opt.set_stopval(o.keep_going || o.saturation_weight > 0 ? -HUGE_VAL : 0.0);
    opt.set_xtol_rel(1e-4);
    if (algorithm == nlopt::G_MLSL_LDS) {
      nlopt::opt local(nlopt::LN_BOBYQA, m);
      local.set_xtol_rel(1e-3);
      local.set_maxeval(std::max(2 * m + 2, 50));
      opt.set_local_optimizer(local);
    }
    Eigen::VectorXd x0e = start.size() == n ? start : UniformSample(m, seed);
    if (start.size() != n && mapping.searches_start()) {  // a start inside the safe set
      const Eigen::VectorXd s = stream.Next();
      x0e.tail(mapping.start_dim()) = s.tail(mapping.start_dim());
    }
    known_x = start;
    known_value = start_value;
    std::vector<double> x0(x0e.data(), x0e.data() + m);
    const long before = out.simulations;
    double f = 0;
    try {
      opt.optimize(x0, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::invalid_argument& e) {  // NLOPT_INVALID_ARGS: a setting it rejects
      throw std::invalid_argument(std::string("optimizer ") + ToString(o.optimizer) + " rejected its settings " +
                                  "(initial_step = " + std::to_string(o.initial_step) +
                                  ", box_margin = " + std::to_string(o.box_margin) + "): " +
                                  e.what());
    } catch (const std::runtime_error&) {
      // NLOPT_FAILURE: counted, restarted from another point.
    }
    if (rejections_exhausted)
      throw std::invalid_argument(
          "search_start: " + std::to_string(out.rejected_starts) +
          " proposed starts outside the safe start set (d* > d_end, V_A < E_A_max); the "
          "optimizer keeps leaving it");
    if (coarse && (best_coarse.size() == 0 || out.best.robustness.rho < best_coarse_rho)) {
      best_coarse = out.best.x;  // the best so far, found by this or an earlier run
      best_coarse_rho = out.best.robustness.rho;
      best_coarse_sat = out.best.max_saturation_ratio;
    }
    // No progress: the next (finer) run may make some; a full run without
    // init samples would repeat itself.
    if (out.simulations == before && !coarse && o.init_samples == 0) break;
    // DIRECT ignores the start: a fine restart would repeat itself.
    if (algorithm == nlopt::GN_DIRECT_L && !coarse) break;
  }
  out.rejected_starts += stream.rejected();
  out.falsified = out.violations > 0;
  out.classification = out.falsified ? out.best.classification : Violation::kNone;
  // The uniform part is unbiased unless a violation in it stopped the search.
  if (out.uniform_samples > 0 && (o.keep_going || out.uniform_violations == 0))
    out.violation_probability_upper = ClopperPearsonUpper(
        out.uniform_samples, out.uniform_violations + out.uniform_incomplete);
  return out;
}

}  // namespace apverify::analysis::internal
