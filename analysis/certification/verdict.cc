// The verdict of a certification: what fails it, in one place.
#include "analysis/certification/evidence.h"
#include <algorithm>
#include <cmath>

#include "model/number_format.h"

namespace apverify::analysis {

Evidence::RatePrecondition& PreconditionAt(Evidence* e, double rate, const std::string& user) {
  auto& v = e->sampled_data_rates;
  auto it = std::find_if(v.begin(), v.end(), [&](const auto& r) { return r.bound.rate == rate; });
  if (it == v.end()) {
    Evidence::RatePrecondition r;
    r.bound = BoundSampledData(e->sampled_data_maxima, e->method, e->params.ap_plus, rate);
    r.peak = r.bound.peak;
    r.passes = r.bound.passes;
    it = v.insert(std::upper_bound(v.begin(), v.end(), rate,
                                   [](double x, const auto& r) { return x < r.bound.rate; }),
                  r);
  }
  if (std::find(it->used_by.begin(), it->used_by.end(), user) == it->used_by.end())
    it->used_by.push_back(user);
  return *it;
}

namespace {

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// The sampled-data precondition at every rate a deciding run used: the
// peak, plus the tolerance S4 lets accumulate at that rate, below V_c_hat.
void JudgePrecondition(Evidence* e) {
  if (!HasEnergyLaw(e->method)) return;
  for (const RunEvidence& r : e->runs)
    if (r.counts && r.control_rate > 0) PreconditionAt(e, r.control_rate, r.group + " " + r.name);
  const double vc = e->params.ap_plus.VcHat();
  for (Evidence::RatePrecondition& p : e->sampled_data_rates) {
    p.accumulated_tolerance = 0;
    for (const RunEvidence& r : e->runs)
      if (r.counts && r.control_rate == p.bound.rate)
        p.accumulated_tolerance = std::max(p.accumulated_tolerance, r.dissipation_accumulated);
    p.peak = p.bound.peak + p.accumulated_tolerance;
    p.passes = e->sampled_data_maxima.computed && p.peak < vc;
    const std::string at = "sampled-data precondition at " + model::FormatSignificant(p.bound.rate, 6) +
                           " Hz (used by " + Join(p.used_by) + ")";
    if (!e->sampled_data_maxima.computed)
      e->reasons.push_back(at + ": not computed: " + e->sampled_data_maxima.why_not);
    else if (!p.passes)
      e->reasons.push_back(at + ": E_A <= " + model::FormatSignificant(p.peak, 6) + " J >= V_c_hat " +
                           model::FormatSignificant(vc, 6) + " J (it passes from " +
                           model::FormatSignificant(p.bound.min_rate, 4) + " Hz)");
  }
  if (e->sampled_data_maxima.computed && !e->sampled_data_maxima.verified)
    e->not_shown.push_back(
        "sampled-data precondition: estimated, not proved: the verified enclosure did not bound "
        "every quantity within its box budget (precondition.max_boxes), so its maxima are the "
        "largest over its sampled box centres");
  if (!e->sampled_data_maxima.computed && e->sampled_data_rates.empty())
    e->reasons.push_back("sampled-data precondition not computed: " +
                         e->sampled_data_maxima.why_not);
}

}  // namespace

void DecideVerdict(Evidence* e) {
  e->reasons.clear();
  e->not_shown.clear();
  JudgePrecondition(e);
  // Only an energy law bounds E_A: AP and no module are baselines, whose
  // runs are evidence of nothing but themselves.
  if (e->method != Method::kApPlus && e->method != Method::kApPlusSwitch)
    e->reasons.push_back(std::string("method ") + ToString(e->method) +
                         " is a baseline without an energy bound: only ap+ and ap+switch can "
                         "be certified (its runs are reported, never a pass)");
  for (const ParamWarning& w : e->warnings)
    if (w.kind == ParamWarning::Kind::kUnsafe) e->reasons.push_back("parameters: " + w.text);
  for (const RunEvidence& r : e->runs) {
    if (!r.counts) continue;
    for (const InvariantResult& i : r.invariants)
      if (i.verdict == Verdict::kFail)
        e->reasons.push_back(r.group + " " + r.name + ": " + i.id + " violated: " + i.detail);
    if (r.exact.verdict == Verdict::kFail)
      e->reasons.push_back(r.group + " " + r.name + ": exact distance check failed: " +
                           r.exact.detail);
    // The continuous-time bound of d* (docs/distance_bound.md): a sample with
    // d* <= 0 is a violation; a bound that stays <= 0 is not shown.
    if (r.distance_bound_status == DistanceBoundStatus::kViolation)
      e->reasons.push_back(r.group + " " + r.name + ": d* = " +
                           model::FormatSignificant(r.sampled_min_distance, 6) + " m <= 0 at t = " +
                           model::FormatSignificant(r.bound_violation_time, 6) +
                           " s (a tick or a sample of the refinement between ticks)");
    if (r.bound_a3_breaches > 0)
      e->not_shown.push_back(r.group + " " + r.name + ": the continuous-time bound's acceleration "
                             "assumption A3 failed at " + std::to_string(r.bound_a3_breaches) +
                             " of " + std::to_string(r.bound_a3_checks) + " checks in the " +
                             std::to_string(r.bound_assumed_intervals) +
                             " interval(s) that rest on it: its bound is not shown there (raise "
                             "distance_bound.acceleration_margin)");
    for (const InvariantResult& i : r.invariants)
      if (i.verdict == Verdict::kOutsidePremise)
        e->not_shown.push_back(r.group + " " + r.name + ": " + i.id + ": " + i.detail +
                               ": the run shows nothing about the claims made under S1");
    if (r.distance_bound_status == DistanceBoundStatus::kInconclusive)
      e->not_shown.push_back(
          r.group + " " + r.name + ": d* between the ticks: sampled only, the continuous-time "
          "bound stays inconclusive" +
          (r.bound_inconclusive_intervals > 0
               ? " in " + std::to_string(r.bound_inconclusive_intervals) + " interval(s), first [" +
                     model::FormatSignificant(r.bound_inconclusive_from, 6) + ", " +
                     model::FormatSignificant(r.bound_inconclusive_to, 6) + "] s, after " +
                     std::to_string(r.bound_refine_samples) + " of " +
                     std::to_string(r.bound_refine_budget) + " refinement samples"
               : std::string(" (a tick that was not finite)")));
  }
  for (const FalsificationEvidence& f : e->falsification) {
    const std::string run = "falsification of " + f.scenario + " (" + ToString(f.optimizer) +
                            ", run " + std::to_string(f.run) + "): ";
    if (f.numerical_failures > 0)
      e->reasons.push_back(run + std::to_string(f.numerical_failures) +
                           " simulations did not complete (integrator failure or wall-clock "
                           "limit): inconclusive");
    if (f.falsified && !f.disagreement.empty())
      e->reasons.push_back(run + "a violation after " + std::to_string(f.simulations) +
                           " simulations that its replay does not reproduce (numerical "
                           "disagreement: " + f.disagreement + "): unresolved, no counterexample "
                           "written");
    else if (f.falsified)
      e->reasons.push_back(run + ToString(f.classification) + " violation, rho = " +
                           model::FormatSignificant(f.best_rho) + " after " + std::to_string(f.simulations) +
                           " simulations; replay: " + f.replay_command);
  }
  // The rate the real controller runs at: a violation found there or at any
  // faster rate fails (one found only at slower rates is reported, not a
  // failure of that rate).
  if (std::isfinite(e->required_rate))
    for (const RateEvidence& r : e->rate_sweep) {
      if (r.falsified && !r.from_falsification && r.rate >= e->required_rate)
        e->reasons.push_back("control rate " + model::FormatNumber(r.rate) + " Hz (required: " +
                             model::FormatNumber(e->required_rate) + " Hz or faster): " +
                             ToString(r.classification) + " violation, rho = " +
                             model::FormatSignificant(r.best_rho) +
                             (r.replay_command.empty() ? "" : "; replay: " + r.replay_command));
      else if (r.unresolved() && r.rate >= e->required_rate)
        e->reasons.push_back("control rate " + model::FormatNumber(r.rate) + " Hz (required: " +
                             model::FormatNumber(e->required_rate) + " Hz or faster): " +
                             "unresolved, violations its replay does not reproduce (" +
                             r.disagreements.front() + ")");
    }
  if (e->floor.lowered) {
    const EvidenceFloor& fl = e->floor;
    e->not_shown.push_back(
        "evidence floor: lowered by the config (falsification " +
        std::to_string(fl.falsification_simulations) + " simulations, horizon " +
        model::FormatNumber(fl.falsification_horizon) + " s, " + std::to_string(fl.control_points) +
        " control point(s) per dof, suite " + model::FormatNumber(fl.suite_time) +
        " s): below the defaults, a PASS is a smoke test, not a certification");
  }

  // An invariant that applies but that no deciding run ever exercised.
  for (const std::string& id : InvariantIds()) {
    bool applies = false, exercised = false;
    for (const RunEvidence& r : e->runs) {
      if (!r.counts) continue;
      for (const InvariantResult& i : r.invariants) {
        if (i.id != id || i.verdict == Verdict::kNotApplicable) continue;
        applies = true;
        exercised = exercised || i.verdict != Verdict::kNotExercised;
      }
    }
    if (applies && !exercised)
      e->not_shown.push_back(id + ": not exercised by any run that decides the verdict "
                                      "(no tick where it applies): the evidence shows nothing "
                                      "about it");
  }
  // The evidence floor: a PASS needs a minimum of evidence (a violation
  // found is conclusive whatever the amount, so this is judged last, and
  // only when nothing else failed).
  const EvidenceFloor& fl = e->floor;
  const bool failed = !e->reasons.empty();
  auto insufficient = [&](const std::string& what) {
    if (!failed)
      e->reasons.push_back("insufficient evidence: " + what +
                           (fl.lowered ? " (the config's evidence_floor)" : " (evidence_floor)"));
  };
  long simulations = 0;
  for (const FalsificationEvidence& f : e->falsification) {
    simulations += f.simulations;
    if (f.duration < fl.falsification_horizon)
      insufficient("falsification of " + f.scenario + " over " + model::FormatNumber(f.duration) +
                   " s; the floor is " + model::FormatNumber(fl.falsification_horizon) + " s");
  }
  if (simulations < fl.falsification_simulations)
    insufficient("the falsification made " + std::to_string(simulations) +
                 " simulations; the floor is " + std::to_string(fl.falsification_simulations));
  if (!e->falsification.empty() && e->control_points < fl.control_points)
    insufficient("the searched schedules have " + std::to_string(e->control_points) +
                 " control point(s) per dof; the floor is " + std::to_string(fl.control_points));
  double suite = 0;
  for (const RunEvidence& r : e->runs)
    if (r.counts && r.group == "scenario") suite += r.duration;
  if (suite < fl.suite_time)
    insufficient("the scenario suite simulated " + model::FormatNumber(suite) +
                 " s; the floor is " + model::FormatNumber(fl.suite_time) + " s");

  e->pass = e->reasons.empty();
}

}  // namespace apverify::analysis
