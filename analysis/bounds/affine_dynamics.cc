// The body-frame terms (model/frame_dynamics.h) in affine forms over a box:
// what box_terms.cc evaluates inside its RoundingGuard. Compiled with
// -frounding-math.
#include "analysis/bounds/affine.h"
#include "analysis/bounds/taylor2.h"
#include "model/frame_dynamics_impl.h"

namespace apverify::model {
using apverify::analysis::bounds::Affine;
using apverify::analysis::bounds::Taylor2;
APVERIFY_FRAME_DYNAMICS(Affine)
APVERIFY_FRAME_DYNAMICS(Taylor2)
}  // namespace apverify::model
