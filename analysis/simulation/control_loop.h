#pragma once
#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "analysis/simulation/nominal_controller.h"
#include "analysis/safety/safety_module.h"
#include "analysis/simulation/scenario.h"
#include "model/robot_model.h"
#include "model/simbody_plant.h"

namespace apverify::analysis {

/// The control tick of a scenario: the nominal controller, then the safety
/// module, then the actuators' saturation, at one state. It shares the
/// scenario's model and owns its data and every buffer it needs: a tick
/// allocates nothing. As a model::ForceCallback it is the continuous
/// controller of a Simbody plant.
class ControlLoop : public model::ForceCallback {
 public:
  /// @throws std::invalid_argument if the scenario's sizes do not fit the robot.
  ControlLoop(const Scenario& scenario, const NominalController& controller);

  const model::RobotModel& model() const { return model_; }
  /// V_c_hat of the method [J] (AP+'s for the method none, which is monitored
  /// with AP+'s potential and energy, eq. 14 and E_A = T + V_A).
  double energy_bound() const { return energy_bound_; }

  /// The tick at (t, q, qdot): f_o, f, the saturated f and the diagnostics.
  void Tick(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);
  /// Continuous control: the tick inside the plant's dynamics.
  void CalcForce(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                 Eigen::VectorXd* tau) override;

  /// M, g and c of the last tick's state (data().q(), data().qdot()).
  const Eigen::MatrixXd& M() const { return M_; }
  const Eigen::VectorXd& g() const { return g_; }
  const Eigen::VectorXd& c() const { return c_; }
  const Eigen::VectorXd& f_o() const { return f_o_; }
  const Eigen::VectorXd& f() const { return f_; }
  const Eigen::VectorXd& f_applied() const { return f_applied_; }
  const SafetyDiagnostics& diag() const { return diag_; }
  const model::Proximity& proximity() const { return prox_; }
  const model::ModelData& data() const { return *data_; }
  const NominalController& controller() const { return *controller_; }
  /// A context for the controller at the last tick's state.
  ControlContext context(double t) const;
  /// With `on`, every tick where an energy law cuts the nominal command (AP+:
  /// E_A >= E_A,max, eq. 19; the switching law: E_A > E_A,max, eq. 13) also
  /// evaluates the module with f_o := g (no nominal command): the command sent
  /// must be the same. nominal_influence() is |f - f(f_o := g)| there, NaN
  /// elsewhere; the certification's limiting invariant checks it. Allocates
  /// nothing.
  void ProbeNominal(bool on) { probe_nominal_ = on; }
  double nominal_influence() const { return nominal_influence_; }
  bool tick_saturated() const { return tick_saturated_; }
  bool ever_saturated() const { return ever_saturated_; }
  double max_saturation_ratio() const { return max_saturation_ratio_; }

 private:
  const Scenario& scenario_;
  const model::RobotModel& model_;
  std::unique_ptr<model::ModelData> data_;
  model::Proximity prox_;
  std::unique_ptr<SafetyModule> module_;
  std::unique_ptr<NominalController> controller_;
  bool probe_nominal_{false};
  double nominal_influence_{NAN};
  Eigen::VectorXd f_probe_;
  SafetyDiagnostics diag_probe_;
  Eigen::VectorXd effort_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd g_, c_, f_o_, f_, f_applied_;
  SafetyDiagnostics diag_;
  double cutoff_{0}, energy_bound_{NAN};
  bool tick_saturated_{false}, ever_saturated_{false};
  double max_saturation_ratio_{0};
};

}  // namespace apverify::analysis
