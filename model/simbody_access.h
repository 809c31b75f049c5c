#pragma once
// Simbody plumbing of a RobotModel, for the simulator. Only .cc files include
// this header, so Simbody stays out of the project's public headers.
#include <vector>

#include <Simbody.h>

#include "model/robot_model.h"

namespace apverify::model {

struct RobotModel::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  /// Actuator forces, held in the state (zero-order hold between ticks).
  SimTK::Force::DiscreteForces* actuators{nullptr};
  /// Per description body: its mobilized body.
  std::vector<SimTK::MobilizedBodyIndex> mobod;
  /// Per dof: the index of its coordinate in Simbody's q and u.
  std::vector<int> q_index;
  SimTK::State default_state;

  Impl() : matter(system), forces(system) {}
};

struct ModelData::Impl {
  SimTK::State state;  ///< synced with (q, qdot) on demand (SyncSimbody)
  SimTK::Matrix M;
};

}  // namespace apverify::model
