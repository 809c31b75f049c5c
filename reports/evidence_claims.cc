// The sentences the evidence supports, shared by evidence.json, report.html
// and the JUnit file: each says what was checked and how hard.
#include <cmath>

#include "model/number_format.h"
#include "reports/evidence.h"

namespace apverify::reports {

using model::FormatNumber;
using model::FormatSignificant;

std::string RateClaim(const analysis::RateEvidence& r) {
  const std::string at = FormatNumber(r.rate) + " Hz";
  const std::string sims = std::to_string(r.simulations) + " simulations";
  if (r.falsified)
    return "violation found at " + at + " (" + analysis::ToString(r.classification) +
           ", rho " + FormatSignificant(r.best_rho) + ") after " + sims +
           (r.from_falsification ? " of the falsification stage" : "");
  std::string t = "no violation found at " + at + " in " + sims + " (best rho " +
                  FormatSignificant(r.best_rho) + ")";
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
  if (!f)
    return "no violation found at any rate searched (" + FormatNumber(slowest) + " to " +
           FormatNumber(fastest) + " Hz): a search result, not a proof of safety at any rate";
  if (!u)
    return "a violation was found at the fastest rate searched (" + FormatNumber(fastest) +
           " Hz)";
  return "violations found at " + FormatNumber(e.fastest_falsified_rate) +
         " Hz; none found at " + FormatNumber(e.slowest_unfalsified_rate) +
         " Hz nor at any faster rate searched: the boundary found by search lies in (" +
         FormatNumber(e.fastest_falsified_rate) + ", " +
         FormatNumber(e.slowest_unfalsified_rate) + "] Hz (not a proof of safety above it)";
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
             "] s (continuous-time bound; sampled minimum " + sampled + "; " + refined + ")" +
             (r.bound_a3_breaches > 0
                  ? "; but its acceleration assumption A3 failed at " +
                        std::to_string(r.bound_a3_breaches) + " of " +
                        std::to_string(r.bound_a3_checks) + " refinement checks"
                  : "");
    case DistanceBoundStatus::kViolation:
      return "violation: d* = " + sampled + " <= 0 at t = " +
             FormatSignificant(r.bound_violation_time, 6) + " s (" +
             (r.collided ? "at a control tick" : "between the ticks, a sample of the refinement") +
             ")";
    case DistanceBoundStatus::kInconclusive: {
      std::string t = "sampled only: d* >= " + sampled +
                      " at the samples; the continuous-time bound stays inconclusive";
      if (r.bound_inconclusive_intervals > 0)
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
