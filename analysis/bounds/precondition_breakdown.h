#pragma once
/// @file
/// What the sampled-data peak is made of (`apverify precondition`): the
/// peak's excess over E_A,max split into the terms of bounds B1-B3
/// (docs/sampled_data.md), each with its share and the model quantity behind
/// it, and the peak's sensitivity to each parameter that leaves V_c_hat (and
/// so the enclosed maxima) as it is. The terms are the bound's own formulas
/// evaluated in double; they sum to BoundSampledData's peak - E_A,max up to
/// its outward rounding.

#include <string>
#include <vector>

#include "analysis/bounds/sampled_data.h"

namespace apverify::analysis {

/// One additive term of peak - E_A,max [J].
struct PreconditionTerm {
  std::string name;      ///< e.g. "B2: the free power P over the period"
  std::string quantity;  ///< the model quantity behind it: "P", "v_q", "v_d", "a_d", "L_g"
  double value{0};       ///< [J]; the offset E_A,trans - E_A,max of B2 is negative
  double share{0};       ///< value / the sum of the positive terms (0 for a negative one)
};

/// The change of the peak when one parameter grows by 10 %.
struct PreconditionSensitivity {
  std::string parameter;  ///< E_A_max, E_A_trans, f_max, kappa, epsilon
  double value{0};        ///< the parameter's value
  double peak_change{0};  ///< [J] peak(1.1 x value) - peak(value)
  double min_rate_change{0};  ///< [Hz] the same for the smallest passing rate
};

struct PreconditionBreakdown {
  SampledDataBound bound;
  /// "B2" (from a tick below E_A,trans under any command) or "B3" (from the
  /// transitional zone under the limited command): the branch the peak takes.
  std::string branch;
  std::vector<PreconditionTerm> terms;  ///< sum: peak - E_A,max
  /// The largest term's quantity: what the model contributes most.
  std::string dominant_quantity;
  std::vector<PreconditionSensitivity> sensitivities;  ///< largest |peak_change| first
};

/// The breakdown for ap+ (or ap+switch) with `p` at `rate` [Hz] > 0 from
/// the model's maxima `m` (m.computed).
PreconditionBreakdown BreakDownPrecondition(const SampledDataMaxima& m, Method method,
                                            const ApPlusParams& p, double rate);

}  // namespace apverify::analysis
