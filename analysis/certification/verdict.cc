// The verdict of a certification: what fails it, in one place.
#include "analysis/certification/evidence.h"
#include "model/number_format.h"

namespace apverify::analysis {

void DecideVerdict(Evidence* e) {
  e->reasons.clear();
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
  }
  for (const FalsificationEvidence& f : e->falsification) {
    const std::string run = "falsification of " + f.scenario + " (" + ToString(f.optimizer) +
                            ", run " + std::to_string(f.run) + "): ";
    if (f.numerical_failures > 0)
      e->reasons.push_back(run + std::to_string(f.numerical_failures) +
                           " simulations did not complete (integrator failure or wall-clock "
                           "limit): inconclusive");
    if (f.falsified)
      e->reasons.push_back(run + ToString(f.classification) + " violation, rho = " +
                           model::FormatSignificant(f.best_rho) + " after " + std::to_string(f.simulations) +
                           " simulations; replay: " + f.replay_command);
  }
  e->pass = e->reasons.empty();
}

}  // namespace apverify::analysis
