#include "analysis/simulator.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "model/simbody_access.h"

namespace apverify::analysis {
namespace {

std::unique_ptr<SimTK::Integrator> MakeIntegrator(const IntegratorSpec& spec,
                                                  const SimTK::MultibodySystem& system) {
  std::unique_ptr<SimTK::Integrator> integ;
  if (spec.type == "rk-merson") integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  else if (spec.type == "rk3") integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  else if (spec.type == "rk2") integ = std::make_unique<SimTK::RungeKutta2Integrator>(system);
  else if (spec.type == "verlet") integ = std::make_unique<SimTK::VerletIntegrator>(system);
  else if (spec.type == "explicit-euler")
    integ = std::make_unique<SimTK::ExplicitEulerIntegrator>(system);
  else if (spec.type == "cpodes") integ = std::make_unique<SimTK::CPodesIntegrator>(system);
  else
    throw std::invalid_argument("integrator.type = " + spec.type +
                                "; must be rk-merson, rk3, rk2, verlet, explicit-euler or cpodes");
  integ->setAccuracy(spec.accuracy);
  if (spec.max_step > 0) integ->setMaximumStepSize(spec.max_step);
  return integ;
}

// The controller and the safety module at one state: the control tick. Owns
// every buffer it needs, so that a tick allocates nothing.
class ClosedLoop : public model::ForceCallback {
 public:
  ClosedLoop(const Scenario& scenario, const NominalController& controller)
      : scenario_(scenario),
        model_(scenario.robot, scenario.control_rate == 0 ? this : nullptr),
        data_(model_.MakeData()),
        prox_(model_.MakeProximity()),
        module_(MakeSafetyModule(scenario.method, scenario.params, model_.num_dofs())),
        controller_(controller.Clone()),
        effort_(model_.effort_limits()) {
    const int n = model_.num_dofs();
    if (scenario.q0.size() != n || scenario.qdot0.size() != n)
      throw std::invalid_argument("Simulate: the initial state has " +
                                  std::to_string(scenario.q0.size()) + " entries; the robot has " +
                                  std::to_string(n) + " dofs");
    M_.resize(n, n);
    g_.resize(n);
    c_.resize(n);
    f_o_.resize(n);
    f_.resize(n);
    f_applied_.resize(n);
    cutoff_ = module_->ProximityCutoff();
    // For "none" the monitor uses AP+'s potential (eq. 14) to report E_A.
    energy_bound_ = scenario.method == Method::kNone ? scenario.params.ap_plus.VcHat()
                                                     : module_->energy_bound();
  }

  const model::RobotModel& model() const { return model_; }
  double energy_bound() const { return energy_bound_; }

  /// The control tick at (t, q, qdot): f_o, f, the saturated f, diagnostics.
  void Tick(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
    model_.SetState(q, qdot, data_.get());
    model_.CalcMassMatrix(*data_, &M_);
    model_.CalcGravityCompensation(*data_, &g_);
    model_.CalcBiasForces(*data_, &c_);
    model_.CalcProximity(data_.get(), cutoff_, geometry::Backend::kFast, &prox_);
    const ControlContext ctx{t, q, qdot, M_, g_, c_, model_, *data_};
    controller_->Compute(ctx, &f_o_);
    const SafetyInput in{q, qdot, f_o_, M_, g_, prox_};
    module_->Compute(in, &f_, &diag_);
    if (std::isnan(diag_.E_A)) {  // method none: monitor with eq. (14)
      const auto& p = scenario_.params.ap_plus;
      diag_.d_star = prox_.closest.distance;
      diag_.T = 0.5 * qdot.dot(M_ * qdot);
      diag_.V_A = std::max(0.0, p.alpha * (p.d0 - diag_.d_star));
      diag_.E_A = diag_.T + diag_.V_A;
      diag_.V_c_hat = energy_bound_;
    }
    tick_saturated_ = false;
    for (int i = 0; i < f_.size(); ++i) {
      const double ratio = std::abs(f_[i]) / effort_[i];
      max_saturation_ratio_ = std::max(max_saturation_ratio_, ratio);
      if (ratio > 1) {
        tick_saturated_ = true;
        f_applied_[i] = std::copysign(effort_[i], f_[i]);
      } else {
        f_applied_[i] = f_[i];
      }
    }
    ever_saturated_ = ever_saturated_ || tick_saturated_;
  }

  // Continuous mode: the tick inside the plant's dynamics.
  void CalcForce(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                 Eigen::VectorXd* tau) override {
    Tick(t, q, qdot);
    *tau = f_applied_;
  }

  void FillRow(double t, TraceRow* row) const {
    row->t = t;
    row->q = data_->q();
    row->qdot = data_->qdot();
    row->f_o = f_o_;
    row->f = f_;
    row->f_applied = f_applied_;
    row->diag = diag_;
    const ControlContext ctx{t, data_->q(), data_->qdot(), M_, g_, c_, model_, *data_};
    row->tracking_error = NAN;
    if (controller_->TrackedPoint(ctx, &row->p_tracked, &row->p_ref))
      row->tracking_error = (row->p_tracked - row->p_ref).norm();
  }

  const Eigen::VectorXd& f_applied() const { return f_applied_; }
  const SafetyDiagnostics& diag() const { return diag_; }
  bool tick_saturated() const { return tick_saturated_; }
  bool ever_saturated() const { return ever_saturated_; }
  double max_saturation_ratio() const { return max_saturation_ratio_; }

 private:
  const Scenario& scenario_;
  model::RobotModel model_;
  std::unique_ptr<model::ModelData> data_;
  model::Proximity prox_;
  std::unique_ptr<SafetyModule> module_;
  std::unique_ptr<NominalController> controller_;
  Eigen::VectorXd effort_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd g_, c_, f_o_, f_, f_applied_;
  SafetyDiagnostics diag_;
  double cutoff_{0}, energy_bound_{NAN};
  bool tick_saturated_{false}, ever_saturated_{false};
  double max_saturation_ratio_{0};
};

std::unique_ptr<NominalController> ScenarioController(const Scenario& s, int num_dofs) {
  switch (s.controller.type) {
    case ControllerSpec::Type::kTaskPd: return MakeTaskPdController(s.controller.task_pd, num_dofs);
    case ControllerSpec::Type::kJointPd: return MakeJointPdController(s.controller.joint_pd);
    case ControllerSpec::Type::kTorqueSchedule:
      return MakeTorqueScheduleController(s.controller.torque_schedule);
  }
  throw std::invalid_argument("Simulate: unknown controller type");
}

// Folds one observed tick into the result's running figures.
void Observe(const ClosedLoop& loop, double t, const Eigen::VectorXd& q, TraceRow* row,
             bool want_row, SimulationResult* r) {
  const SafetyDiagnostics& d = loop.diag();
  if (d.d_star < r->min_distance) {
    r->min_distance = d.d_star;
    r->time_of_min_distance = t;
    r->q_at_min_distance = q;
  }
  if (d.d_star <= 0) r->collided = true;
  r->max_energy = std::max(r->max_energy, d.E_A);
  if (d.E_A >= r->energy_bound) r->energy_bound_exceeded = true;
  if (loop.tick_saturated()) ++r->saturated_ticks;
  ++r->ticks;
  if (want_row) loop.FillRow(t, row);
  if (want_row && !std::isnan(row->tracking_error)) {
    r->max_tracking_error = std::isnan(r->max_tracking_error)
                                ? row->tracking_error
                                : std::max(r->max_tracking_error, row->tracking_error);
    r->final_tracking_error = row->tracking_error;
  }
}

}  // namespace

SimulationResult Simulate(const Scenario& scenario, const SimulationOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (!(scenario.duration > 0)) throw std::invalid_argument("Simulate: duration must be > 0");
  std::unique_ptr<NominalController> own;
  const NominalController* controller = options.controller;
  const int n_guess = static_cast<int>(scenario.q0.size());
  if (!controller) {
    own = ScenarioController(scenario, n_guess);
    controller = own.get();
  }
  ClosedLoop loop(scenario, *controller);
  const model::RobotModel& model = loop.model();
  const auto& s = model.impl();
  const int n = model.num_dofs();

  SimulationResult r;
  r.energy_bound = loop.energy_bound();
  SimTK::State state = s.default_state;
  for (int i = 0; i < n; ++i) {
    state.updQ()[s.q_index[i]] = scenario.q0[i];
    state.updU()[s.q_index[i]] = scenario.qdot0[i];
  }
  std::unique_ptr<SimTK::Integrator> integ;
  try {
    integ = MakeIntegrator(scenario.integrator, s.system);
    integ->setFinalTime(scenario.duration);
    integ->initialize(state);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    r.failure = std::string("integrator initialization failed: ") + e.what();
    return r;
  }

  const bool sampled = scenario.control_rate > 0;
  // Ticks happen at the control rate; in continuous mode the state is
  // observed at 1 kHz (or the trace rate, if finer).
  const double tick_dt = sampled ? 1.0 / scenario.control_rate
                                 : std::min(1e-3, 1.0 / scenario.trace_rate);
  const double trace_dt = 1.0 / scenario.trace_rate;
  const long num_ticks = static_cast<long>(std::ceil(scenario.duration / tick_dt - 1e-9));
  if (options.record_trace)
    r.trace.reserve(static_cast<size_t>(scenario.duration / trace_dt) + 2);

  Eigen::VectorXd q(n), qdot(n);
  SimTK::Vector f_simbody(s.matter.getNumMobilities(), 0.0);
  double next_trace = 0;
  TraceRow row;
  try {
    for (long k = 0;; ++k) {
      const SimTK::State& cur = integ->getState();
      const double t = cur.getTime();
      for (int i = 0; i < n; ++i) {
        q[i] = cur.getQ()[s.q_index[i]];
        qdot[i] = cur.getU()[s.q_index[i]];
      }
      loop.Tick(t, q, qdot);
      const bool want_trace = options.record_trace && t >= next_trace - 1e-9;
      const bool want_row = want_trace || options.on_tick || k == num_ticks;
      Observe(loop, t, q, &row, want_row || k % 10 == 0, &r);
      if (want_trace) {
        r.trace.push_back(row);
        next_trace += trace_dt;
      }
      if (options.on_tick) options.on_tick(row);
      if (k >= num_ticks) break;
      if (options.max_wall_s > 0 && k % 64 == 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() >
              options.max_wall_s) {
        r.failure = "wall-clock limit of " + std::to_string(options.max_wall_s) +
                    " s reached at t = " + std::to_string(t) + " s (integrator crawling)";
        break;
      }
      if (sampled) {
        for (int i = 0; i < n; ++i) f_simbody[s.q_index[i]] = loop.f_applied()[i];
        s.actuators->setAllMobilityForces(integ->updAdvancedState(), f_simbody);
        integ->reinitialize(SimTK::Stage::Dynamics, false);
      }
      const double t_next = std::min(scenario.duration, (k + 1) * tick_dt);
      while (integ->getTime() < t_next - 1e-12) {
        integ->stepTo(t_next, sampled ? t_next : SimTK::Infinity);
        if (integ->isSimulationOver() &&
            integ->getTerminationReason() != SimTK::Integrator::ReachedFinalTime) {
          r.failure = "integrator stopped: " + SimTK::Integrator::getTerminationReasonString(
                                                   integ->getTerminationReason());
          break;
        }
        if (integ->isSimulationOver()) break;
      }
      if (!r.failure.empty()) break;
    }
  } catch (const std::exception& e) {
    r.failure = std::string("integrator failed at t = ") + std::to_string(integ->getTime()) +
                " s: " + e.what();
  }
  r.completed = r.failure.empty();
  r.saturated = loop.ever_saturated();
  r.max_saturation_ratio = loop.max_saturation_ratio();
  r.sim_time_s = integ->getTime();
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

std::string TraceToCsv(const std::vector<std::string>& dof_names,
                       const std::vector<TraceRow>& trace) {
  std::ostringstream out;
  out.precision(10);
  out << "t";
  for (const char* v : {"q", "qdot", "f_o", "f", "f_applied"})
    for (const auto& name : dof_names) out << "," << v << "_" << name;
  out << ",d_star,E_A,V_A,T,V_c_hat,zone,lambda_E,lambda_D,lambda_A,omega_A,d_star_dot,"
         "lambda_d,mu,nu,f_o_L_norm,tracking_error,p_x,p_y,p_z,p_ref_x,p_ref_y,p_ref_z\n";
  for (const TraceRow& r : trace) {
    out << r.t;
    for (const Eigen::VectorXd* v : {&r.q, &r.qdot, &r.f_o, &r.f, &r.f_applied})
      for (int i = 0; i < v->size(); ++i) out << "," << (*v)[i];
    const SafetyDiagnostics& d = r.diag;
    for (double x : {d.d_star, d.E_A, d.V_A, d.T, d.V_c_hat}) out << "," << x;
    out << "," << ToString(d.zone);
    for (double x : {d.lambda_E, d.lambda_D, d.lambda_A, d.omega_A, d.d_star_dot, d.lambda_d,
                     d.mu, d.nu, d.f_o_L_norm, r.tracking_error, r.p_tracked.x(), r.p_tracked.y(),
                     r.p_tracked.z(), r.p_ref.x(), r.p_ref.y(), r.p_ref.z()})
      out << "," << x;
    out << "\n";
  }
  return out.str();
}

}  // namespace apverify::analysis
