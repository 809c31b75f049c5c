#pragma once
#include <atomic>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/description.h"
#include "model/small_ldlt.h"

namespace apverify::model {

/// The moving part of a fixed-base robot, compiled once for the recursive
/// algorithms (model/chain_dynamics.cc): the fast plant's forward dynamics
/// qddot = M^-1 (tau - c - g). A body welded to a moving one is merged into
/// it (the mass properties combined), each body's frame is turned onto its
/// principal axes of inertia, and the fixed base's poses are folded into the
/// constants of the joints on it, so that a state-dependent pass runs over
/// the dofs' bodies only and turns no inertia matrix. Equal to solving with
/// the Jacobians' M, g and c (model/robot_dynamics.cc) to round-off;
/// tests/model/forward_dynamics_test.cc holds it by hand and to those.
/// Constant once built; the state-dependent work goes to a Workspace.
class ChainDynamics {
 public:
  /// One joint of the description, parents first (breadth first from the root).
  struct Joint {
    int body{-1};    ///< the child body (index into the bodies)
    int parent{-1};  ///< the parent body
    int dof{-1};     ///< -1: a fixed joint
    JointType type{JointType::kFixed};
    Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};  ///< joint frame in the parent's
    Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};          ///< in the joint frame
  };

  /// Four doubles in one register (AVX) or two (SSE2): a 3-vector in lanes
  /// 0-2 (lane 3 is 0 for finite inputs, and never read), or a column of a
  /// 3x3 matrix. GCC's and clang's vector extension: each operation lane by
  /// lane, as the scalar one. Aligned to 32 bytes explicitly: GCC's default
  /// alignment for the type follows the instruction set (16 without AVX),
  /// and the AVX2 build must agree with the rest on the layout.
  typedef double Lanes __attribute__((vector_size(32), aligned(32)));
  /// Scratch of one evaluation, per dof's body: pose, spatial velocity and
  /// acceleration at qddot = 0 (world coordinates about the world origin),
  /// motion subspace, inertia and force, the body's and then its subtree's.
  struct Node {
    Lanes R[3], J[3];  // columns
    Lanes p, w, v, aw, av, sw, sv, h, fn, fp;
    double m{0};
  };
  struct Workspace {
    std::vector<Node> nodes;
    Eigen::MatrixXd M;
    Eigen::VectorXd rhs;
    SmallLdlt ldlt;
    // SetReference's angles and their sines and cosines, per entry.
    bool has_reference{false};
    std::vector<double> ref_q, ref_sin, ref_cos;
  };

  ChainDynamics() = default;
  /// `base_body[b]`: b is welded to the world (the root, at the identity, and
  /// what fixed joints hold to it). `joints` parents first.
  ChainDynamics(const std::vector<Joint>& joints, const std::vector<BodyDescription>& bodies,
                const std::vector<bool>& base_body, const Eigen::Vector3d& gravity, int num_dofs);

  /// A workspace sized for this chain.
  Workspace MakeWorkspace() const;

  /// qddot = M^-1 (tau - c - g) at (q, qdot), allocation free (qddot sized
  /// num_dofs); NaN if M is not positive definite (a state that is not
  /// finite).
  void ForwardDynamics(const double* q, const double* qdot, const double* tau, Workspace* ws,
                       Eigen::VectorXd* qddot) const;

  /// Angles q_ref (num_dofs) near which ForwardDynamics on `ws` takes a
  /// revolute joint's sine and cosine by angle addition from those at q_ref
  /// (libm's sincos, here, once), with Taylor polynomials of the difference,
  /// when it is within kReferenceReach: for the stages of an integration step,
  /// whose angles lie within the step's motion of its start. Within 2 ulp of
  /// libm's; exactly libm's at q_ref itself. ClearReference ends it.
  static constexpr double kReferenceReach = 0.0625;  // [rad]
  void SetReference(const double* q_ref, Workspace* ws) const;
  /// The same with sin q_ref and cos q_ref given (num_dofs each; a
  /// prismatic dof's entries are not read).
  void SetReference(const double* q_ref, const double* sin_ref, const double* cos_ref,
                    Workspace* ws) const;
  static void ClearReference(Workspace* ws) { ws->has_reference = false; }
  /// sin and cos of q0 + d from s0 = sin q0 and c0 = cos q0, for |d| <=
  /// kReferenceReach: sin = s0 cos d + c0 sin d, cos = c0 cos d - s0 sin d,
  /// cos d and sin d by their Taylor polynomials.
  static void SinCosNear(double d, double s0, double c0, double* s, double* c);

  /// Whether ForwardDynamics may run its AVX2 build on a CPU that has AVX2
  /// (on by default): the same source and operations without fused
  /// multiply-adds, so the same results bit for bit either way
  /// (forward_dynamics_test). Process-wide.
  static void AllowAvx2(bool on);
  /// Whether ForwardDynamics runs the AVX2 build (allowed, and the CPU has it).
  static bool UsesAvx2();

 private:
  // One dof's body (with what is welded to it), in the frame of its
  // principal axes of inertia. Its joint's constants are in the parent
  // body's principal frame, or in the world if the parent is of the base:
  // R = R_P (A0 + sin q A1 + (1 - cos q) A2) (revolute; R_P A0 prismatic),
  // origin p = p_P + R_P t (+ q a for a prismatic joint), axis a = R_P axis.
  struct Entry {
    int parent{-1};  // index into entries_; -1: on the fixed base
    int dof{-1};
    bool revolute{true};
    Lanes A0[3]{}, A1[3]{}, A2[3]{};  // columns
    Lanes t{}, axis{};
    double m{0};
    Lanes com{}, lambda{};  // c, principal moments
    int anc_begin{0}, anc_end{0};  // this entry and its ancestors in anc_
  };
  void Pass(const double* q, const double* qdot, Workspace* ws) const;
  // ForwardDynamics's body, and its AVX2 build.
  void ForwardDynamicsBody(const double* q, const double* qdot, const double* tau, Workspace* ws,
                           Eigen::VectorXd* qddot) const;
  void ForwardDynamicsAvx2(const double* q, const double* qdot, const double* tau, Workspace* ws,
                           Eigen::VectorXd* qddot) const;
  static std::atomic<bool> allow_avx2_;
  std::vector<Entry> entries_;
  std::vector<int> anc_;
  Lanes a0_{0, 0, 0, 0};  // the base's acceleration, -gravity
  int num_dofs_{0};
};

}  // namespace apverify::model
