#pragma once
// The certification engine behind `apverify certify` and `apverify check`:
// runs a config's scenario suite, the comparison experiments, a budgeted
// falsification and a sweep of control rates, monitoring every invariant of
// analysis/invariants.h, and gathers the evidence.
#include <string>

#include "analysis/certification/certify_config.h"
#include "reports/evidence.h"

namespace apverify::verifier {

struct CertificationOptions {
  std::string command{"certify"};  ///< recorded in the evidence
  std::string out;                 ///< output folder (figures, traces, counterexamples)
  bool experiments{true};          ///< run the comparison experiments (if the config asks)
  bool rate_sweep{true};           ///< run the config's control-rate sweep
  bool plots{true};                ///< render figures with gnuplot
};

/// Runs everything and returns the evidence with its verdict decided.
/// Counterexamples are written to OUT/counterexamples/ as they are found.
reports::Evidence RunCertification(const analysis::CertifyConfig& config,
                                   const CertificationOptions& options);

}  // namespace apverify::verifier
