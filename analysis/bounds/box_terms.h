#pragma once
/// @file
/// The configuration-dependent quantities whose suprema over the joint box
/// the sampled-data bounds and the proven acceleration bound take
/// (docs/sampled_data.md, S2 and S7; docs/distance_bound.md, the proven
/// acceleration bound), evaluated two ways: at one configuration in double
/// precision (a sample: a value the supremum is at least), and over a box of
/// configurations in interval arithmetic (a verified upper bound of the
/// quantity at every configuration of the box).
///
/// At kinetic energy T <= E (the ellipsoid 1/2 qdot^T M qdot <= E), with
/// M = L L^T:
///  - v_q = sqrt(2 E / lambda_min(M))                      (|qdot|_2)
///  - P = sqrt(2 E) W, W = max over the actuator box's vertices f of
///    |L^-1 (f - g)|                                       (the free power)
///  - C_u = sqrt(sum_r |Q_r|_2^2), Q_r = sum_i (L^-1)_ri L^-1 Gamma_i L^-T
///    (|L^-1 c| <= 2 E C_u), D_u = |L^-1 D L^-T|_2          (the damping)
///  - F = W + 2 E C_u + sqrt(2 E) D_u (|L^-1 (f - g - c - D qdot)| <= F)
///  - a_q = F / sqrt(lambda_min(M))                        (|qddot|_2)
///  - L_g = |dg/dq|_F                                      (g's Lipschitz constant)
///  - per collision body, max over its hull vertices p of the speed
///    sqrt(2 E lambda_max(J_p M^-1 J_p^T)), the acceleration
///    sqrt(lambda_max(J_p M^-1 J_p^T)) F and the Jacobian's Lipschitz
///    constant sqrt(sum_i |dJ_p/dq_i|_F^2).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/bounds/affine.h"
#include "model/frame_dynamics.h"
#include "model/interval.h"
#include "model/robot_model.h"

namespace apverify::analysis::bounds {

/// The sines and cosines of the revolute dofs over a box [lo, hi] and at its
/// centre, enclosed by MPFR: the first step of JointFormsOverBox, taken
/// outside its RoundingGuard.
struct BoxAngles {
  std::vector<double> centre;
  std::vector<model::Interval> sin_box, cos_box, sin_centre, cos_centre;
};
BoxAngles EncloseBoxAngles(const model::RobotModel& model, const double* lo, const double* hi);

/// The joints over the box as forms (Affine or Taylor2) in the box's
/// coordinates q_k = c_k + rho_k eps_k (c the centre, rho the half width): a
/// revolute dof's sine and cosine by Taylor's polynomial at c to the form's
/// order with Lagrange's remainder over the box, a prismatic dof's position
/// exactly. Inside a RoundingGuard.
template <class F>
model::FrameDynamics::Joints<F> JointFormsOverBox(const model::RobotModel& model, const double* lo,
                                                  const double* hi, const BoxAngles& angles);

class BoxTerms {
 public:
  /// The objectives' order: the four of the whole robot, then three per
  /// collision body (speed, acceleration, Lipschitz constant).
  enum Fixed { kVq = 0, kPower, kAq, kGravityLipschitz, kNumFixed };
  enum PerBody { kSpeed = 0, kAccel, kJacobianLipschitz, kNumPerBody };

  /// What the box evaluation takes from the sample at the box's centre (each
  /// the quantity's value there: where a bisection starts).
  struct Estimates {
    double lambda_min{0}, d_norm{0};
    std::vector<double> q_norm;       // |Q_r|_2 per r
    std::vector<double> point_lambda; // lambda_max(J M^-1 J^T) per point, in points() order
  };

  /// `energy` [J] > 0: the E of the ellipsoid (V_c_hat).
  BoxTerms(const model::RobotModel& model, double energy);
  ~BoxTerms();

  int num_objectives() const { return num_objectives_; }
  int num_dofs() const { return n_; }
  double energy() const { return energy_; }
  /// "v_q", "P", "a_q", "L_g", "speed(boom)", "accel(boom)", "L_J(boom)", ...
  std::string ObjectiveName(int j) const;
  /// The collision bodies (description indices), in the objectives' order.
  const std::vector<int>& collision_bodies() const { return collision_bodies_; }
  int BodyObjective(int body_slot, PerBody which) const {
    return kNumFixed + kNumPerBody * body_slot + which;
  }

  /// Every objective's value at q (double precision), and the estimates a
  /// box around q starts its bisections from. False if M is not positive
  /// definite there (values unspecified).
  /// `with_points` false: the collision bodies' objectives are left at 0
  /// (their hull vertices not visited: a cheap sample of the rest).
  bool EvaluatePoint(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<double>* values,
                     Estimates* estimates, bool with_points = true) const;

  /// Upper bounds over the box [lo, hi] (num_dofs each; revolute ranges of
  /// at most a turn are enclosed through sin and cos, wider ones as the whole
  /// circle) of the objectives with active[j] != 0, written into upper[j]
  /// (the others left as they are). +inf where the box's mass matrix is not
  /// shown positive definite.
  void EvaluateBox(const double* lo, const double* hi, const std::vector<char>& active,
                   const Estimates& estimates, std::vector<double>* upper) const;

 private:
  struct Point {
    int slot;   // collision body slot
    int frame;  // index into FrameDynamics::bodies()
    Eigen::Vector3d p;
  };
  template <class F>
  void EvaluateBoxWith(const double* lo, const double* hi, const std::vector<char>& active,
                       const Estimates& estimates, std::vector<double>* upper) const;
  // The collision bodies' objectives over the box (box_terms_bodies.cc), from
  // its frames, K^-1 (M = K K^T) and F >= |K^-1 (f - g - c - D qdot)|.
  template <class F>
  void BodyBoundsWith(const model::FrameDynamics::Frames<F>& frames, const std::vector<F>& K_inv,
                      const FastInterval& F_bound, const std::vector<char>& active,
                      const Estimates& estimates, std::vector<double>* upper) const;
  const model::RobotModel& model_;
  model::FrameDynamics frames_;
  double energy_;
  int n_;
  int num_objectives_;
  std::vector<int> collision_bodies_;  // description indices
  std::vector<Point> points_;
  std::vector<int> slot_frame_;                // per collision body: its FrameDynamics body
  std::vector<std::vector<int>> slot_points_;  // per collision body: its points (into points_)
  std::vector<int> order_, pos_;  // the elimination order and each dof's place in it
  Eigen::VectorXd effort_, damping_;  // in the elimination order
};

}  // namespace apverify::analysis::bounds
