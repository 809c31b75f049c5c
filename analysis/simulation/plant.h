#pragma once
#include <memory>
#include <string>

#include <Eigen/Core>

#include "model/robot_model.h"

namespace apverify::analysis {

/// The fast plant tier: the same multibody model as the Simbody plant, its
/// forward dynamics computed by the project's own recursive algorithms
/// (model::RobotModel::CalcForwardDynamics: CRBA, RNEA, L D L^T) and
/// integrated by an explicit Runge-Kutta method in Eigen whose steps end on
/// the control ticks. Between two calls of AdvanceTo the generalized forces
/// are held (zero-order hold); joint damping is the description's viscous
/// damping and the end stops are RobotModel::CalcStopForce, as in the Simbody
/// plant. Once built it allocates nothing.
class FastPlant {
 public:
  enum class Method {
    /// Merson's embedded 4(3) pair with error control (the method of Simbody's
    /// default integrator): relative accuracy, at most max_step per step.
    kRkMerson,
    /// The classic fourth-order Runge-Kutta method at a fixed step: every
    /// interval AdvanceTo is given is split into equal steps of at most
    /// max_step (1 ms if max_step is 0). No error control.
    kRk4,
  };

  /// @throws std::invalid_argument unless accuracy is in (0, 1) and
  /// max_step >= 0.
  FastPlant(const model::RobotModel& model, Method method, double accuracy, double max_step);
  ~FastPlant();
  FastPlant(const FastPlant&) = delete;
  FastPlant& operator=(const FastPlant&) = delete;

  /// Sets time [s] and state (q, qdot).
  /// @throws std::invalid_argument if the sizes are not the model's.
  void Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);

  /// M, g and c that the caller has computed already at a state (q, qdot),
  /// by the same model functions the plant calls (the control tick's), and
  /// optionally the model data SetState was called on at that q (its
  /// joints' sines and cosines).
  struct StateTerms {
    const Eigen::VectorXd* q;
    const Eigen::VectorXd* qdot;
    const Eigen::MatrixXd* M;
    const Eigen::VectorXd* g;
    const Eigen::VectorXd* c;
    const model::ModelData* data{nullptr};
  };

  /// Integrates from time() to t_end with the generalized forces f held.
  /// Returns false, leaving the state at the last accepted step and the
  /// reason in failure(), if the step size underflows or the state stops
  /// being finite. If `terms` is given and its state is the plant's, bit for
  /// bit, the first stage solves with its M, g and c instead of computing
  /// them again by the recursive algorithms (the same to round-off:
  /// tests/analysis/simulation/simulator_test.cc). A step attempt that is
  /// rejected leaves its first stage for the next attempt from the same state.
  /// If `terms` has data at the plant's q, bit for bit, the steps from that
  /// state take their stages' angle reference (RobotModel::SetAngleReference)
  /// from it instead of calling sincos again: the same numbers.
  bool AdvanceTo(double t_end, const Eigen::VectorXd& f, const StateTerms* terms = nullptr);

  /// The plant's equation of motion, M(q) qddot + c(q, qdot) + g(q) = f - D qdot
  /// + f_stop(q, qdot) (D the diagonal joint damping, f_stop the end stops),
  /// solved for qddot by model::RobotModel::CalcForwardDynamics.
  void CalcAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                        const Eigen::VectorXd& f, Eigen::VectorXd* qddot);

  /// The Merson step's size factor for the next step from this one's error
  /// norm: 0.9 (accuracy / err)^(1/4) (a fourth-order local error, with a
  /// safety factor), clamped to [0.1, 5].
  static double StepFactor(double err, double accuracy);

  double time() const { return t_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qdot() const { return v_; }
  const std::string& failure() const { return failure_; }
  long num_steps_taken() const { return steps_taken_; }
  long num_steps_attempted() const { return steps_attempted_; }
  /// Evaluations of the equation of motion (solves for qddot; a first stage
  /// kept from a rejected attempt is not evaluated again).
  long num_evaluations() const { return evaluations_; }

 private:
  // One step of size h from (q_, v_) into (q1_, v1_); the error norm of an
  // embedded method (0 for RK4). `reference`: model data at q_ (the
  // caller's), whose sines and cosines serve the stages, or null.
  double AttemptStep(double h, const Eigen::VectorXd& f, const model::ModelData* reference);
  void Stage(int i, const Eigen::VectorXd& f);
  // rhs_ = f - D qdot + f_stop(q, qdot).
  void AppliedForces(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     const Eigen::VectorXd& f);
  // qddot from M, g, c at (q, qdot): M qddot = f - c - g - D qdot + f_stop;
  // false (nothing computed) if M is not positive definite.
  bool Solve(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& f,
             const Eigen::MatrixXd& M, const Eigen::VectorXd& g, const Eigen::VectorXd& c,
             Eigen::VectorXd* qddot);

  const model::RobotModel& model_;
  std::unique_ptr<model::ModelData> data_;
  Method method_;
  double accuracy_, max_step_;
  double t_{0}, h_next_{0};
  Eigen::VectorXd q_, v_, q1_, v1_, qs_, vs_;
  Eigen::MatrixXd kq_, kv_;  // stage derivatives, one column per stage
  Eigen::VectorXd damping_, rhs_, acc_;
  model::SmallLdlt ldlt_;  // of the caller's M
  // Whether column 0 of kq_, kv_ holds the derivative at (q_, v_) under the
  // forces of the current AdvanceTo.
  bool stage0_valid_{false};
  std::string failure_;
  long steps_taken_{0}, steps_attempted_{0}, evaluations_{0};
};

}  // namespace apverify::analysis
