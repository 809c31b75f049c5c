#pragma once
// Simbody plumbing of a RobotModel, for model/'s own sources and tests. Only
// .cc files include this header, so Simbody stays out of the project's public
// headers, and nothing outside model/ (and its tests) includes it.
#include <memory>
#include <mutex>
#include <vector>

#include <Eigen/Core>
#include <Simbody.h>

#include "model/robot_model.h"

namespace apverify::model {

class ForceCallback;

/// What a continuous controller needs inside the dynamics: the callback and
/// its scratch, one per run (held by the plant, pointed to from its State).
struct ContinuousSlot {
  ForceCallback* callback{nullptr};
  Eigen::VectorXd q, qdot, tau;
};

/// One Simbody system of a model. Built the same way every time (so every
/// copy integrates bit for bit alike), then read only.
struct SimbodySystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  /// Actuator forces, held in the state (zero-order hold between ticks).
  std::unique_ptr<SimTK::Force::DiscreteForces> actuators;
  /// The state's discrete variable holding the run's ContinuousSlot* (null:
  /// sampled control), read by the continuous-control force.
  SimTK::DiscreteVariableIndex continuous_slot;
  /// Per description body: its mobilized body.
  std::vector<SimTK::MobilizedBodyIndex> mobod;
  /// Per dof: the index of its coordinate in Simbody's q and u.
  std::vector<int> q_index;
  SimTK::State default_state;

  SimbodySystem() : matter(system), forces(system) {}
};

/// The model's Simbody systems. Simbody's System keeps mutable state of its
/// own while it realizes a State (two threads integrating one shared system
/// lose runs: measured, 2 of 6 random-search runs failed with 2 threads), so
/// every concurrent plant borrows a system of its own: a run builds none
/// once as many exist as runs have ever overlapped.
struct RobotModel::Impl {
  std::mutex mutex;
  std::vector<std::unique_ptr<SimbodySystem>> free;
  int built{0};
};

/// A Simbody system of `model`, held for the lease's lifetime.
class SimbodyLease {
 public:
  explicit SimbodyLease(const RobotModel& model);
  ~SimbodyLease();
  SimbodyLease(const SimbodyLease&) = delete;
  SimbodyLease& operator=(const SimbodyLease&) = delete;
  const SimbodySystem& get() const { return *system_; }
  const SimbodySystem* operator->() const { return system_.get(); }

 private:
  const RobotModel& model_;
  std::unique_ptr<SimbodySystem> system_;
};

/// The Simbody side of a model (model/ and its tests only).
struct SimbodyAccess {
  static RobotModel::Impl& Pool(const RobotModel& model) { return *model.impl_; }
  /// Builds one more system of the model.
  static std::unique_ptr<SimbodySystem> Build(const RobotModel& model) {
    return model.BuildSimbody();
  }
};

}  // namespace apverify::model
