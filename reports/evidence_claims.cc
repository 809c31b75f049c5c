// The sentences the evidence supports, shared by evidence.json, report.html
// and the JUnit file: each says what was checked and how hard.
#include <cmath>

#include "model/number_format.h"
#include "reports/evidence.h"

namespace apverify::reports {

using model::FormatNumber;
using model::FormatSignificant;

namespace {

// "R runs x N simulations" of one rate's search.
std::string Effort(int runs, long budget) {
  return std::to_string(runs) + (runs == 1 ? " run" : " runs") + " x " + std::to_string(budget) +
         " simulations";
}

// Everything searched at `rate`: "R runs x N simulations" of the first search
// and of the self-check, if any.
std::string EffortAt(const analysis::Evidence& e, double rate) {
  std::string t;
  for (const analysis::RateEvidence& r : e.rate_sweep) {
    if (r.rate != rate || r.from_falsification) continue;
    t += (t.empty() ? "" : " and ") + Effort(r.runs_planned, r.budget) +
         (r.self_check ? " of the self-check (fresh seeds)" : "");
  }
  return t;
}

}  // namespace

std::string RateClaim(const analysis::RateEvidence& r) {
  const std::string at = FormatNumber(r.rate) + " Hz";
  const std::string sims = std::to_string(r.simulations) + " simulations";
  const std::string by = r.from_falsification ? " of the falsification stage"
                         : r.self_check       ? " of the self-check (fresh seeds, twice the runs)"
                                              : "";
  if (r.falsified)
    return "violation found at " + at + " (" + analysis::ToString(r.classification) +
           ", rho " + FormatSignificant(r.best_rho) + ") after " + sims + by +
           (r.from_falsification ? ""
                                 : " (run " + std::to_string(r.runs - 1) + " of up to " +
                                       Effort(r.runs_planned, r.budget) +
                                       "; its replay reproduces it)") +
           (r.self_check ? ": the first search missed it" : "");
  if (r.unresolved())
    return "unresolved at " + at + ": " + std::to_string(r.disagreements.size()) +
           " violation(s) in " + Effort(r.runs_planned, r.budget) + by +
           " that their replay does not reproduce (numerical disagreement), none that it does";
  std::string t = "no violation found at " + at + " in " + Effort(r.runs_planned, r.budget) + by +
                  " (" + sims + ", best rho " + FormatSignificant(r.best_rho) + ")";
  if (r.uniform_samples > 0 && std::isfinite(r.violation_probability_upper))
    t += "; 95 % bound on the violation probability of a uniform input: " +
         FormatSignificant(r.violation_probability_upper) + " (" +
         std::to_string(r.uniform_samples) + " uniform samples)";
  return t;
}

std::string RateClaim(const analysis::RateEvidence& r, double fastest_falsified_rate) {
  std::string t = RateClaim(r);
  if (!r.falsified && std::isfinite(fastest_falsified_rate) && r.rate < fastest_falsified_rate)
    t += "; but a violation was found at " + FormatNumber(fastest_falsified_rate) +
         " Hz, a faster rate: this slower rate counts as violated";
  return t;
}

std::string RateBoundaryClaim(const analysis::Evidence& e) {
  if (e.rate_sweep.empty()) return "no control-rate search was run";
  const double fastest = e.rate_sweep.back().rate;
  const double slowest = e.rate_sweep.front().rate;
  const bool f = std::isfinite(e.fastest_falsified_rate);
  const bool u = std::isfinite(e.slowest_unfalsified_rate);
  std::string missed;
  for (const analysis::RateEvidence& r : e.rate_sweep)
    if (r.self_check && r.falsified)
      missed += (missed.empty() ? "" : ", ") + FormatNumber(r.rate) + " Hz";
  if (!missed.empty())
    missed = "; the self-check found violations the first search missed at " + missed +
             " and the boundary moved";
  if (!f && u)
    return "no violation found at any rate searched (" + FormatNumber(slowest) + " to " +
           FormatNumber(fastest) + " Hz; at " + FormatNumber(e.slowest_unfalsified_rate) +
           " Hz " + EffortAt(e, e.slowest_unfalsified_rate) +
           "): a search result, not a proof of safety at any rate" + missed;
  if (!u)
    return "no rate searched is clean: a violation (or an unresolved search) at the fastest "
           "rate searched (" + FormatNumber(fastest) + " Hz)" + missed;
  const double s = e.slowest_unfalsified_rate;
  return "violations found at " + FormatNumber(e.fastest_falsified_rate) + " Hz; none found at " +
         FormatNumber(s) + " Hz (" + EffortAt(e, s) +
         ") nor at any faster rate searched: the boundary found by search lies in (" +
         (f ? FormatNumber(e.fastest_falsified_rate) : std::string("0")) + ", " +
         FormatNumber(s) + "] Hz (not a proof of safety above it)" + missed;
}

bool DistanceBounded(const analysis::RunEvidence& r) {
  return r.distance_bound_status == analysis::DistanceBoundStatus::kPositive &&
         r.distance_bound > 0;
}

std::string DistanceClaim(const analysis::RunEvidence& r) {
  using analysis::DistanceBoundStatus;
  const std::string m = FormatSignificant(r.distance_bound, 6) + " m";
  const std::string sampled =
      FormatSignificant(std::isfinite(r.sampled_min_distance) ? r.sampled_min_distance
                                                              : r.min_distance, 6) + " m";
  const std::string refined =
      r.bound_refined_intervals == 0
          ? "from the " + std::to_string(r.bound_intervals) + " intervals' ends alone"
          : std::to_string(r.bound_refined_intervals) + " of " +
                std::to_string(r.bound_intervals) +
                " intervals refined along the re-integrated trajectory with " +
                std::to_string(r.bound_refine_samples) + " d* samples";
  switch (r.distance_bound_status) {
    case DistanceBoundStatus::kPositive:
      return "d* >= " + m + " over [0, " + FormatNumber(r.duration) +
             "] s (continuous-time bound; sampled minimum " + sampled + "; " + refined + ")";
    case DistanceBoundStatus::kViolation:
      return "violation: d* = " + sampled + " <= 0 at t = " +
             FormatSignificant(r.bound_violation_time, 6) + " s (" +
             (r.collided ? "at a control tick" : "between the ticks, a sample of the refinement") +
             ")";
    case DistanceBoundStatus::kInconclusive: {
      std::string t = "sampled only: d* >= " + sampled +
                      " at the samples; the continuous-time bound stays inconclusive";
      if (r.bound_a3_breaches > 0)
        t += ": its acceleration assumption A3 failed at " + std::to_string(r.bound_a3_breaches) +
             " of " + std::to_string(r.bound_a3_checks) + " checks where it was used";
      else if (r.bound_inconclusive_intervals > 0)
        t += " in " + std::to_string(r.bound_inconclusive_intervals) + " interval(s), first [" +
             FormatSignificant(r.bound_inconclusive_from, 6) + ", " +
             FormatSignificant(r.bound_inconclusive_to, 6) + "] s, after " +
             std::to_string(r.bound_refine_samples) + " of " +
             std::to_string(r.bound_refine_budget) + " refinement samples";
      else
        t += " (a tick whose state or d* was not finite)";
      return t;
    }
    case DistanceBoundStatus::kNotComputed: break;
  }
  return "sampled only: d* >= " + sampled +
         " at the samples (no continuous-time bound: " +
         (r.control_rate > 0 ? "too few ticks" : "continuous control holds no command") + ")";
}

}  // namespace apverify::reports

namespace apverify::reports {
namespace {

using analysis::Evidence;
using analysis::RunEvidence;
using analysis::Verdict;

std::string Count(long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Deciding runs, those that touched an end stop, and their ticks.
struct RunTally {
  long runs{0}, outside{0}, saturated{0}, periods{0}, runs_above{0};
};
RunTally Tally(const Evidence& e) {
  RunTally t;
  for (const RunEvidence& r : e.runs) {
    if (!r.counts) continue;
    ++t.runs;
    for (const auto& i : r.invariants) {
      if (i.id == "joint_range" && i.verdict == Verdict::kOutsidePremise) ++t.outside;
      if (i.id == "feasible_forces" && i.verdict == Verdict::kFail) ++t.saturated;
    }
    t.periods += r.periods_above_ceiling;
    t.runs_above += r.periods_above_ceiling > 0;
  }
  return t;
}

Claim PreconditionClaim(const Evidence& e) {
  Claim c;
  c.id = "sampled_data_precondition";
  const analysis::SampledDataMaxima& m = e.sampled_data_maxima;
  const double vc = e.params.ap_plus.VcHat();
  if (!m.computed) {
    c.label = "not shown";
    c.holds = false;
    c.statement = "the sampled-data precondition was not computed: " + m.why_not;
    return c;
  }
  c.label = m.verified ? "proved under" : "estimated";
  double threshold = NAN;
  std::string at;
  for (const Evidence::RatePrecondition& p : e.sampled_data_rates) {
    threshold = p.bound.min_rate;
    at += (at.empty() ? "" : "; ") + FormatNumber(p.bound.rate) + " Hz: E_A <= " +
          FormatSignificant(p.peak, 6) + " J" +
          (p.accumulated_tolerance > 0
               ? " (" + FormatSignificant(p.accumulated_tolerance, 3) + " J of it from S4)"
               : "") +
          (p.passes ? "" : ", which is not below V_c_hat");
    c.holds = c.holds && p.passes;
  }
  c.statement = "AP+ keeps E_A < V_c_hat = " + FormatSignificant(vc, 6) +
                " J for every nominal command in the actuator box and every start in the safe "
                "set at control rates >= " +
                (std::isfinite(threshold) ? FormatSignificant(threshold, 4) + " Hz"
                                          : std::string("no rate")) +
                (at.empty() ? "" : " (at the rates the runs use, " + at + ")");
  const RunTally t = Tally(e);
  if (m.verified)
    c.rests_on.push_back(
        {"model", "proven",
         "the rigid multibody model with gravity and viscous damping, the law of eqs. 14-22 held "
         "over each period; every configuration-dependent maximum enclosed over the whole joint "
         "box by interval arithmetic with outward rounding (" +
             std::to_string(e.enclosure.boxes) + " boxes" +
             (e.enclosure.open_boxes > 0 ? ", " + std::to_string(e.enclosure.open_boxes) +
                                               " left open at the budget (their bounds stand)"
                                         : std::string()) +
             ")"});
  else
    c.rests_on.push_back(
        {"S6", "assumed",
         "the configuration-dependent maxima are the largest over " +
             std::to_string(e.enclosure.boxes) +
             " sampled box centres of the enclosure, which did not bound every quantity within "
             "its budget: an estimate of each supremum, not a bound"});
  c.rests_on.push_back(
      {"S1", "checked",
       "no end-stop force: every joint within its range at every tick of the " +
           Count(t.runs, "deciding run", "deciding runs") +
           (t.outside > 0 ? "; " + Count(t.outside, "run touched a stop and lies", "runs touched a stop and lie") +
                                " outside the claim"
                          : std::string("; none touched a stop"))});
  c.rests_on.push_back(
      {"S3", "checked",
       "the law's command delivered unsaturated above E_A,trans: feasible_forces in every "
       "deciding run (a saturated one fails the verdict)"});
  c.rests_on.push_back(
      {"S4", "assumed",
       "above E_A,max the law dissipates from tick to tick; " +
           (t.periods > 0 ? "checked by the dissipation invariant in " +
                                Count(t.periods, "period", "periods") + " of " +
                                Count(t.runs_above, "run", "runs") +
                                ", and the tolerances it allowed over consecutive periods added "
                                "to the peak"
                          : std::string("no deciding run went above E_A,max: not checked here"))});
  return c;
}

Claim DistanceBoundClaim(const RunEvidence& r) {
  Claim c;
  c.id = "continuous_distance_bound";
  c.subject = r.group + " " + r.name;
  c.statement = DistanceClaim(r);
  using analysis::DistanceBoundStatus;
  if (r.distance_bound_status == DistanceBoundStatus::kViolation) {
    c.label = "searched";
    c.holds = false;
    return c;
  }
  if (!DistanceBounded(r)) {
    c.label = "not shown";
    return c;
  }
  c.label = "proved under";
  c.rests_on.push_back({"A0", "assumed",
                        "the integrator's states at the ticks are the run's trajectory (its "
                        "accuracy, not part of the bound)"});
  c.rests_on.push_back({"A4", "checked",
                        "the fast distance tier's d* at the samples is the exact one: the exact "
                        "tier agrees at the run's closest approach"});
  if (r.bound_proven_intervals > 0)
    c.rests_on.push_back(
        {"acceleration", "proven",
         "the verified acceleration bound over the joint box in " +
             Count(r.bound_proven_intervals, "interval", "intervals") +
             " (no stop reachable, kinetic energy below V_c_hat: shown from each interval's "
             "start)"});
  if (r.bound_assumed_intervals > 0)
    c.rests_on.push_back(
        {"A3", r.bound_a3_checks > 0 ? "checked" : "assumed",
         "acceleration within kappa times its ends' values in " +
             Count(r.bound_assumed_intervals, "interval", "intervals") + ", checked at " +
             Count(r.bound_a3_checks, "(dof, sample)", "(dof, sample) pairs") +
             " at their sub-intervals' midpoints, " + std::to_string(r.bound_a3_breaches) +
             " breaches"});
  return c;
}

}  // namespace

std::vector<Claim> EvidenceClaims(const Evidence& e) {
  std::vector<Claim> out;
  if (analysis::HasEnergyLaw(e.method)) out.push_back(PreconditionClaim(e));
  for (const RunEvidence& r : e.runs)
    if (r.counts) out.push_back(DistanceBoundClaim(r));
  long sims = 0, violations = 0;
  for (const auto& f : e.falsification) {
    sims += f.simulations;
    violations += f.falsified;
  }
  if (!e.falsification.empty()) {
    Claim c;
    c.id = "falsification";
    c.label = "searched";
    c.holds = violations == 0;
    c.statement = violations == 0 ? "no violation of the energy bound or of d* > 0 in " +
                                         std::to_string(sims) + " simulations of the search"
                                   : std::to_string(violations) +
                                         " falsification run(s) found a violation";
    out.push_back(c);
  }
  if (!e.rate_sweep.empty()) {
    Claim c;
    c.id = "rate_boundary";
    c.label = "searched";
    c.statement = RateBoundaryClaim(e);
    out.push_back(c);
  }
  return out;
}

std::string ClaimLabelText(const Claim& c) {
  if (c.label != "proved under") return c.label;
  std::string s = "proved under";
  bool first = true;
  for (const ClaimBasis& b : c.rests_on) {
    if (b.status == "proven") continue;
    s += std::string(first ? " " : ", ") + b.id + " (" + b.status + ")";
    first = false;
  }
  return first ? "proved" : s;
}

}  // namespace apverify::reports
