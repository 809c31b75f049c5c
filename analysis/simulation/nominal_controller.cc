#include "analysis/simulation/nominal_controller.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

namespace apverify::analysis {
namespace {

void CheckSize(const Eigen::VectorXd& v, int n, const char* what) {
  if (v.size() != n)
    throw std::invalid_argument(std::string(what) + " has size " + std::to_string(v.size()) +
                                ", expected " + std::to_string(n));
}

void CheckContext(const ControlContext& ctx, int n, const char* who) {
  if (ctx.q.size() != n || ctx.qdot.size() != n || ctx.g.size() != n || ctx.c.size() != n ||
      ctx.M.rows() != n || ctx.M.cols() != n)
    throw std::invalid_argument(std::string(who) + ": the context's sizes are not N = " +
                                std::to_string(n));
}

// (a) Task-space PD with inverse-dynamics feedforward.
class TaskPdController final : public NominalController {
 public:
  TaskPdController(const TaskPdParams& params, int num_dofs)
      : params_(Checked(params, num_dofs)),
        n_(num_dofs),
        posture_(params.posture.size() == 0 ? Eigen::VectorXd::Zero(num_dofs) : params.posture),
        latched_(params.posture.size() != 0),
        J_(3, num_dofs),
        x_(num_dofs),
        qddot_(num_dofs),
        p_ref_(3),
        v_ref_(3),
        a_ref_(3) {}

  void Compute(const ControlContext& ctx, Eigen::VectorXd* f_o) override {
    CheckContext(ctx, n_, "TaskPd");
    if (params_.body >= ctx.model.num_bodies())
      throw std::invalid_argument("TaskPd: body " + std::to_string(params_.body) +
                                  " is not a body of the model");
    if (!latched_) {
      posture_ = ctx.q;
      latched_ = true;
    }
    const Eigen::Vector3d p = ctx.model.CalcPointPosition(ctx.data, params_.body, params_.p_B);
    ctx.model.CalcPointJacobian(ctx.data, params_.body, p, &J_);
    params_.reference.Evaluate(ctx.t, &p_ref_, &v_ref_, &a_ref_);
    const Eigen::Vector3d v = J_ * ctx.qdot;

    // Task acceleration a = p_ref'' + Kp (p_ref - p) + Kd (p_ref' - J qdot).
    // The J-dot qdot term of p'' = J qddot + J-dot qdot is omitted: at the
    // excavator's speeds it is small, and the PD feedback absorbs it.
    Eigen::Vector3d a;
    for (int i = 0; i < 3; ++i)
      a[i] = a_ref_[i] + params_.kp[i] * (p_ref_[i] - p[i]) + params_.kd[i] * (v_ref_[i] - v[i]);

    // Null-space PD x = null_kp (posture - q) - null_kd qdot.
    x_ = params_.null_kp * (posture_ - ctx.q) - params_.null_kd * ctx.qdot;

    // With the damped least-squares inverse J^+ = J^T (J J^T + lambda^2 I)^-1
    // and N = I - J^+ J:
    //   qddot_des = J^+ a + N x = x + J^T (J J^T + lambda^2 I)^-1 (a - J x),
    // which needs no N x N matrix.
    Eigen::Matrix3d A;
    A.noalias() = J_ * J_.transpose();
    A.diagonal().array() += params_.dls_damping * params_.dls_damping;
    Eigen::Vector3d r = a;
    r.noalias() -= J_ * x_;
    const Eigen::Vector3d y = A.ldlt().solve(r);
    qddot_ = x_;
    qddot_.noalias() += J_.transpose() * y;

    // f_o = M qddot_des + c + g.
    f_o->resize(n_);
    f_o->noalias() = ctx.M * qddot_;
    *f_o += ctx.c;
    *f_o += ctx.g;
  }

  bool TrackedPoint(const ControlContext& ctx, Eigen::Vector3d* p_W,
                    Eigen::Vector3d* p_ref) const override {
    if (p_W != nullptr) *p_W = ctx.model.CalcPointPosition(ctx.data, params_.body, params_.p_B);
    if (p_ref != nullptr) {
      params_.reference.Evaluate(ctx.t, &p_ref_);
      *p_ref = p_ref_;
    }
    return true;
  }

  std::unique_ptr<NominalController> Clone() const override {
    // A clone starts afresh: an empty posture is latched at its own first Compute.
    return std::make_unique<TaskPdController>(params_, n_);
  }

 private:
  static const TaskPdParams& Checked(const TaskPdParams& params, int num_dofs) {
    if (num_dofs <= 0) throw std::invalid_argument("TaskPd: num_dofs must be > 0");
    if (params.body < 0) throw std::invalid_argument("TaskPd: body must be >= 0");
    if (params.reference.empty()) throw std::invalid_argument("TaskPd: the reference is empty");
    if (params.reference.dim() != 3)
      throw std::invalid_argument("TaskPd: the reference has dimension " +
                                  std::to_string(params.reference.dim()) + ", expected 3");
    if (params.posture.size() != 0) CheckSize(params.posture, num_dofs, "TaskPd: posture");
    if (!params.p_B.allFinite() || !params.kp.allFinite() || !params.kd.allFinite() ||
        !params.posture.allFinite() || !std::isfinite(params.null_kp) ||
        !std::isfinite(params.null_kd) || !std::isfinite(params.dls_damping))
      throw std::invalid_argument("TaskPd: the parameters must be finite");
    return params;
  }

  const TaskPdParams params_;
  const int n_;
  Eigen::VectorXd posture_;  // the null-space target (latched if params_.posture is empty)
  bool latched_;
  // Scratch, sized at construction.
  Eigen::Matrix3Xd J_;
  Eigen::VectorXd x_, qddot_;
  mutable Eigen::VectorXd p_ref_;  // also TrackedPoint's (one controller per simulation)
  Eigen::VectorXd v_ref_, a_ref_;
};

// (b) Joint-space PD with gravity compensation.
class JointPdController final : public NominalController {
 public:
  explicit JointPdController(const JointPdParams& params)
      : params_(Checked(params)),
        n_(params.reference.dim()),
        q_ref_(params.reference.dim()),
        qdot_ref_(params.reference.dim()) {}

  void Compute(const ControlContext& ctx, Eigen::VectorXd* f_o) override {
    CheckContext(ctx, n_, "JointPd");
    params_.reference.Evaluate(ctx.t, &q_ref_, &qdot_ref_);
    f_o->resize(n_);
    *f_o = params_.kp.cwiseProduct(q_ref_ - ctx.q) + params_.kd.cwiseProduct(qdot_ref_ - ctx.qdot);
    if (params_.gravity_compensation) *f_o += ctx.g;
  }

  std::unique_ptr<NominalController> Clone() const override {
    return std::make_unique<JointPdController>(params_);
  }

 private:
  static const JointPdParams& Checked(const JointPdParams& params) {
    if (params.reference.empty()) throw std::invalid_argument("JointPd: the reference is empty");
    const int n = params.reference.dim();
    if (n <= 0) throw std::invalid_argument("JointPd: the reference has dimension 0");
    CheckSize(params.kp, n, "JointPd: kp");
    CheckSize(params.kd, n, "JointPd: kd");
    if (!params.kp.allFinite() || !params.kd.allFinite())
      throw std::invalid_argument("JointPd: the gains must be finite");
    return params;
  }

  const JointPdParams params_;
  const int n_;
  Eigen::VectorXd q_ref_, qdot_ref_;
};

// (c) Open-loop schedule f_o(t).
class TorqueScheduleController final : public NominalController {
 public:
  explicit TorqueScheduleController(Trajectory schedule) : schedule_(std::move(schedule)) {
    if (schedule_.empty()) throw std::invalid_argument("TorqueSchedule: the schedule is empty");
  }

  void Compute(const ControlContext& ctx, Eigen::VectorXd* f_o) override {
    CheckContext(ctx, schedule_.dim(), "TorqueSchedule");
    schedule_.Evaluate(ctx.t, f_o);
  }

  std::unique_ptr<NominalController> Clone() const override {
    return std::make_unique<TorqueScheduleController>(schedule_);
  }

 private:
  const Trajectory schedule_;
};

}  // namespace

std::unique_ptr<NominalController> MakeTaskPdController(const TaskPdParams& params,
                                                        int num_dofs) {
  return std::make_unique<TaskPdController>(params, num_dofs);
}

std::unique_ptr<NominalController> MakeJointPdController(const JointPdParams& params) {
  return std::make_unique<JointPdController>(params);
}

std::unique_ptr<NominalController> MakeTorqueScheduleController(Trajectory schedule) {
  return std::make_unique<TorqueScheduleController>(std::move(schedule));
}

}  // namespace apverify::analysis
