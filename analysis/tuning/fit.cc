#include "analysis/tuning/fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <ceres/ceres.h>


namespace apverify::analysis {
namespace {

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// The interval [lo, hi] a parameter may take given the ones before it (an
// empty one collapses onto hi, as ProjectFeasible does).
struct Interval {
  double lo, hi;
  double At(double s) const { return lo + s * (hi - lo); }
  double FractionOf(double v) const { return hi > lo ? Clamp((v - lo) / (hi - lo), 0, 1) : 0; }
};
Interval MakeInterval(double lo, double hi) { return {std::min(lo, hi), hi}; }

bool HasPrecondition(const TuningProblem& problem) {
  return problem.precondition_maxima != nullptr && problem.precondition_rate > 0;
}

// The largest v in [lo, hi] for `field` with the sampled-data peak at most
// V_c_hat - margin (the peak grows with E_A,max and E_A,trans), by bisection;
// lo if even lo breaks it (the start's check then says so).
double LargestFeasible(const TuningProblem& problem, ApPlusParams p, double ApPlusParams::*field,
                       double lo, double hi) {
  const auto ok = [&](double v) {
    p.*field = v;
    return PreconditionPeak(problem, p) <= p.VcHat() - problem.precondition_margin;
  };
  if (!(hi > lo) || ok(hi)) return hi;
  if (!ok(lo)) return lo;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

// Walks the picked parameters in dependency order (the plain boxes, d0,
// alpha, E_A,max, E_A,trans, d_start, d_end), giving each its interval
// given the values set so far; `visit(i, interval)` sets parameter i.
template <typename Visit>
void WalkIntervals(const TuningProblem& problem, ApPlusParams* p, Visit visit) {
  const auto index = [&](TunedParam t) {
    for (size_t i = 0; i < problem.free.size(); ++i)
      if (problem.free[i].param == t) return static_cast<int>(i);
    return -1;
  };
  const auto box = [&](int i) {
    return MakeInterval(problem.free[i].lower, problem.free[i].upper);
  };
  for (TunedParam t : {TunedParam::kKappa, TunedParam::kFMax, TunedParam::kAMax}) {
    const int i = index(t);
    if (i >= 0) visit(i, box(i));
  }
  const int ds = index(TunedParam::kDStart), de = index(TunedParam::kDEnd);
  const int d0 = index(TunedParam::kD0), al = index(TunedParam::kAlpha);
  const int em = index(TunedParam::kEAMax), et = index(TunedParam::kEATrans);
  // eq. (23): d_end <= d_start - gap.
  if (ds >= 0) {
    const double lo = std::max(problem.free[ds].lower,
                               (de >= 0 ? problem.free[de].lower : p->d_end) + problem.distance_gap);
    visit(ds, MakeInterval(lo, problem.free[ds].upper));
  }
  if (de >= 0) {
    const double hi = std::min(problem.free[de].upper, p->d_start - problem.distance_gap);
    visit(de, Interval{problem.free[de].lower, std::max(problem.free[de].lower, hi)});
  }
  // eqs. (11), (14), (19): E_A,trans + gap <= E_A,max <= alpha d0 - margin.
  const double e_max_lo =
      std::max(em >= 0 ? problem.free[em].lower : 0.0,
               (et >= 0 ? problem.free[et].lower : p->E_A_trans) + problem.energy_gap);
  const double need_v = (em >= 0 ? e_max_lo : p->E_A_max) + problem.energy_margin;
  if (d0 >= 0) {
    const FreeParam& f = problem.free[d0];
    // alpha d0 >= need_v must stay reachable: with alpha tuned too, d0 may go
    // only as low as alpha's upper bound allows.
    const double alpha_max = al >= 0 ? problem.free[al].upper : p->alpha;
    visit(d0, MakeInterval(std::max(f.lower, need_v / alpha_max), f.upper));
  }
  if (al >= 0) {
    const FreeParam& f = problem.free[al];
    visit(al, MakeInterval(std::max(f.lower, need_v / p->d0), f.upper));
  }
  // The sampled-data precondition: E_A,max's upper end with E_A,trans at
  // its lowest, then E_A,trans's given E_A,max.
  if (em >= 0) {
    double hi = std::min(problem.free[em].upper, p->alpha * p->d0 - problem.energy_margin);
    if (HasPrecondition(problem)) {
      ApPlusParams q = *p;
      if (et >= 0) q.E_A_trans = problem.free[et].lower;
      hi = LargestFeasible(problem, q, &ApPlusParams::E_A_max, std::min(e_max_lo, hi), hi);
    }
    visit(em, MakeInterval(e_max_lo, hi));
  }
  if (et >= 0) {
    double hi = std::min(problem.free[et].upper, p->E_A_max - problem.energy_gap);
    if (HasPrecondition(problem))
      hi = LargestFeasible(problem, *p, &ApPlusParams::E_A_trans,
                           std::min(problem.free[et].lower, hi), hi);
    visit(et, MakeInterval(problem.free[et].lower, hi));
  }
}

// The fit: residuals weight * (metric - target) per objective and
// prior_weight * (p - p_start) / p_start per picked parameter, as functions
// of the fractions s in [0, 1]^k; the Jacobian by differences over one
// stencil whose metric evaluations go to the batch function together
// (central, one-sided at the box's faces; step fd_step for the simulated
// metrics, static_fd_step for the rest).
class FitCost : public ceres::CostFunction {
 public:
  FitCost(const TuningProblem& problem, const MetricBatchFunction& metric, long* evaluations)
      : problem_(problem), metric_(metric), evaluations_(evaluations) {
    k_ = static_cast<int>(problem.free.size());
    m_ = static_cast<int>(problem.objectives.size());
    mutable_parameter_block_sizes()->push_back(k_);
    set_num_residuals(m_ + k_);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::VectorXd> s(parameters[0], k_);
    // Stencil: the centre, then per parameter and step kind (0 static, 1
    // simulated) the two points (or one point and the centre).
    struct Point {
      Eigen::VectorXd s;
      ApPlusParams p;
    };
    std::vector<Point> points{{s, FromFractions(problem_, s)}};
    struct Diff {
      int lo, hi;      // indices into points
      double width;    // s_hi - s_lo
    };
    std::vector<std::array<Diff, 2>> diffs;
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    if (want_jacobian) {
      diffs.resize(static_cast<size_t>(k_));
      for (int i = 0; i < k_; ++i) {
        for (int kind = 0; kind < 2; ++kind) {
          const double h = kind == 0 ? problem_.static_fd_step : problem_.fd_step;
          double lo = s[i] - h, hi = s[i] + h;  // central; one-sided at a face
          if (lo < 0) {
            lo = s[i];
            hi = std::min(1.0, s[i] + h);
          } else if (hi > 1) {
            hi = s[i];
            lo = std::max(0.0, s[i] - h);
          }
          Diff d{0, 0, hi - lo};
          for (int end = 0; end < 2; ++end) {
            Eigen::VectorXd x = s;
            x[i] = end == 0 ? lo : hi;
            int index = 0;
            if (x[i] != s[i]) {
              index = static_cast<int>(points.size());
              points.push_back({x, FromFractions(problem_, x)});
            }
            (end == 0 ? d.lo : d.hi) = index;
          }
          diffs[i][kind] = d;
        }
      }
    }
    // The metric evaluations: all objectives at the centre, each objective
    // at its kind's stencil points.
    std::vector<MetricPoint> requests;
    std::vector<std::vector<int>> slot(points.size(), std::vector<int>(m_, -1));
    for (int j = 0; j < m_; ++j) {
      slot[0][j] = static_cast<int>(requests.size());
      requests.push_back({problem_.objectives[j].metric, points[0].p});
    }
    if (want_jacobian) {
      for (int i = 0; i < k_; ++i) {
        for (int j = 0; j < m_; ++j) {
          const Diff& d = diffs[i][IsSimulated(problem_.objectives[j].metric) ? 1 : 0];
          for (int index : {d.lo, d.hi}) {
            if (slot[index][j] >= 0) continue;
            slot[index][j] = static_cast<int>(requests.size());
            requests.push_back({problem_.objectives[j].metric, points[index].p});
          }
        }
      }
    }
    const std::vector<double> values = metric_(requests);
    *evaluations_ += static_cast<long>(requests.size());
    if (values.size() != requests.size()) return false;
    for (double v : values)
      if (!std::isfinite(v)) return false;

    const auto residual = [&](int point, int row) {
      if (row < m_) {
        const Objective& o = problem_.objectives[row];
        return o.weight * (values[slot[point][row]] - o.target);
      }
      const TunedParam t = problem_.free[row - m_].param;
      const double p0 = GetParam(problem_.initial, t);
      return problem_.prior_weight * (GetParam(points[point].p, t) - p0) / p0;
    };
    for (int row = 0; row < m_ + k_; ++row) residuals[row] = residual(0, row);
    if (!want_jacobian) return true;
    for (int row = 0; row < m_ + k_; ++row) {
      const bool simulated = row < m_ && IsSimulated(problem_.objectives[row].metric);
      for (int i = 0; i < k_; ++i) {
        const Diff& d = diffs[i][simulated ? 1 : 0];
        jacobians[0][row * k_ + i] = (residual(d.hi, row) - residual(d.lo, row)) / d.width;
      }
    }
    return true;
  }

 private:
  const TuningProblem& problem_;
  const MetricBatchFunction& metric_;
  long* evaluations_;
  int k_{0}, m_{0};
};

}  // namespace

ApPlusParams ProjectFeasible(const TuningProblem& problem, const Eigen::VectorXd& values) {
  ApPlusParams p = problem.initial;
  if (values.size() != static_cast<Eigen::Index>(problem.free.size()))
    throw std::invalid_argument("ProjectFeasible: " + std::to_string(values.size()) +
                                " values for " + std::to_string(problem.free.size()) +
                                " parameters");
  for (size_t i = 0; i < problem.free.size(); ++i) {
    const FreeParam& f = problem.free[i];
    SetParam(&p, f.param, Clamp(values[static_cast<Eigen::Index>(i)], f.lower, f.upper));
  }
  const FreeParam* ds = FindFree(problem, TunedParam::kDStart);
  const FreeParam* de = FindFree(problem, TunedParam::kDEnd);
  const FreeParam* d0 = FindFree(problem, TunedParam::kD0);
  const FreeParam* al = FindFree(problem, TunedParam::kAlpha);
  const FreeParam* em = FindFree(problem, TunedParam::kEAMax);
  const FreeParam* et = FindFree(problem, TunedParam::kEATrans);

  // eq. (23): d_end <= d_start - gap.
  if (ds) {
    const double lo = std::max(ds->lower, (de ? de->lower : p.d_end) + problem.distance_gap);
    p.d_start = Clamp(p.d_start, std::min(lo, ds->upper), ds->upper);
  }
  if (de) p.d_end = Clamp(p.d_end, de->lower, std::max(de->lower, std::min(de->upper,
                                                  p.d_start - problem.distance_gap)));

  // eqs. (11), (14), (19): E_A,trans + gap <= E_A,max <= alpha d0 - margin.
  const double e_max_lo = std::max(em ? em->lower : 0.0,
                                   (et ? et->lower : p.E_A_trans) + problem.energy_gap);
  const double need_v = (em ? e_max_lo : p.E_A_max) + problem.energy_margin;
  if (al && p.alpha * p.d0 < need_v) p.alpha = Clamp(need_v / p.d0, al->lower, al->upper);
  if (d0 && p.alpha * p.d0 < need_v) p.d0 = Clamp(need_v / p.alpha, d0->lower, d0->upper);
  if (em) {
    double hi = std::min(em->upper, p.alpha * p.d0 - problem.energy_margin);
    if (HasPrecondition(problem)) {
      ApPlusParams q = p;
      if (et) q.E_A_trans = et->lower;
      hi = LargestFeasible(problem, q, &ApPlusParams::E_A_max, std::min(e_max_lo, hi), hi);
    }
    p.E_A_max = Clamp(p.E_A_max, std::min(e_max_lo, hi), hi);
  }
  if (et) {
    double hi = std::min(et->upper, p.E_A_max - problem.energy_gap);
    if (HasPrecondition(problem))
      hi = LargestFeasible(problem, p, &ApPlusParams::E_A_trans, std::min(et->lower, hi), hi);
    p.E_A_trans = Clamp(p.E_A_trans, std::min(et->lower, hi), hi);
  }
  return p;
}

double PreconditionPeak(const TuningProblem& problem, const ApPlusParams& p) {
  if (!HasPrecondition(problem)) return NAN;
  return BoundSampledData(*problem.precondition_maxima, Method::kApPlus, p,
                          problem.precondition_rate, false)
      .peak;
}

ApPlusParams FromFractions(const TuningProblem& problem, const Eigen::VectorXd& s) {
  if (s.size() != static_cast<Eigen::Index>(problem.free.size()))
    throw std::invalid_argument("FromFractions: " + std::to_string(s.size()) + " values for " +
                                std::to_string(problem.free.size()) + " parameters");
  ApPlusParams p = problem.initial;
  WalkIntervals(problem, &p, [&](int i, const Interval& in) {
    SetParam(&p, problem.free[i].param, in.At(s[i]));
  });
  return p;
}

Eigen::VectorXd ToFractions(const TuningProblem& problem, const ApPlusParams& params) {
  Eigen::VectorXd s(static_cast<Eigen::Index>(problem.free.size()));
  ApPlusParams p = problem.initial;
  WalkIntervals(problem, &p, [&](int i, const Interval& in) {
    const TunedParam t = problem.free[i].param;
    s[i] = in.FractionOf(GetParam(params, t));
    SetParam(&p, t, in.At(s[i]));
  });
  return s;
}

TuneResult Tune(const TuningProblem& problem, const MetricFunction& metric) {
  return Tune(problem, MetricBatchFunction([&](const std::vector<MetricPoint>& points) {
                std::vector<double> values;
                values.reserve(points.size());
                for (const MetricPoint& q : points) values.push_back(metric(q.metric, q.params));
                return values;
              }));
}

TuneResult Tune(const TuningProblem& problem, const MetricBatchFunction& metric) {
  const std::vector<std::string> bad = ValidateProblem(problem);
  if (!bad.empty()) {
    std::string all;
    for (const auto& b : bad) all += (all.empty() ? "" : "; ") + b;
    throw std::invalid_argument(all);
  }
  TuneResult result;
  result.initial = problem.initial;
  result.start = ProjectFeasible(problem, FreeValues(problem, problem.initial));
  const std::vector<std::string> infeasible = CheckFeasible(problem, result.start);
  if (!infeasible.empty())
    throw std::invalid_argument("no parameters within the bounds meet the preconditions: " +
                                infeasible.front());

  const int k = static_cast<int>(problem.free.size());
  const Eigen::VectorXd s0 = ToFractions(problem, result.start);
  std::vector<double> s(s0.data(), s0.data() + k);
  result.start_fractions.assign(s.begin(), s.end());

  ceres::Problem cp;
  cp.AddResidualBlock(new FitCost(problem, metric, &result.evaluations), nullptr, s.data());
  for (int i = 0; i < k; ++i) {
    cp.SetParameterLowerBound(s.data(), i, 0.0);
    cp.SetParameterUpperBound(s.data(), i, 1.0);
  }

  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = problem.max_iterations;
  options.num_threads = 1;  // the batch function runs its simulations in parallel itself
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.function_tolerance = problem.function_tolerance;
  options.parameter_tolerance = 1e-8;
  options.gradient_tolerance = 1e-10;
  // With bounds, Ceres follows each trust-region step by a projected line
  // search whose every trial point needs the Jacobian (the whole stencil):
  // most of the fit's simulations. The step projected onto the box, accepted
  // or rejected by the trust region's own test, converges as well.
  options.max_num_line_search_step_size_iterations = 0;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &cp, &summary);

  const Eigen::Map<const Eigen::VectorXd> s_fit(s.data(), k);
  result.fitted = FromFractions(problem, s_fit);
  result.fitted_fractions.assign(s.begin(), s.end());
  // The Jacobian at the solution as Ceres evaluates it: the same cost
  // function, so the same stencil (one more batch of metric evaluations;
  // the simulated ones come from the evaluator's cache when Ceres accepted
  // this point).
  ceres::CRSMatrix crs;
  std::vector<double> residuals;
  double cost = 0;
  if (cp.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, &crs)) {
    result.jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int at = crs.rows[r]; at < crs.rows[r + 1]; ++at)
        result.jacobian(r, crs.cols[at]) = crs.values[at];
    result.residuals = Eigen::Map<const Eigen::VectorXd>(
        residuals.data(), static_cast<Eigen::Index>(residuals.size()));
  }
  result.fraction_scale.assign(static_cast<size_t>(k), 0.0);
  ApPlusParams walk = problem.initial;
  WalkIntervals(problem, &walk, [&](int i, const Interval& in) {
    result.fraction_scale[i] = in.hi - in.lo;
    SetParam(&walk, problem.free[i].param, in.At(s_fit[i]));
  });
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  result.usable = summary.IsSolutionUsable();
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.termination = ceres::TerminationTypeToString(summary.termination_type) +
                       std::string(": ") + summary.message;
  result.brief_report = summary.BriefReport();
  result.full_report = summary.FullReport();
  const std::vector<std::string> after = CheckFeasible(problem, result.fitted);
  if (!after.empty())  // the parametrisation guarantees feasibility: a bug otherwise
    throw std::logic_error("Tune: the fitted parameters break a precondition: " + after.front());
  return result;
}

}  // namespace apverify::analysis
