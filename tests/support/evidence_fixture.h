#pragma once
// Hand-made evidence for the verdict and report tests: a sampled-data
// precondition that was computed (verified) and passes at any rate, so that
// a test of something else is not failed by a precondition it never set.
#include "analysis/certification/evidence.h"

namespace apverify::test {

inline void GivePassingPrecondition(analysis::Evidence* e) {
  analysis::SampledDataMaxima& m = e->sampled_data_maxima;
  m.computed = m.verified = true;
  m.why_not.clear();
  m.energy = e->params.ap_plus.VcHat();
  m.boxes = 1;
  m.v_q = 0.01;
  m.v_d = 0.001;
  m.free_power = 1;
  m.a_q = m.a_d = m.g_lipschitz = m.jacobian_lipschitz = 0;
}

}  // namespace apverify::test
