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

}  // namespace apverify::reports
