#include "analysis/falsification/input_mapping.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/safety/safety_laws.h"

namespace apverify::analysis {

InputMapping::InputMapping(const Scenario& scenario, const model::RobotModel& model,
                           const SearchSpace& space)
    : K_(space.control_points),
      N_(model.num_dofs()),
      P_(model.num_dofs()),
      interpolation_(space.interpolation),
      search_reference_(space.search_reference),
      search_start_(space.search_start) {
  if (!(scenario.duration > 0))
    throw std::invalid_argument("Scenario.duration = " + std::to_string(scenario.duration) +
                                " violates duration > 0");
  if (search_reference_) {
    if (!(space.reference_radius > 0 && std::isfinite(space.reference_radius)))
      throw std::invalid_argument("SearchSpace.reference_radius = " +
                                  std::to_string(space.reference_radius) +
                                  " violates reference_radius > 0");
    controller_ = scenario.controller;
    const Trajectory* ref = nullptr;
    if (controller_.type == ControllerSpec::Type::kTaskPd) ref = &controller_.task_pd.reference;
    if (controller_.type == ControllerSpec::Type::kJointPd) ref = &controller_.joint_pd.reference;
    if (!ref || ref->empty())
      throw std::invalid_argument(
          std::string("SearchSpace.search_reference needs a task_pd or joint_pd controller "
                      "with a reference; the scenario's controller is ") +
          ToString(controller_.type));
    K_ = static_cast<int>(ref->times().size());
    P_ = ref->dim();
    times_ = ref->times();
    interpolation_ = ref->interpolation();
    if (controller_.type == ControllerSpec::Type::kJointPd) {
      lower_ = model.lower_limits();
      upper_ = model.upper_limits();
    } else {  // the box spanned by the waypoints, widened by the radius
      lower_ = upper_ = ref->values().front();
      for (const auto& v : ref->values()) {
        lower_ = lower_.cwiseMin(v);
        upper_ = upper_.cwiseMax(v);
      }
      lower_.array() -= space.reference_radius;
      upper_.array() += space.reference_radius;
    }
  } else {
    if (K_ < 1)
      throw std::invalid_argument("SearchSpace.control_points = " + std::to_string(K_) +
                                  " violates control_points >= 1");
    if (!(space.effort_fraction > 0 && space.effort_fraction <= 1))
      throw std::invalid_argument("SearchSpace.effort_fraction = " +
                                  std::to_string(space.effort_fraction) +
                                  " violates 0 < effort_fraction <= 1");
    const Eigen::VectorXd effort = model.effort_limits();
    Eigen::VectorXd center = Eigen::VectorXd::Zero(N_);
    if (space.center_on_gravity && scenario.q0.size() == N_) {
      auto data = model.MakeData();
      model.SetState(scenario.q0, Eigen::VectorXd::Zero(N_), data.get());
      model.CalcGravityCompensation(*data, &center);
    }
    lower_.resize(N_);
    upper_.resize(N_);
    for (int i = 0; i < N_; ++i) {
      const double c = std::clamp(center[i], -effort[i], effort[i]);
      const double half = space.effort_fraction * effort[i];
      lower_[i] = std::max(-effort[i], c - half);
      upper_[i] = std::min(effort[i], c + half);
    }
    times_.resize(K_);
    for (int k = 0; k < K_; ++k)
      times_[k] = K_ == 1 ? 0.0 : scenario.duration * k / (K_ - 1);
  }
  q0_ = scenario.q0;
  qdot0_ = scenario.qdot0;
  if (search_start_) {
    // The safe start set is AP+'s: E_A <= E_A,max. AP's V_A (eq. 6) sums
    // another potential over the pairs and has no ceiling, so a start of this
    // set could break AP's bound at t = 0, a violation of nothing.
    if (scenario.method != Method::kApPlus && scenario.method != Method::kApPlusSwitch)
      throw std::invalid_argument(
          std::string("SearchSpace.search_start needs method ap+ or ap+switch (the safe start "
                      "set is E_A <= E_A,max); the scenario's method is ") +
          ToString(scenario.method));
    if (!(space.start_speed > 0 && space.start_speed <= 1))
      throw std::invalid_argument("SearchSpace.start_speed = " +
                                  std::to_string(space.start_speed) +
                                  " violates 0 < start_speed <= 1");
    q_lower_ = model.lower_limits();
    q_upper_ = model.upper_limits();
    start_speed_ = space.start_speed;
    const ApPlusParams& p = scenario.params.ap_plus;
    d0_ = p.d0;
    d_end_ = p.d_end;
    alpha_ = p.alpha;
    E_A_max_ = p.E_A_max;
  }
}

void InputMapping::CheckSize(const Eigen::VectorXd& x) const {
  if (x.size() != dim())
    throw std::invalid_argument("InputMapping: decision vector of size " +
                                std::to_string(x.size()) + ", expected " + std::to_string(dim()) +
                                " (control points * coordinates + start dims)");
}

std::vector<Eigen::VectorXd> InputMapping::ControlPoints(const Eigen::VectorXd& x) const {
  CheckSize(x);
  std::vector<Eigen::VectorXd> points(K_, Eigen::VectorXd(P_));
  for (int k = 0; k < K_; ++k)
    for (int i = 0; i < P_; ++i) {
      const double u = std::clamp(x[k * P_ + i], 0.0, 1.0);
      points[k][i] = lower_[i] + u * (upper_[i] - lower_[i]);
    }
  return points;
}

Trajectory InputMapping::Schedule(const Eigen::VectorXd& x) const {
  std::vector<Eigen::VectorXd> points = ControlPoints(x);
  std::vector<double> times = times_;
  if (K_ == 1 && !search_reference_) {  // a schedule needs increasing times: hold the value
    times.push_back(times_[0] + 1.0);
    points.push_back(points[0]);
  }
  return Trajectory(std::move(times), std::move(points), interpolation_);
}

std::unique_ptr<NominalController> InputMapping::MakeController(const Eigen::VectorXd& x) const {
  if (!search_reference_) return MakeTorqueScheduleController(Schedule(x));
  if (controller_.type == ControllerSpec::Type::kJointPd) {
    JointPdParams p = controller_.joint_pd;
    p.reference = Schedule(x);
    return MakeJointPdController(p);
  }
  TaskPdParams p = controller_.task_pd;
  p.reference = Schedule(x);
  return MakeTaskPdController(p, N_);
}

bool InputMapping::WithinBounds(const std::vector<Eigen::VectorXd>& points, double tol) const {
  if (static_cast<int>(points.size()) != K_) return false;
  for (const auto& p : points) {
    if (p.size() != P_) return false;
    for (int i = 0; i < P_; ++i) {
      const double slack = tol * (upper_[i] - lower_[i]);
      if (!(p[i] >= lower_[i] - slack && p[i] <= upper_[i] + slack)) return false;
    }
  }
  return true;
}

double InputMapping::StartState(const Eigen::VectorXd& x, const model::RobotModel& model,
                                model::ModelData* data, Eigen::VectorXd* q0,
                                Eigen::VectorXd* qdot0, std::string* why) const {
  if (!search_start_) {
    *q0 = q0_;
    *qdot0 = qdot0_;
    return 0;
  }
  CheckSize(x);
  const int o = input_dim();
  auto unit = [&](int j) { return std::clamp(x[o + j], 0.0, 1.0); };
  Eigen::VectorXd q(N_), u(N_);
  for (int i = 0; i < N_; ++i) {
    q[i] = q_lower_[i] + unit(i) * (q_upper_[i] - q_lower_[i]);
    u[i] = 2 * unit(N_ + i) - 1;
  }
  model.SetState(q, Eigen::VectorXd::Zero(N_), data);
  model::Proximity prox = model.MakeProximity();
  model.CalcProximity(data, 0.0, geometry::Backend::kFast, &prox);
  const double d = prox.closest.distance;
  const double V_A = ApPlusPotential(d, d0_, alpha_);  // eq. (14)
  double outside = 0;
  std::string rules;
  if (!(d > d_end_)) {
    outside += std::max(1e-9, (d_end_ - d) / d0_);
    rules += "d* = " + std::to_string(d) + " m <= d_end = " + std::to_string(d_end_) + " m";
  }
  if (!(V_A < E_A_max_)) {
    outside += std::max(1e-9, (V_A - E_A_max_) / E_A_max_);
    rules += std::string(rules.empty() ? "" : "; ") + "V_A = " + std::to_string(V_A) +
             " J >= E_A_max = " + std::to_string(E_A_max_) + " J";
  }
  *q0 = q;
  if (outside > 0) {
    *qdot0 = Eigen::VectorXd::Zero(N_);
    if (why) *why = rules;
    return outside;
  }
  // E_A = T + V_A <= E_A,max (sec. 2.1 with eq. 14): T = s * start_speed *
  // (E_A,max - V_A), shaved by 1e-12 so that round-off cannot cross it.
  Eigen::MatrixXd M;
  model.CalcMassMatrix(*data, &M);
  const double T = unit(2 * N_) * start_speed_ * (E_A_max_ - V_A) * (1 - 1e-12);
  const double uMu = u.dot(M * u);
  *qdot0 = uMu > 0 ? Eigen::VectorXd(u * std::sqrt(2 * T / uMu)) : Eigen::VectorXd::Zero(N_);
  return 0;
}

}  // namespace apverify::analysis
