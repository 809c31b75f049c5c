#pragma once
/// @file
/// The renderings of a certification's evidence (analysis/certification/
/// evidence.h): evidence.json (machine-readable), junit.xml (one test case
/// per invariant per run, for CI systems) and report.html (one
/// self-contained document for a reviewer).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/certification/evidence.h"
#include "reports/provenance.h"

namespace apverify::reports {

nlohmann::json EvidenceToJson(const analysis::Evidence& e, const Provenance& provenance);

/// What one rate's search showed, in the words every output uses: "violation
/// found at R Hz ..." or "no violation found at R Hz in N simulations (95 %
/// bound ...)", never "safe".
std::string RateClaim(const analysis::RateEvidence& r);
/// The same within its evidence: a rate where no violation was found, below
/// one where a violation was (`fastest_falsified_rate`), says that its own
/// search found none but that it is no better than the faster rate: one
/// story per report, never "safe" below a violation.
std::string RateClaim(const analysis::RateEvidence& r, double fastest_falsified_rate);
/// What the rate search showed about the boundary, as an interval of rates.
std::string RateBoundaryClaim(const analysis::Evidence& e);
/// What a run shows of d* over its horizon, in the words every output uses:
/// "d* >= m over [0, T] (continuous-time bound) ..." where the bound is
/// positive; "sampled only: ..." where it is not (inconclusive, with where,
/// or not computed); "violation: ..." where a sample has d* <= 0.
std::string DistanceClaim(const analysis::RunEvidence& r);
/// Whether the claim is the continuous-time one (the bound is positive).
bool DistanceBounded(const analysis::RunEvidence& r);
/// What a claim rests on: an assumption or premise, and whether it is
/// "proven", "checked" (where and how often) or "assumed".
struct ClaimBasis {
  std::string id;      ///< "S1", "A3", "model", ...
  std::string status;  ///< "proven", "checked" or "assumed"
  std::string how;     ///< in words
};
/// One claim of the evidence and the word its evidence allows: "proved"
/// (every step enclosed or derived, nothing assumed beyond the model),
/// "proved under" (named assumptions, each checked or assumed), "estimated"
/// (sampled), "searched" (no violation in N simulations), or "not shown".
struct Claim {
  std::string id;         ///< "sampled_data_precondition", "continuous_distance_bound", ...
  std::string subject;    ///< what it is about ("" or a run's name)
  std::string label;
  std::string statement;
  std::vector<ClaimBasis> rests_on;
  bool holds{true};       ///< false: the evidence refutes it (a reason of the verdict)
};
/// Every claim of the evidence, in the order every output lists them.
std::vector<Claim> EvidenceClaims(const analysis::Evidence& e);
/// "proved under S1 (checked), S3 (checked), S4 (assumed)".
std::string ClaimLabelText(const Claim& c);

/// JUnit XML: a testsuite per run (a test case per invariant and the exact
/// distance check), one for the parameters' preconditions and one for the
/// falsification (a test case per run).
std::string EvidenceToJUnit(const analysis::Evidence& e);
/// A self-contained HTML document; the figures are read from `dir` and
/// embedded as data: URIs (a missing figure is named in the report).
std::string EvidenceToHtml(const analysis::Evidence& e, const Provenance& provenance,
                           const std::string& dir);

}  // namespace apverify::reports
