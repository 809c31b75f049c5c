// The tuning problem's rules: the parameters' names and fields, the
// problem's own settings, the preconditions a parameter set breaks and the
// limits it sits on.
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "analysis/tuning/fit.h"
#include "model/number_format.h"

namespace apverify::analysis {
namespace {

constexpr TunedParam kAllParams[] = {TunedParam::kEAMax,  TunedParam::kEATrans, TunedParam::kD0,
                                     TunedParam::kAlpha,  TunedParam::kKappa,   TunedParam::kDStart,
                                     TunedParam::kDEnd,   TunedParam::kFMax,    TunedParam::kAMax};

}  // namespace

const FreeParam* FindFree(const TuningProblem& problem, TunedParam p) {
  for (const FreeParam& f : problem.free)
    if (f.param == p) return &f;
  return nullptr;
}

Eigen::VectorXd FreeValues(const TuningProblem& problem, const ApPlusParams& p) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(problem.free.size()));
  for (size_t i = 0; i < problem.free.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = GetParam(p, problem.free[i].param);
  return v;
}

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

namespace {

// The table's field of a tuned parameter (its key is ToString(p)).
double ApPlusParams::*FieldOf(TunedParam p) {
  for (const ParamField<ApPlusParams>& f : ApPlusParamFields())
    if (f.number && std::string(f.key) == ToString(p)) return f.number;
  throw std::logic_error(std::string("TunedParam ") + ToString(p) + " is no ApPlusParams field");
}

}  // namespace

double GetParam(const ApPlusParams& q, TunedParam p) { return q.*FieldOf(p); }

void SetParam(ApPlusParams* q, TunedParam p, double v) { q->*FieldOf(p) = v; }

std::vector<std::string> ValidateProblem(const TuningProblem& p) {
  std::vector<std::string> m;
  const auto positive = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0))
      m.push_back(std::string("TuningProblem.") + field + " = " + model::FormatNumber(v) + " violates " + field +
                  " > 0");
  };
  const auto non_negative = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v >= 0))
      m.push_back(std::string("TuningProblem.") + field + " = " + model::FormatNumber(v) + " violates " + field +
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
      m.push_back(name + ".lower = " + model::FormatNumber(f.lower) + " violates lower > 0");
    if (!(std::isfinite(f.upper) && f.upper > f.lower))
      m.push_back(name + ".upper = " + model::FormatNumber(f.upper) + " violates upper > lower (" +
                  model::FormatNumber(f.lower) + ")");
  }
  for (const Objective& o : p.objectives) {
    const std::string name = std::string("TuningProblem.objectives.") + ToString(o.metric);
    if (!(std::isfinite(o.weight) && o.weight > 0))
      m.push_back(name + ".weight = " + model::FormatNumber(o.weight) + " violates weight > 0");
    if (!std::isfinite(o.target)) m.push_back(name + ".target = " + model::FormatNumber(o.target) + " violates finite");
  }
  for (const std::string& v : p.initial.Validate()) m.push_back("initial: " + v);
  return m;
}

std::vector<std::string> CheckFeasible(const TuningProblem& problem, const ApPlusParams& p) {
  std::vector<std::string> m;
  const double tol = 1e-9;
  for (const FreeParam& f : problem.free) {
    const double v = GetParam(p, f.param);
    if (!(v >= f.lower * (1 - tol) && v <= f.upper * (1 + tol)))
      m.push_back(std::string(ToString(f.param)) + " = " + model::FormatNumber(v) + " violates its bounds [" +
                  model::FormatNumber(f.lower) + ", " + model::FormatNumber(f.upper) + "]");
  }
  const double vc = p.VcHat();
  if (!(p.E_A_max <= vc - problem.energy_margin + tol * vc))
    m.push_back("E_A_max = " + model::FormatNumber(p.E_A_max) + " violates E_A_max <= alpha d0 - margin = " +
                model::FormatNumber(vc) + " - " + model::FormatNumber(problem.energy_margin));
  if (!(p.E_A_trans <= p.E_A_max - problem.energy_gap + tol * p.E_A_max))
    m.push_back("E_A_trans = " + model::FormatNumber(p.E_A_trans) + " violates E_A_trans <= E_A_max - gap = " +
                model::FormatNumber(p.E_A_max) + " - " + model::FormatNumber(problem.energy_gap));
  if (!(p.d_end <= p.d_start - problem.distance_gap + tol))
    m.push_back("d_end = " + model::FormatNumber(p.d_end) + " violates d_end <= d_start - gap = " +
                model::FormatNumber(p.d_start) + " - " + model::FormatNumber(problem.distance_gap));
  if (problem.precondition_maxima != nullptr && problem.precondition_rate > 0) {
    const double peak = PreconditionPeak(problem, p);
    if (!(peak <= vc - problem.precondition_margin + tol * vc))
      m.push_back("the sampled-data precondition at " +
                  model::FormatNumber(problem.precondition_rate) + " Hz: the peak of E_A " +
                  model::FormatSignificant(peak, 6) + " J > V_c_hat - margin = " +
                  model::FormatNumber(vc) + " - " +
                  model::FormatSignificant(problem.precondition_margin, 4) +
                  " J (E_A,max and E_A,trans lower, or a faster rate)");
  }
  for (const std::string& v : p.Validate()) m.push_back(v);
  for (const ParamWarning& w : p.Warnings()) m.push_back(w.text);
  return m;
}

std::vector<std::string> ResidualNames(const TuningProblem& problem) {
  std::vector<std::string> out;
  for (const Objective& o : problem.objectives) out.push_back(ToString(o.metric));
  for (const FreeParam& f : problem.free) out.push_back(std::string("prior ") + ToString(f.param));
  return out;
}

std::vector<std::vector<std::string>> FindBindingLimits(const TuningProblem& problem,
                                                        const ApPlusParams& p) {
  const auto at = [](double v, double limit) {
    return std::abs(v - limit) <= 1e-7 * std::max(1.0, std::abs(limit));
  };
  const auto num = [](double v) { return model::FormatSignificant(v, 6); };
  std::vector<std::vector<std::string>> out;
  for (const FreeParam& fp : problem.free) {
    std::vector<std::string> limits;
    const double v = GetParam(p, fp.param);
    if (at(v, fp.lower)) limits.push_back("lower bound " + num(fp.lower));
    if (at(v, fp.upper)) limits.push_back("upper bound " + num(fp.upper));
    switch (fp.param) {
      case TunedParam::kEAMax:
        if (at(v, p.VcHat() - problem.energy_margin))
          limits.push_back("E_A_max <= alpha d0 - energy_margin = " +
                           num(p.VcHat() - problem.energy_margin));
        if (!FindFree(problem, TunedParam::kEATrans) && at(v, p.E_A_trans + problem.energy_gap))
          limits.push_back("E_A_max >= E_A_trans + energy_gap = " +
                           num(p.E_A_trans + problem.energy_gap));
        break;
      case TunedParam::kEATrans:
        if (at(v, p.E_A_max - problem.energy_gap))
          limits.push_back("E_A_trans <= E_A_max - energy_gap = " +
                           num(p.E_A_max - problem.energy_gap));
        break;
      case TunedParam::kD0:
      case TunedParam::kAlpha:
        if (!FindFree(problem, TunedParam::kEAMax) &&
            at(p.VcHat(), p.E_A_max + problem.energy_margin))
          limits.push_back("alpha d0 >= E_A_max + energy_margin = " +
                           num(p.E_A_max + problem.energy_margin));
        break;
      case TunedParam::kDEnd:
        if (at(v, p.d_start - problem.distance_gap))
          limits.push_back("d_end <= d_start - distance_gap = " +
                           num(p.d_start - problem.distance_gap));
        break;
      case TunedParam::kDStart:
        if (!FindFree(problem, TunedParam::kDEnd) && at(v, p.d_end + problem.distance_gap))
          limits.push_back("d_start >= d_end + distance_gap = " +
                           num(p.d_end + problem.distance_gap));
        break;
      default: break;
    }
    out.push_back(limits);
  }
  return out;
}

}  // namespace apverify::analysis
