#include "analysis/falsification/sampled_data_gate.h"

#include <memory>

#include "analysis/bounds/sampled_data.h"

namespace apverify::analysis {

void AttachSampledData(Scenario* s, const bounds::EnclosureOptions& options,
                       const std::string& cache_dir) {
  if (!s->model || !HasEnergyLaw(s->method)) return;
  const double vc = s->params.ap_plus.VcHat();
  if (!(vc > 0) || !std::isfinite(vc)) return;
  const bounds::ModelEnclosure e = bounds::EncloseModelCached(*s->model, vc, options, cache_dir);
  SampledDataMaxima m = MaximaFromEnclosure(e, *s->model);
  if (m.computed && !AllFinite(m)) m = MaximaFromEnclosure(e, *s->model, true);
  s->sampled_data = std::make_shared<const SampledDataMaxima>(std::move(m));
}

bool SampledDataHolds(const Scenario& s, std::string* why) {
  if (!s.sampled_data || !(s.control_rate > 0) || !HasEnergyLaw(s.method)) return true;
  const SampledDataMaxima& m = *s.sampled_data;
  if (!m.computed || m.energy != s.params.ap_plus.VcHat()) return true;  // not this V_c_hat's
  const SampledDataBound b = BoundSampledData(m, s.method, s.params.ap_plus, s.control_rate);
  if (!b.passes && why) *why = DescribeSampledData(m, b);
  return b.passes;
}

}  // namespace apverify::analysis
