#pragma once
/// @file
/// The self-collision-avoidance safety module, placed after the nominal
/// controller (paper Fig. 1): it maps the nominal command f_o to the command f
/// sent to the plant. Pure math on given inputs: the caller supplies M(q),
/// gravity compensation g(q) and the proximity of the collision pairs.

#include <limits>
#include <memory>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "analysis/safety/safety_params.h"
#include "model/proximity.h"

namespace apverify::analysis {

/// Inputs of one Compute() call. All members are views of caller-owned data;
/// nothing is copied or owned. Bind only named objects (never expressions),
/// and keep them alive for the duration of the call.
struct SafetyInput {
  const Eigen::VectorXd& q;     ///< joint positions, size N [rad or m]
  const Eigen::VectorXd& qdot;  ///< joint velocities, size N [rad/s or m/s]
  const Eigen::VectorXd& f_o;   ///< nominal command, size N [N m or N]
  const Eigen::MatrixXd& M;     ///< mass matrix M(q), N x N, symmetric
                                ///< positive definite [kg m^2 or kg]
  /// Gravity compensation g = dV_g/dq^T: the command that holds the robot
  /// still, size N [N m or N].
  const Eigen::VectorXd& g;
  /// Closest pair (always, if P_c is non-empty; body_i < 0 means "no pair",
  /// treated as d* = +infinity) with 3xN Jacobians, plus for AP every pair
  /// with d_ij <= ProximityCutoff() in `within` (others there are ignored).
  const model::Proximity& prox;
};

/// Zones of the d*-E_A plane (paper Fig. 2) for AP+. The energy conditions
/// take precedence, so the zones partition the plane:
///  - kAvoidance:   E_A > E_A_max. lambda_E = 0: f_o^L = 0, damping and the
///                  dissipative potential force fully on (eqs. 19-22).
///  - kTransitional: E_A_trans <= E_A <= E_A_max (any d*): nominal control
///                  blended out, its norm limited by eq. (18); if also
///                  d* <= d_start, the acceleration limit (23)-(27) applies.
///  - kLimitedAcceleration: E_A < E_A_trans and d* <= d_start: only the
///                  acceleration limit (23)-(27) modifies f_o. (Empty when
///                  V_A(d_start) >= E_A_trans, e.g. for Table 1:
///                  V_A(0.2 m) = 6000 J > 4800 J.)
///  - kNominal:     E_A < E_A_trans and d* > d_start: f = f_o exactly.
/// For ap+switch (eq. 13) only kNominal (E_A <= E_A_max) and kAvoidance
/// (E_A > E_A_max) occur. kNotApplicable: methods "none" and "ap".
enum class Zone {
  kNotApplicable,
  kNominal,
  kLimitedAcceleration,
  kTransitional,
  kAvoidance,
  /// The inputs were not finite (see SafetyModule::Compute): the module
  /// commanded its safe command, not the law.
  kFault,
};

/// "n/a", "nominal", "limited-acceleration", "transitional", "avoidance",
/// "fault".
const char* ToString(Zone zone);

/// The AP+ zone (see Zone) of a state with shortest distance d_star [m] and
/// artificial energy E_A [J].
Zone ClassifyZone(double d_star, double E_A, const ApPlusParams& params);

/// What one Compute() call saw and decided. Quantities a method does not
/// define stay NaN.
struct SafetyDiagnostics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  double d_star{kNaN};  ///< d* (eq. 5) [m]; +inf if there is no pair
  int body_i{-1};       ///< closest pair, body i (p_1* lies on it)
  int body_j{-1};       ///< closest pair, body j (p_2* lies on it)
  int num_pairs{0};     ///< pairs contributing to V_A (d_ij <= d0)
  double V_A{kNaN};     ///< artificial potential [J]: eq. (6) for AP,
                        ///< eq. (14) for AP+ and ap+switch, 0 for none
  double T{kNaN};       ///< kinetic energy 1/2 qdot^T M qdot [J]
  double E_A{kNaN};     ///< artificial energy T + V_A [J] (sec. 2.1)
  double V_c_hat{kNaN};  ///< energy bound [J]: alpha d0 (AP+, eq. 11),
                         ///< alpha d0^2/2 (AP, one pair at contact),
                         ///< +inf (none)
  /// Predicted dE_A/dt = qdot^T (f - g + dV_A/dq^T) [W] (eq. 3 with
  /// f~ = f - g - f_A), assuming the plant's gravity equals g exactly.
  double E_A_dot{kNaN};
  double lambda_E{kNaN};    ///< eq. (19) [-]
  double lambda_D{kNaN};    ///< eq. (20) [-]
  double lambda_A{kNaN};    ///< eq. (21) [-]
  double omega_A{kNaN};     ///< eq. (16) [-] (1 if hold_omega_one)
  double d_star_dot{kNaN};  ///< e_1*^T (J_1* - J_2*) qdot (eq. 16) [m/s]
  double lambda_d{kNaN};    ///< eq. (23) [-]
  /// Approach acceleration (-grad d*)^T qddot_o of f~_o = f_o - g (eq. 26 with
  /// qddot_o of eq. 24) [m/s^2]; NaN unless stage 1 ran.
  double a_c{kNaN};
  double mu{kNaN};          ///< after eq. (26); 0 if stage 1 did not act
  double nu{kNaN};          ///< eq. (28); 1 if stage 2 did not act
  double f_o_L_norm{kNaN};  ///< |f_o^L| (eq. 18) [N or N m, mixed]
  Zone zone{Zone::kNotApplicable};
  bool acceleration_limited{false};  ///< stage 1 (eqs. 23-27) evaluated
  bool norm_limited{false};          ///< stage 2 (eq. 28) evaluated
  /// An input was NaN or infinite (q, qdot, f_o, M, g, a pair's distance,
  /// direction or Jacobians): f is the safe command and zone kFault.
  bool fault{false};
};

/// A safety law f = F(f_o, q, qdot). Implementations are sized for N degrees
/// of freedom at construction and then never allocate on the heap in
/// Compute() (for inputs of the right sizes). Not thread-safe: each thread
/// needs its own instance (Compute uses preallocated scratch).
class SafetyModule {
 public:
  virtual ~SafetyModule() = default;
  SafetyModule(const SafetyModule&) = delete;
  SafetyModule& operator=(const SafetyModule&) = delete;

  /// Computes the command *f (resized to N only if its size differs, which is
  /// the only allocation it may do) and, if diag != nullptr, fills *diag.
  /// *f must not alias any input vector. Fail-safe: if any input the law
  /// reads is NaN or infinite (d* = +infinity, no pair, excepted), AP, AP+
  /// and ap+switch never pass the nominal command through: they command
  /// SafeCommand() and flag diag->fault (zone kFault).
  /// Throws std::invalid_argument if an input has the wrong size, or if M is
  /// not positive definite when AP+ needs M^-1 (eq. 24).
  virtual void Compute(const SafetyInput& in, Eigen::VectorXd* f,
                       SafetyDiagnostics* diag) = 0;

  /// V_c_hat [J]: the energy the method keeps E_A below (see
  /// SafetyDiagnostics::V_c_hat).
  virtual double energy_bound() const = 0;

  /// Pairs with d_ij <= this [m] must be in SafetyInput::prox.within (only AP
  /// reads them; AP+ reads prox.closest alone). AP: d0; AP+ and "none": 0.
  virtual double ProximityCutoff() const = 0;

  /// ToString(method()).
  virtual const char* name() const = 0;
  virtual Method method() const = 0;

  /// Degrees of freedom N.
  int num_dofs() const { return num_dofs_; }

 protected:
  explicit SafetyModule(int num_dofs) : num_dofs_(num_dofs) {}

  /// Throws std::invalid_argument unless q, qdot, f_o, g have size N and M is
  /// N x N.
  void CheckInputSizes(const SafetyInput& in) const;
  /// Whether every input the law reads is finite: q, qdot, f_o, M, g, and the
  /// closest pair's distance (or +infinity without a pair), direction and
  /// Jacobians; with `all_within` also every pair of prox.within (AP).
  bool InputsFinite(const SafetyInput& in, bool all_within) const;
  /// The safe command on non-finite input: gravity compensation g (it holds
  /// the robot still), or zero where g itself is not finite; no nominal
  /// command, no potential force. Fills *diag (if not null) with zone kFault.
  void SafeCommand(const SafetyInput& in, Eigen::VectorXd* f, SafetyDiagnostics* diag) const;
  /// Throws std::invalid_argument unless the pair's Jacobians are 3 x N.
  void CheckPairSizes(const model::PairProximity& pair) const;
  /// d* (eq. 5) of the input, and into `grad` the distance gradient
  /// J_1*^T e_1* + J_2*^T e_2*; +infinity and zero when there is no pair.
  double ClosestDistance(const SafetyInput& in, Eigen::VectorXd* grad) const;

 private:
  int num_dofs_;
};

/// Creates the module for `method`, sized for num_dofs degrees of freedom.
/// Throws std::invalid_argument if num_dofs < 1 or params.Validate(method) is
/// not empty (all messages joined). Warnings are not checked here; call
/// params.Warnings(method) to report them.
std::unique_ptr<SafetyModule> MakeSafetyModule(Method method,
                                               const SafetyParams& params,
                                               int num_dofs);

}  // namespace apverify::analysis
