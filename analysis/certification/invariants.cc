#include "analysis/certification/invariants.h"

#include <algorithm>
#include <cstdio>

namespace apverify::analysis {
namespace {

std::string Format(const char* fmt, double a, double b, double c) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "pass";
    case Verdict::kFail: return "fail";
    case Verdict::kNotApplicable: return "n/a";
    case Verdict::kNotExercised: return "not exercised";
    case Verdict::kOutsidePremise: return "outside the premise";
  }
  return "?";
}

const std::vector<std::string>& InvariantIds() {
  static const std::vector<std::string> ids = {"energy_bound", "no_collision",    "dissipation",
                                               "limiting",     "feasible_forces", "joint_range",
                                               "completed"};
  return ids;
}

InvariantMonitor::InvariantMonitor(Method method, const SafetyParams& params,
                                   InvariantTolerances tol)
    : method_(method),
      p_(params.ap_plus),
      tol_(tol),
      energy_law_(HasEnergyLaw(method)) {}

void InvariantMonitor::Observe(const TraceRow& row) { Observe(row, NAN); }

void InvariantMonitor::Observe(const TraceRow& row, double rise_tolerance) {
  ++ticks_;
  const SafetyDiagnostics& d = row.diag;
  // d* = +inf (no pair) is a valid distance; NaN is not.
  if (std::isnan(d.d_star)) {
    if (nonfinite_d_++ == 0) t_nonfinite_ = row.t;
  } else if (d.d_star < min_d_) {
    min_d_ = d.d_star;
    t_min_d_ = row.t;
  }
  if (!energy_law_) return;
  if (!std::isfinite(d.E_A)) {
    if (nonfinite_E_++ == 0 && std::isnan(t_nonfinite_)) t_nonfinite_ = row.t;
    have_prev_ = false;  // the next step has no valid start
    return;
  }
  if (d.E_A > max_E_) {
    max_E_ = d.E_A;
    t_max_E_ = row.t;
  }
  // Dissipation: from a tick above E_A,max to the next (eqs. 19-22).
  if (!(have_prev_ && prev_E_ > p_.E_A_max)) streak_sum_ = 0;
  if (have_prev_ && prev_E_ > p_.E_A_max) {
    ++rise_ticks_;
    const bool derived = std::isfinite(rise_tolerance);
    if (!derived) ++constant_ticks_;
    const double limit = derived ? rise_tolerance : tol_.energy_rise * p_.VcHat();
    if (limit > tol_.max_period_tolerance && loose_periods_++ == 0) {
      loose_limit_ = limit;
      t_loose_ = row.t;
    }
    const double rise = d.E_A - prev_E_;
    streak_sum_ += limit;
    max_streak_sum_ = std::max(max_streak_sum_, streak_sum_);
    if (row.range_excursion > 0 || prev_excursion_ > 0) {
      // An end stop acted in the period: outside premise S1, not judged.
      ++stop_periods_;
      if (rise - limit > stop_excess_) stop_excess_ = rise - limit, t_stop_rise_ = row.t;
    } else if (rise - limit > max_excess_) {
      max_excess_ = rise - limit;
      max_rise_ = rise;
      rise_limit_ = limit;
      t_rise_ = row.t;
    }
  }
  // Limiting: f_o^L = 0 for E_A >= E_A,max (eqs. 18, 19: lambda_E = 0); the
  // switching law (13) drops f_o only for E_A > E_A,max.
  const bool cut = method_ == Method::kApPlusSwitch ? d.E_A > p_.E_A_max : d.E_A >= p_.E_A_max;
  if (cut) {
    ++fol_ticks_;
    // The module's own |f_o^L|, and the command it sent against the one it
    // sends with no nominal command at all (where the run probed it).
    double fol = std::isfinite(d.f_o_L_norm) ? d.f_o_L_norm : INFINITY;
    if (!std::isnan(row.nominal_influence)) fol = std::max(fol, row.nominal_influence);
    if (fol > max_fol_) {
      max_fol_ = fol;
      t_fol_ = row.t;
    }
  }
  have_prev_ = true;
  prev_E_ = d.E_A;
  prev_excursion_ = row.range_excursion;
}

InvariantResult InvariantMonitor::AboveCeiling(const char* id, const char* rule,
                                               const char* no_law, const char* never,
                                               const char* worst_format, const char* ticks_unit,
                                               double limit, long ticks, double worst,
                                               double time) const {
  InvariantResult r;
  r.id = id;
  r.rule = rule;
  r.limit = limit;
  r.ticks_checked = ticks;
  if (!energy_law_) {
    r.detail = std::string(no_law) + ToString(method_);
  } else if (ticks == 0) {
    r.verdict = Verdict::kNotExercised;  // no tick to judge: neither a pass nor a fail
    r.detail = never;
  } else {
    r.worst = worst;
    r.time = time;
    r.verdict = worst <= limit ? Verdict::kPass : Verdict::kFail;
    r.detail = Format(worst_format, worst, limit, time) + " over " + std::to_string(ticks) +
               ticks_unit;
  }
  return r;
}

std::vector<InvariantResult> InvariantMonitor::Finish(const SimulationResult& result) const {
  std::vector<InvariantResult> out;
  const double vc = p_.VcHat();
  {
    InvariantResult r;
    r.id = "energy_bound";
    r.rule = "E_A < V_c_hat = alpha d0 at every control tick (eq. 11)";
    r.limit = vc;
    r.ticks_checked = energy_law_ ? ticks_ : 0;
    if (!energy_law_) {
      r.detail = std::string("no energy bound for method ") + ToString(method_);
    } else if (nonfinite_E_ > 0) {
      r.verdict = Verdict::kFail;
      r.time = t_nonfinite_;
      r.detail = "E_A not finite on " + std::to_string(nonfinite_E_) + " ticks (first at t = " +
                 Format("%.3f s)", t_nonfinite_, 0.0, 0.0);
    } else if (ticks_ > 0) {
      r.worst = max_E_;
      r.time = t_max_E_;
      r.verdict = max_E_ < vc ? Verdict::kPass : Verdict::kFail;
      r.detail = Format("max E_A = %.6g J against V_c_hat = %.6g J (t = %.3f s)", max_E_, vc,
                        t_max_E_);
    } else {
      r.detail = "no control tick";
    }
    out.push_back(r);
  }
  {
    InvariantResult r;
    r.id = "no_collision";
    r.rule = "d* > 0 at every control tick (eq. 5)";
    r.limit = 0;
    r.worst = min_d_;
    r.time = t_min_d_;
    r.ticks_checked = ticks_;
    r.verdict = ticks_ == 0 ? Verdict::kNotApplicable
                            : (min_d_ > 0 && nonfinite_d_ == 0 ? Verdict::kPass : Verdict::kFail);
    r.detail = ticks_ == 0 ? "no control tick"
                           : Format("min d* = %.6g m (t = %.3f s)", min_d_, t_min_d_, 0.0);
    if (nonfinite_d_ > 0)
      r.detail += "; d* not a number on " + std::to_string(nonfinite_d_) + " ticks";
    out.push_back(r);
  }
  {
    // The tightest period: the one whose rise came closest to (or went
    // furthest over) its own tolerance.
    const char* rule =
        constant_ticks_ == 0
            ? "while E_A > E_A,max, E_A rises from one tick to the next by at most the "
              "integrator's error on E_A over the period (eqs. 19-22; the tolerance derived "
              "per period from the integrator's accuracy and steps)"
            : "while E_A > E_A,max, E_A rises by at most tol * V_c_hat per tick (eqs. 19-22; "
              "no error control to derive the tolerance from: eigen-rk4, or continuous control's "
              "interpolated states)";
    InvariantResult r = AboveCeiling(
        "dissipation", rule, "no energy regulation for method ",
        "E_A never exceeded E_A,max: nothing to dissipate",
        "largest rise against its tolerance: %.3g J (allowed %.3g J there, t = %.3f s)",
        " ticks above E_A,max", rise_limit_, rise_ticks_ - stop_periods_, max_rise_, t_rise_);
    if (stop_periods_ > 0) {
      const std::string note =
          std::to_string(stop_periods_) + " period(s) above E_A,max with an end stop engaged not "
          "judged (outside the premise S1: the stop's stored energy is not in E_A)" +
          (stop_excess_ > 0 ? Format("; the largest rise there exceeds its tolerance by %.3g J "
                                     "(t = %.3f s)", stop_excess_, t_stop_rise_, 0.0)
                            : std::string());
      const bool none_judged = rise_ticks_ == stop_periods_;
      if (none_judged && energy_law_) r.verdict = Verdict::kOutsidePremise;
      r.detail = (none_judged ? "" : r.detail + "; ") + note;
    }
    if (loose_periods_ > 0) {
      // A tolerance as large as the margin shows nothing: the check fails.
      r.verdict = Verdict::kFail;
      r.detail = Format("the derived tolerance of %.3g J at t = %.3f s exceeds %.3g J (1 %% of "
                        "V_c_hat less the sampled-data peak)",
                        loose_limit_, t_loose_, tol_.max_period_tolerance) +
                 " in " + std::to_string(loose_periods_) +
                 " period(s): the integrator's accuracy is too loose to show dissipation; " +
                 r.detail;
    }
    out.push_back(r);
  }
  out.push_back(AboveCeiling("limiting",
                             "|f_o^L| = 0 whenever E_A >= E_A,max (eqs. 18, 19), and the command "
                             "sent equals the one for no nominal command (f_o := g)",
                             "no nominal limiting for method ", "E_A never reached E_A,max",
                             "largest |f_o^L| %.3g (allowed %.3g, t = %.3f s)", " ticks",
                             tol_.limited_nominal, fol_ticks_, max_fol_, t_fol_));
  {
    InvariantResult r;
    r.id = "feasible_forces";
    r.rule = "no actuator saturated: the forces the module asks for are feasible";
    r.limit = 1;
    r.worst = result.max_saturation_ratio;
    r.ticks_checked = result.ticks;
    r.verdict = result.saturated ? Verdict::kFail : Verdict::kPass;
    r.detail = Format("max |f_i| / effort_i = %.4f, saturated on %.0f ticks",
                      result.max_saturation_ratio, static_cast<double>(result.saturated_ticks), 0.0);
    out.push_back(r);
  }
  {
    InvariantResult r;
    r.id = "joint_range";
    r.rule = "every joint within its range at every control tick: no end-stop force "
             "(assumption S1 of the bound; a run that overshoots by more than " +
             Format("%.3g", model::kJointRangeTolerance, 0, 0) + " rad or m is invalid)";
    r.limit = 0;
    r.worst = result.max_range_excursion;
    r.time = result.time_of_max_range_excursion;
    r.ticks_checked = result.ticks;
    r.verdict = result.left_joint_range ? Verdict::kFail
                : result.stop_ticks > 0 ? Verdict::kOutsidePremise
                                        : Verdict::kPass;
    r.detail = result.stop_ticks == 0
                   ? "no end stop engaged"
                   : Format("largest overshoot %.4g (rad or m) at t = %.3f s, an end stop engaged on "
                            "%.0f ticks",
                            result.max_range_excursion, result.time_of_max_range_excursion,
                            static_cast<double>(result.stop_ticks));
    if (result.left_joint_range)
      r.detail = "run invalid: " + r.detail;
    else if (result.stop_ticks > 0)
      r.detail = "outside the premise S1 (an end stop acted): " + r.detail;
    out.push_back(r);
  }
  {
    InvariantResult r;
    r.id = "completed";
    r.rule = "the integrator reached the end time";
    r.worst = result.sim_time_s;
    r.verdict = result.completed ? Verdict::kPass : Verdict::kFail;
    r.detail = result.completed ? "completed" : "stopped: " + result.failure;
    out.push_back(r);
  }
  return out;
}

ExactDistanceCheck CertifyDistance(const model::RobotModel& model, const Eigen::VectorXd& q,
                                   const InvariantTolerances& tol) {
  ExactDistanceCheck c;
  if (q.size() != model.num_dofs() || !q.allFinite()) {
    c.detail = "no critical configuration recorded";
    return c;
  }
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  model.SetState(q, Eigen::VectorXd::Zero(model.num_dofs()), data.get());
  model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
  c.fast = prox.closest.distance;
  model.CalcProximity(data.get(), 0.0, geometry::Backend::kExact, &prox);
  c.exact = prox.closest.distance;
  c.body_i = prox.closest.body_i;
  c.body_j = prox.closest.body_j;
  c.evaluated = true;
  const double diff = std::abs(c.fast - c.exact);
  c.verdict = (c.exact > 0 && diff <= tol.distance_agreement) ? Verdict::kPass : Verdict::kFail;
  c.detail = Format("exact d* = %.9f m, fast d* = %.9f m, |difference| = %.2g m", c.exact, c.fast,
                    diff);
  return c;
}

}  // namespace apverify::analysis
