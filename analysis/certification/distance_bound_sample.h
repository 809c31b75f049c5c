#pragma once
// Internal to the continuous-time distance bound (distance_bound.cc and
// distance_bound_accelerations.cc): one state of the run with what the bound
// needs of it.
#include <vector>

#include <Eigen/Core>

#include "analysis/certification/distance_bound.h"

namespace apverify::analysis {

// One state of the run (a tick or a refined sample) with what the bound
// needs of it.
struct ContinuousDistanceBound::Sample {
  TickState state;            // f_applied: the command held from here on
  double d{NAN};              // d* [m]
  // qddot at this state under the command held before it (acc_in) and after
  // it (acc_out); the same within a held interval.
  Eigen::VectorXd acc_in, acc_out;
  std::vector<double> reach;            // per body and chain position [m or 1]
  std::vector<Eigen::Vector3d> centers;  // per bounding sphere, world [m]
  std::vector<double> lower;            // per pair: a lower bound of d_AB [m]
};

}  // namespace apverify::analysis
