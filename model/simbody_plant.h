#pragma once
/// @file
/// The reference plant: a RobotModel's Simbody system integrated by one of
/// Simbody's integrators. The system is built once with the model and shared
/// (read only) by every plant; a plant owns its integrator and its State.
/// Simbody stays behind this header.

#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "model/robot_model.h"

namespace apverify::model {

/// Simbody's integrators.
enum class SimbodyIntegrator { kRkMerson, kRk3, kRk2, kVerlet, kExplicitEuler, kCpodes };

/// Generalized forces computed from the state inside the plant's dynamics:
/// a controller evaluated continuously rather than sampled. Called by the
/// integrator at every stage of every step, rejected trial steps included.
class ForceCallback {
 public:
  virtual ~ForceCallback() = default;
  /// Writes the generalized forces tau (size N) at time t and state (q, qdot).
  virtual void CalcForce(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                         Eigen::VectorXd* tau) = 0;
};

/// One run of the Simbody plant. Sampled mode (no callback): the actuator
/// forces are held in the state between two AdvanceTo calls (zero-order
/// hold). Continuous mode: the callback's forces are added inside the
/// dynamics, and AdvanceTo's forces are ignored.
class SimbodyPlant {
 public:
  /// How an AdvanceTo ended.
  enum class Status { kOk, kTimedOut, kFailed };

  /// @throws std::invalid_argument unless accuracy is in (0, 1) and
  /// max_step >= 0 (0: the integrator's choice).
  SimbodyPlant(const RobotModel& model, SimbodyIntegrator type, double accuracy, double max_step,
               ForceCallback* continuous = nullptr);
  ~SimbodyPlant();
  SimbodyPlant(const SimbodyPlant&) = delete;
  SimbodyPlant& operator=(const SimbodyPlant&) = delete;

  /// Starts a run at t = 0 from (q, qdot) that ends at `final_time` [s].
  /// `return_every_step` makes AdvanceTo return to its caller's clock check
  /// after every internal step (continuous control, which has no tick to
  /// stop at). @throws std::invalid_argument for wrong sizes;
  /// std::runtime_error if Simbody rejects the start.
  void Reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, double final_time,
             bool return_every_step);

  /// Integrates to t_end with `f` held (sampled mode; f ignored in
  /// continuous mode). `timed_out` is asked every 256 internal steps; true
  /// stops with kTimedOut. kFailed: the integrator stopped before t_end
  /// (failure() says why). Simbody's exceptions propagate.
  Status AdvanceTo(double t_end, const Eigen::VectorXd& f,
                   const std::function<bool()>& timed_out = {});

  double time() const;
  /// The state at time(), into *q and *qdot (sized N).
  void GetState(Eigen::VectorXd* q, Eigen::VectorXd* qdot) const;
  const std::string& failure() const { return failure_; }

  /// qddot of the plant at (q, qdot) with actuator forces f (Simbody's
  /// forward dynamics: gravity, joint dampers, f), for cross-checks.
  void CalcAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                        const Eigen::VectorXd& f, Eigen::VectorXd* qddot);
  /// T + V_g of Simbody's own energy functions at the current state [J].
  double CalcMechanicalEnergy() const;

  long num_steps_taken() const;
  long num_steps_attempted() const;
  long num_realizations() const;

 private:
  struct Impl;
  const RobotModel& model_;
  std::unique_ptr<Impl> impl_;
  std::string failure_;
};

}  // namespace apverify::model
