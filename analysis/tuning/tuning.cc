#include "analysis/tuning/tuning.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/dynamic_numeric_diff_cost_function.h>
#include <yaml-cpp/yaml.h>

#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

constexpr TunedParam kAllParams[] = {TunedParam::kEAMax,  TunedParam::kEATrans, TunedParam::kD0,
                                     TunedParam::kAlpha,  TunedParam::kKappa,   TunedParam::kDStart,
                                     TunedParam::kDEnd,   TunedParam::kFMax,    TunedParam::kAMax};

std::string Num(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

const FreeParam* FindFree(const TuningProblem& problem, TunedParam p) {
  for (const FreeParam& f : problem.free)
    if (f.param == p) return &f;
  return nullptr;
}

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

Eigen::VectorXd FreeValues(const TuningProblem& problem, const ApPlusParams& p) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(problem.free.size()));
  for (size_t i = 0; i < problem.free.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = GetParam(p, problem.free[i].param);
  return v;
}

// The interval [lo, hi] a parameter may take given the ones before it (an
// empty one collapses onto hi, as ProjectFeasible does).
struct Interval {
  double lo, hi;
  double At(double s) const { return lo + s * (hi - lo); }
  double FractionOf(double v) const { return hi > lo ? Clamp((v - lo) / (hi - lo), 0, 1) : 0; }
};
Interval MakeInterval(double lo, double hi) { return {std::min(lo, hi), hi}; }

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
  if (em >= 0) {
    const double hi = std::min(problem.free[em].upper, p->alpha * p->d0 - problem.energy_margin);
    visit(em, MakeInterval(e_max_lo, hi));
  }
  if (et >= 0) {
    const double hi = std::min(problem.free[et].upper, p->E_A_max - problem.energy_gap);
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

const char* ToString(TunedParam p) {
  switch (p) {
    case TunedParam::kEAMax: return "E_A_max";
    case TunedParam::kEATrans: return "E_A_trans";
    case TunedParam::kD0: return "d0";
    case TunedParam::kAlpha: return "alpha";
    case TunedParam::kKappa: return "kappa";
    case TunedParam::kDStart: return "d_start";
    case TunedParam::kDEnd: return "d_end";
    case TunedParam::kFMax: return "f_max";
    case TunedParam::kAMax: return "a_max";
  }
  return "?";
}

bool ParseTunedParam(const std::string& name, TunedParam* p) {
  for (TunedParam t : kAllParams) {
    if (name == ToString(t)) {
      *p = t;
      return true;
    }
  }
  return false;
}

double GetParam(const ApPlusParams& q, TunedParam p) {
  switch (p) {
    case TunedParam::kEAMax: return q.E_A_max;
    case TunedParam::kEATrans: return q.E_A_trans;
    case TunedParam::kD0: return q.d0;
    case TunedParam::kAlpha: return q.alpha;
    case TunedParam::kKappa: return q.kappa;
    case TunedParam::kDStart: return q.d_start;
    case TunedParam::kDEnd: return q.d_end;
    case TunedParam::kFMax: return q.f_max;
    case TunedParam::kAMax: return q.a_max;
  }
  return NAN;
}

void SetParam(ApPlusParams* q, TunedParam p, double v) {
  switch (p) {
    case TunedParam::kEAMax: q->E_A_max = v; break;
    case TunedParam::kEATrans: q->E_A_trans = v; break;
    case TunedParam::kD0: q->d0 = v; break;
    case TunedParam::kAlpha: q->alpha = v; break;
    case TunedParam::kKappa: q->kappa = v; break;
    case TunedParam::kDStart: q->d_start = v; break;
    case TunedParam::kDEnd: q->d_end = v; break;
    case TunedParam::kFMax: q->f_max = v; break;
    case TunedParam::kAMax: q->a_max = v; break;
  }
}

std::vector<std::string> ValidateProblem(const TuningProblem& p) {
  std::vector<std::string> m;
  const auto positive = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0))
      m.push_back(std::string("TuningProblem.") + field + " = " + Num(v) + " violates " + field +
                  " > 0");
  };
  const auto non_negative = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v >= 0))
      m.push_back(std::string("TuningProblem.") + field + " = " + Num(v) + " violates " + field +
                  " >= 0");
  };
  positive("energy_margin", p.energy_margin);
  positive("energy_gap", p.energy_gap);
  positive("distance_gap", p.distance_gap);
  positive("function_tolerance", p.function_tolerance);
  non_negative("prior_weight", p.prior_weight);
  positive("fd_step", p.fd_step);
  positive("static_fd_step", p.static_fd_step);
  if (p.max_iterations < 1)
    m.push_back("TuningProblem.max_iterations = " + std::to_string(p.max_iterations) +
                " violates max_iterations >= 1");
  if (p.free.empty()) m.push_back("TuningProblem.free = [] violates at least one parameter");
  if (p.objectives.empty())
    m.push_back("TuningProblem.objectives = [] violates at least one objective");
  std::set<TunedParam> seen;
  for (const FreeParam& f : p.free) {
    const std::string name = std::string("TuningProblem.free.") + ToString(f.param);
    if (!seen.insert(f.param).second) m.push_back(name + " violates each parameter once");
    if (!(std::isfinite(f.lower) && f.lower > 0))
      m.push_back(name + ".lower = " + Num(f.lower) + " violates lower > 0");
    if (!(std::isfinite(f.upper) && f.upper > f.lower))
      m.push_back(name + ".upper = " + Num(f.upper) + " violates upper > lower (" +
                  Num(f.lower) + ")");
  }
  for (const Objective& o : p.objectives) {
    const std::string name = std::string("TuningProblem.objectives.") + ToString(o.metric);
    if (!(std::isfinite(o.weight) && o.weight > 0))
      m.push_back(name + ".weight = " + Num(o.weight) + " violates weight > 0");
    if (!std::isfinite(o.target)) m.push_back(name + ".target = " + Num(o.target) + " violates finite");
  }
  for (const std::string& v : p.initial.Validate()) m.push_back("initial: " + v);
  return m;
}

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
    const double hi = std::min(em->upper, p.alpha * p.d0 - problem.energy_margin);
    p.E_A_max = Clamp(p.E_A_max, std::min(e_max_lo, hi), hi);
  }
  if (et) {
    const double hi = std::min(et->upper, p.E_A_max - problem.energy_gap);
    p.E_A_trans = Clamp(p.E_A_trans, std::min(et->lower, hi), hi);
  }
  return p;
}

std::vector<std::string> CheckFeasible(const TuningProblem& problem, const ApPlusParams& p) {
  std::vector<std::string> m;
  const double tol = 1e-9;
  for (const FreeParam& f : problem.free) {
    const double v = GetParam(p, f.param);
    if (!(v >= f.lower * (1 - tol) && v <= f.upper * (1 + tol)))
      m.push_back(std::string(ToString(f.param)) + " = " + Num(v) + " violates its bounds [" +
                  Num(f.lower) + ", " + Num(f.upper) + "]");
  }
  const double vc = p.VcHat();
  if (!(p.E_A_max <= vc - problem.energy_margin + tol * vc))
    m.push_back("E_A_max = " + Num(p.E_A_max) + " violates E_A_max <= alpha d0 - margin = " +
                Num(vc) + " - " + Num(problem.energy_margin));
  if (!(p.E_A_trans <= p.E_A_max - problem.energy_gap + tol * p.E_A_max))
    m.push_back("E_A_trans = " + Num(p.E_A_trans) + " violates E_A_trans <= E_A_max - gap = " +
                Num(p.E_A_max) + " - " + Num(problem.energy_gap));
  if (!(p.d_end <= p.d_start - problem.distance_gap + tol))
    m.push_back("d_end = " + Num(p.d_end) + " violates d_end <= d_start - gap = " +
                Num(p.d_start) + " - " + Num(problem.distance_gap));
  for (const std::string& v : p.Validate()) m.push_back(v);
  for (const std::string& w : p.Warnings()) m.push_back(w);
  return m;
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

  result.fitted = FromFractions(problem, Eigen::Map<const Eigen::VectorXd>(s.data(), k));
  result.fitted_fractions.assign(s.begin(), s.end());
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

// ---- the tune config ------------------------------------------------------------

namespace {

using model::Dot;
using model::Index;
using model::InputError;
using model::YamlReader;

std::string Resolve(const std::string& config_path, const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(config_path).parent_path() / p;
  return p.lexically_normal().string();
}

class TuneParser {
 public:
  explicit TuneParser(YamlReader* reader) : r_(*reader) {}

  TuneConfig Parse() {
    TuneConfig c;
    c.path = r_.path();
    const YAML::Node& root = r_.root();
    if (!r_.CheckMap(root, "", {"name", "seed", "base", "parameters", "constraints",
                                "objectives", "prior_weight", "static", "paths", "targets",
                                "lag", "smoothing", "solver", "plot", "falsify"}))
      return c;
    c.name = r_.String(root, "", "name", std::string("tune"));
    const int seed = r_.Integer(root, "", "seed", 1);
    if (seed < 0) r_.Error(root["seed"], "seed", "must be >= 0");
    c.seed = static_cast<uint64_t>(std::max(0, seed));
    Base(root, &c);
    Parameters(root, &c);
    Constraints(root, &c);
    Objectives(root, &c);
    c.problem.prior_weight = r_.Number(root, "", "prior_weight", c.problem.prior_weight);
    if (c.problem.prior_weight < 0) r_.Error(root["prior_weight"], "prior_weight", "must be >= 0");
    Static(root, &c);
    Paths(root, &c);
    Targets(root, &c);
    Lags(root, &c);
    Smoothing(root, &c);
    Solver(root, &c);
    Plot(root, &c);
    Falsify(root, &c);
    CrossChecks(root, &c);
    return c;
  }

 private:
  // Loads a scenario named at `at`; its problems are listed after one line here.
  bool LoadScenarioAt(const YAML::Node& at, const std::string& key, const std::string& file,
                      Scenario* out) {
    const std::string path = Resolve(r_.path(), file);
    try {
      *out = LoadScenario(path);
      return true;
    } catch (const InputError& e) {
      r_.Error(at, key,
               "the scenario " + path + " has " + std::to_string(e.messages().size()) +
                   " error(s), listed below");
      for (const auto& m : e.messages()) extra_.push_back(m);
    }
    return false;
  }

  double PositiveNumber(const YAML::Node& map, const std::string& key, const char* name,
                        double fallback) {
    const double v = r_.Number(map, key, name, fallback);
    if (std::isfinite(v) && !(v > 0)) r_.Error(map[name], Dot(key, name), "must be > 0");
    return v;
  }

  void Base(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "base", true);
    if (!n.IsDefined()) return;
    const std::string file = r_.String(root, "", "base");
    if (file.empty()) return;
    c->base_path = Resolve(r_.path(), file);
    base_ok_ = LoadScenarioAt(n, "base", file, &c->base);
    if (base_ok_) {
      c->problem.initial = c->base.params.ap_plus;
      if (c->base.method != Method::kApPlus)
        r_.Error(n, "base",
                 std::string("its method is ") + ToString(c->base.method) +
                     "; must be ap+ (its parameters are the start of the fit)");
    }
  }

  void Parameters(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "parameters", true);
    if (!n.IsDefined()) return;
    if (!n.IsMap() || n.size() == 0) {
      r_.Error(n, "parameters",
               "must map parameter names (E_A_max, E_A_trans, d0, alpha, kappa, d_start, d_end, "
               "f_max, a_max) to {lower, upper}");
      return;
    }
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string name = it->first.Scalar();
      const std::string k = Dot("parameters", name);
      FreeParam f;
      if (!ParseTunedParam(name, &f.param)) {
        r_.Error(it->first, k,
                 "unknown parameter; must be E_A_max, E_A_trans, d0, alpha, kappa, d_start, "
                 "d_end, f_max or a_max");
        continue;
      }
      if (!r_.CheckMap(it->second, k, {"lower", "upper"})) continue;
      f.lower = r_.Number(it->second, k, "lower");
      f.upper = r_.Number(it->second, k, "upper");
      if (std::isfinite(f.lower) && !(f.lower > 0))
        r_.Error(it->second["lower"], Dot(k, "lower"), "must be > 0");
      if (std::isfinite(f.lower) && std::isfinite(f.upper) && !(f.upper > f.lower))
        r_.Error(it->second["upper"], Dot(k, "upper"),
                 "must be > lower (" + Num(f.lower) + ")");
      c->problem.free.push_back(f);
    }
    parameters_node_ = n;
  }

  void Constraints(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "constraints", false);
    if (!n.IsDefined()) return;
    const std::string k = "constraints";
    if (!r_.CheckMap(n, k, {"energy_margin", "energy_gap", "distance_gap"})) return;
    c->problem.energy_margin = PositiveNumber(n, k, "energy_margin", c->problem.energy_margin);
    c->problem.energy_gap = PositiveNumber(n, k, "energy_gap", c->problem.energy_gap);
    c->problem.distance_gap = PositiveNumber(n, k, "distance_gap", c->problem.distance_gap);
  }

  void Objectives(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "objectives", true);
    if (!n.IsDefined()) return;
    if (!n.IsSequence() || n.size() == 0) {
      r_.Error(n, "objectives", "must be a non-empty list of {metric, target, weight}");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string k = Index("objectives", i);
      if (!r_.CheckMap(n[i], k, {"metric", "target", "weight"})) continue;
      Objective o;
      const std::string name = r_.String(n[i], k, "metric");
      if (!name.empty() && !ParseMetric(name, &o.metric)) {
        r_.Error(n[i]["metric"], Dot(k, "metric"),
                 "must be config_access, position_access, speed_budget, dynamic_reach or "
                 "tracking_lag");
        continue;
      }
      o.target = r_.Number(n[i], k, "target", o.metric == Metric::kTrackingLag ? 0.0 : 1.0);
      o.weight = PositiveNumber(n[i], k, "weight", 1.0);
      c->problem.objectives.push_back(o);
      objective_nodes_.push_back(n[i]);
      objective_index_.push_back(i);
    }
  }

  void Static(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "static", false);
    const std::string k = "static";
    if (n.IsDefined() && r_.CheckMap(n, k, {"samples", "voxel", "body", "point"})) {
      c->samples = r_.Integer(n, k, "samples", c->samples);
      if (c->samples < 1) r_.Error(n["samples"], Dot(k, "samples"), "must be >= 1");
      c->voxel = PositiveNumber(n, k, "voxel", c->voxel);
      if (n["body"].IsDefined()) {
        const std::string body = r_.String(n, k, "body");
        if (base_ok_ && !body.empty()) {
          c->body = c->base.robot().FindBody(body);
          if (c->body < 0)
            r_.Error(n["body"], Dot(k, "body"), "names no body of robot " + c->base.robot().name);
        }
        c->point = r_.Vec3(n, k, "point", Eigen::Vector3d::Zero());
        return;
      }
      if (n["point"].IsDefined())
        r_.Error(n["point"], Dot(k, "point"), "needs static.body (the body the point is on)");
    }
    // Default: the base scenario's tracked point.
    if (base_ok_) {
      if (c->base.controller.type == ControllerSpec::Type::kTaskPd) {
        c->body = c->base.controller.task_pd.body;
        c->point = c->base.controller.task_pd.p_B;
      } else {
        r_.ErrorAt(root.Mark(), "static.body", "(none)",
                   "must be given: the base scenario's controller tracks no point");
      }
    }
  }

  void Paths(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "paths", false);
    if (!n.IsDefined()) return;
    if (!n.IsSequence()) {
      r_.Error(n, "paths", "must be a list of scenario files");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string k = Index("paths", i);
      if (!n[i].IsScalar() || n[i].Scalar().empty()) {
        r_.Error(n[i], k, "must be a scenario file");
        continue;
      }
      const std::string file = n[i].Scalar();
      Scenario s;
      if (LoadScenarioAt(n[i], k, file, &s)) {
        c->path_files.push_back(Resolve(r_.path(), file));
        c->paths.push_back(std::move(s));
      }
    }
  }

  // {scenario, name, duration, tolerance, p}; p replaces the reference's last
  // waypoint (task_pd only).
  bool RunSpec(const YAML::Node& node, const std::string& k, bool allow_point, std::string* name,
               Scenario* s, double* tolerance) {
    if (allow_point) {
      if (!r_.CheckMap(node, k, {"scenario", "name", "duration", "tolerance", "p"})) return false;
    } else if (!r_.CheckMap(node, k, {"scenario", "name", "duration", "tolerance"})) {
      return false;
    }
    const std::string file = r_.String(node, k, "scenario");
    if (file.empty()) return false;
    *name = r_.String(node, k, "name", std::filesystem::path(file).stem().string());
    *tolerance = PositiveNumber(node, k, "tolerance", 0.05);
    const bool has_duration = node["duration"].IsDefined();
    const double duration = has_duration ? PositiveNumber(node, k, "duration", 1.0) : 0.0;
    if (!LoadScenarioAt(node["scenario"], Dot(k, "scenario"), file, s)) return false;
    if (s->controller.type != ControllerSpec::Type::kTaskPd) {
      r_.Error(node["scenario"], Dot(k, "scenario"),
               "its controller must be task_pd (a tracked point with a reference)");
      return false;
    }
    if (has_duration && duration > 0) s->duration = duration;
    if (allow_point && node["p"].IsDefined()) {
      const Eigen::Vector3d p = r_.Vec3(node, k, "p");
      if (!p.allFinite()) return false;
      const Trajectory& ref = s->controller.task_pd.reference;
      std::vector<Eigen::VectorXd> values = ref.values();
      values.back() = p;
      s->controller.task_pd.reference = Trajectory(ref.times(), values, ref.interpolation());
    }
    return true;
  }

  void Targets(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "targets", false);
    if (!n.IsDefined()) return;
    if (!n.IsSequence()) {
      r_.Error(n, "targets", "must be a list of {scenario, p, duration, tolerance, name}");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      ReachTarget t;
      if (RunSpec(n[i], Index("targets", i), true, &t.name, &t.scenario, &t.tolerance))
        c->targets.push_back(std::move(t));
    }
  }

  void Lags(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "lag", false);
    if (!n.IsDefined()) return;
    if (!n.IsSequence()) {
      r_.Error(n, "lag", "must be a list of {scenario, duration, tolerance, name}");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      LagCase l;
      if (RunSpec(n[i], Index("lag", i), false, &l.name, &l.scenario, &l.tolerance))
        c->lags.push_back(std::move(l));
    }
  }

  void Smoothing(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "smoothing", false);
    if (!n.IsDefined()) return;
    const std::string k = "smoothing";
    if (!r_.CheckMap(n, k, {"distance", "energy", "error"})) return;
    c->widths.distance = PositiveNumber(n, k, "distance", c->widths.distance);
    c->widths.energy = PositiveNumber(n, k, "energy", c->widths.energy);
    c->widths.error = PositiveNumber(n, k, "error", c->widths.error);
  }

  void Solver(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "solver", false);
    if (!n.IsDefined()) return;
    const std::string k = "solver";
    if (!r_.CheckMap(n, k, {"max_iterations", "fd_step", "static_fd_step",
                            "function_tolerance", "max_wall_s", "threads", "plant"}))
      return;
    TuningProblem& p = c->problem;
    p.max_iterations = r_.Integer(n, k, "max_iterations", p.max_iterations);
    if (p.max_iterations < 1) r_.Error(n["max_iterations"], Dot(k, "max_iterations"), "must be >= 1");
    p.fd_step = PositiveNumber(n, k, "fd_step", p.fd_step);
    if (p.fd_step >= 0.5)
      r_.Error(n["fd_step"], Dot(k, "fd_step"), "must be < 0.5 (of the parameter's interval)");
    p.static_fd_step = PositiveNumber(n, k, "static_fd_step", p.static_fd_step);
    if (p.static_fd_step >= 0.5)
      r_.Error(n["static_fd_step"], Dot(k, "static_fd_step"),
               "must be < 0.5 (of the parameter's interval)");
    p.function_tolerance = PositiveNumber(n, k, "function_tolerance", p.function_tolerance);
    c->threads = r_.Integer(n, k, "threads", c->threads);
    if (c->threads < 1) r_.Error(n["threads"], Dot(k, "threads"), "must be >= 1");
    const std::string plant = r_.String(n, k, "plant", PlantName(c->plant));
    IntegratorType type{};
    if (plant == "scenario")
      c->plant.reset();
    else if (ParseIntegratorType(plant, &type) && IsFastPlant(type))
      c->plant = type;
    else
      r_.Error(n["plant"], Dot(k, "plant"),
               "must be eigen-rk-merson, eigen-rk4 (the fast plant) or scenario (each "
               "scenario's own integrator)");
    c->max_wall_s = PositiveNumber(n, k, "max_wall_s", c->max_wall_s);
  }

  void Plot(const YAML::Node& root, TuneConfig* c) {
    if (!c->problem.free.empty()) c->plot_param = c->problem.free.front().param;
    const YAML::Node n = r_.Child(root, "", "plot", false);
    if (!n.IsDefined()) return;
    const std::string k = "plot";
    if (!r_.CheckMap(n, k, {"param", "points"})) return;
    if (n["param"].IsDefined()) {
      const std::string name = r_.String(n, k, "param");
      if (!ParseTunedParam(name, &c->plot_param) || !FindFree(c->problem, c->plot_param))
        r_.Error(n["param"], Dot(k, "param"), "must be one of the tuned parameters");
    }
    c->plot_points = r_.Integer(n, k, "points", c->plot_points);
    if (c->plot_points < 2) r_.Error(n["points"], Dot(k, "points"), "must be >= 2");
  }

  void Falsify(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "falsify", true);
    if (!n.IsDefined()) return;
    const std::string k = "falsify";
    if (!r_.CheckMap(n, k, {"scenario", "budget", "optimizer", "control_points",
                            "effort_fraction", "interpolation", "max_wall_s"}))
      return;
    TuneFalsifySpec& f = c->falsify;
    const std::string file = r_.String(n, k, "scenario");
    if (!file.empty() && LoadScenarioAt(n["scenario"], Dot(k, "scenario"), file, &f.scenario))
      f.scenario_path = Resolve(r_.path(), file);
    f.options.budget = r_.Integer(n, k, "budget", 30);
    if (f.options.budget < 1) r_.Error(n["budget"], Dot(k, "budget"), "must be >= 1");
    f.options.optimizer = r_.String(n, k, "optimizer", f.options.optimizer);
    const auto& names = FalsifierOptimizers();
    if (std::find(names.begin(), names.end(), f.options.optimizer) == names.end())
      r_.Error(n["optimizer"], Dot(k, "optimizer"),
               "must be crs2, isres, direct-l, mlsl, bobyqa, sbplx, neldermead or random");
    f.options.space.control_points =
        r_.Integer(n, k, "control_points", f.options.space.control_points);
    if (f.options.space.control_points < 1)
      r_.Error(n["control_points"], Dot(k, "control_points"), "must be >= 1");
    f.options.space.effort_fraction =
        r_.Number(n, k, "effort_fraction", f.options.space.effort_fraction);
    if (!(f.options.space.effort_fraction > 0 && f.options.space.effort_fraction <= 1))
      r_.Error(n["effort_fraction"], Dot(k, "effort_fraction"), "must be > 0 and <= 1");
    const std::string interp = r_.String(n, k, "interpolation", "linear");
    if (!ParseInterpolation(interp, &f.options.space.interpolation))
      r_.Error(n["interpolation"], Dot(k, "interpolation"), "must be constant, linear or pchip");
    f.options.max_wall_s = PositiveNumber(n, k, "max_wall_s", f.options.max_wall_s);
    f.options.seed = DeriveSeed(c->seed, 1);
    f.options.threads = c->threads;  // random search gives the same result with any count
  }

  // Rules across sections: every objective has its data, the start is feasible.
  void CrossChecks(const YAML::Node& root, TuneConfig* c) {
    for (size_t i = 0; i < c->problem.objectives.size(); ++i) {
      const Metric m = c->problem.objectives[i].metric;
      const YAML::Node& at = objective_nodes_[i]["metric"];
      const std::string key = Dot(Index("objectives", objective_index_[i]), "metric");
      if (m == Metric::kSpeedBudget && c->paths.empty())
        r_.Error(at, key, "needs paths (scenario files of reference paths)");
      if (m == Metric::kDynamicReach && c->targets.empty())
        r_.Error(at, key, "needs targets");
      if (m == Metric::kTrackingLag && c->lags.empty()) r_.Error(at, key, "needs lag cases");
    }
    if (!r_.ok() || !base_ok_) return;
    for (const std::string& m : ValidateProblem(c->problem))
      r_.ErrorAt(root.Mark(), "parameters", "(problem)", m);
    if (!r_.ok()) return;
    const ApPlusParams start =
        ProjectFeasible(c->problem, FreeValues(c->problem, c->problem.initial));
    for (const std::string& m : CheckFeasible(c->problem, start))
      r_.ErrorAt(parameters_node_.Mark(), "parameters", "(bounds)",
                 "no parameters within the bounds meet the preconditions: " + m);
  }

 public:
  std::vector<std::string> extra_;

 private:
  YamlReader& r_;
  bool base_ok_{false};
  YAML::Node parameters_node_;
  std::vector<YAML::Node> objective_nodes_;
  std::vector<size_t> objective_index_;  // each objective's index in the file's list
};

TuneConfig ParseWith(YamlReader& reader) {
  reader.ThrowIfErrors();
  TuneParser parser(&reader);
  TuneConfig c = parser.Parse();
  if (!reader.ok() || !parser.extra_.empty()) {
    std::vector<std::string> all = reader.errors();
    all.insert(all.end(), parser.extra_.begin(), parser.extra_.end());
    throw InputError(std::move(all));
  }
  return c;
}

}  // namespace

TuneConfig LoadTuneConfig(const std::string& path) {
  YamlReader reader(path);
  return ParseWith(reader);
}

TuneConfig ParseTuneConfig(const std::string& path, const std::string& text) {
  YamlReader reader(path, text);
  return ParseWith(reader);
}

std::string PlantName(const std::optional<IntegratorType>& plant) {
  return plant ? ToString(*plant) : "scenario";
}

ReachabilitySetup BuildReachabilitySetup(const TuneConfig& c) {
  ReachabilitySetup s;
  s.widths = c.widths;
  s.max_wall_s = c.max_wall_s;
  s.threads = c.threads;
  const std::optional<IntegratorType>& plant = c.plant;
  const model::RobotModel& model = *c.base.model;
  s.statics = SampleConfigurations(model, c.body, c.point, c.samples, c.voxel, DeriveSeed(c.seed, 0));
  for (const Scenario& p : c.paths)
    s.paths.push_back(SampleReferencePath(OnPlant(p, plant), c.max_wall_s));
  s.targets = c.targets;
  for (ReachTarget& t : s.targets) t.scenario = OnPlant(t.scenario, plant);
  s.lags = c.lags;
  for (LagCase& l : s.lags) l.scenario = OnPlant(l.scenario, plant);
  return s;
}

namespace {

// The shortest text that reads back as exactly x (std::to_chars).
std::string Shortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// The AP+ method block of `p`, every key written, every number exact.
YAML::Node MethodNode(const ApPlusParams& p) {
  YAML::Node m;
  m["name"] = "ap+";
  m["d0"] = Shortest(p.d0);
  m["d_start"] = Shortest(p.d_start);
  m["d_end"] = Shortest(p.d_end);
  m["alpha"] = Shortest(p.alpha);
  m["kappa"] = Shortest(p.kappa);
  m["epsilon"] = Shortest(p.epsilon);
  m["E_A_trans"] = Shortest(p.E_A_trans);
  m["E_A_max"] = Shortest(p.E_A_max);
  m["a_max"] = Shortest(p.a_max);
  m["f_max"] = Shortest(p.f_max);
  m["gamma"] = Shortest(p.gamma);
  m["enable_damping"] = p.enable_damping;
  m["hold_omega_one"] = p.hold_omega_one;
  m["enable_limiting"] = p.enable_limiting;
  return m;
}

YAML::Node LoadYamlFile(const std::string& path, const char* what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError({path + ": cannot read the " + std::string(what) + ": " + e.what()});
  }
}

// A relative file name of `base_path`'s folder made absolute (in place).
void Absolute(YAML::Node node, const std::string& base_path) {
  if (!node.IsDefined() || !node.IsScalar() || node.Scalar() == "builtin") return;
  std::filesystem::path p(node.Scalar());
  if (p.is_relative())
    node = std::filesystem::absolute(std::filesystem::path(base_path).parent_path() / p)
               .lexically_normal()
               .string();
}

std::string Emit(const YAML::Node& root, const std::string& comment) {
  YAML::Emitter out;
    out << root;
  std::string text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  return text + out.c_str() + "\n";
}

}  // namespace

std::string ScenarioWithParamsYaml(const std::string& base_path, const ApPlusParams& p,
                                   const std::string& comment) {
  YAML::Node root = LoadYamlFile(base_path, "scenario");
  Absolute(root["robot"], base_path);
  if (root["name"].IsDefined() && root["name"].IsScalar())
    root["name"] = root["name"].Scalar() + "_tuned";
  root["method"] = MethodNode(p);
  return Emit(root, comment);
}

std::string CertifyConfigWithParamsYaml(const std::string& config_path, const ApPlusParams& p,
                                        const std::string& comment) {
  YAML::Node root = LoadYamlFile(config_path, "certification config");
  Absolute(root["robot"], config_path);
  for (YAML::Node list : {root["scenarios"], root["falsification"]["scenarios"]})
    if (list.IsDefined() && list.IsSequence())
      for (size_t i = 0; i < list.size(); ++i) Absolute(list[i], config_path);
  if (root["name"].IsDefined() && root["name"].IsScalar())
    root["name"] = root["name"].Scalar() + "_tuned";
  root["method"] = MethodNode(p);
  return Emit(root, comment);
}

}  // namespace apverify::analysis
