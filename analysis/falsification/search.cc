#include "analysis/falsification/search.h"

#include <stdexcept>

#include "analysis/falsification/search_internal.h"

namespace apverify::analysis {

FalsifierResult Falsify(const Scenario& scenario, const FalsifierOptions& options) {
  const std::vector<OptionViolation> bad = options.Validate();
  if (!bad.empty())
    throw std::invalid_argument(bad.front().field + " = " + bad.front().value + "; " +
                                bad.front().rule);
  const InputMapping mapping(scenario, *scenario.model, options.space);
  if (options.optimizer == Optimizer::kRandom)
    return internal::RandomSearch(scenario, mapping, options);
  return internal::NloptSearch(scenario, mapping, options);
}

}  // namespace apverify::analysis
