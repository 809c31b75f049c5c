#include "analysis/simulation/simulator.h"
#include "model/number_format.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "analysis/simulation/control_loop.h"
#include "analysis/simulation/plant.h"
#include "model/simbody_plant.h"

namespace apverify::analysis {
namespace {

model::SimbodyIntegrator SimbodyIntegratorOf(IntegratorType type) {
  switch (type) {
    case IntegratorType::kRkMerson: return model::SimbodyIntegrator::kRkMerson;
    case IntegratorType::kRk3: return model::SimbodyIntegrator::kRk3;
    case IntegratorType::kRk2: return model::SimbodyIntegrator::kRk2;
    case IntegratorType::kVerlet: return model::SimbodyIntegrator::kVerlet;
    case IntegratorType::kExplicitEuler: return model::SimbodyIntegrator::kExplicitEuler;
    case IntegratorType::kCpodes: return model::SimbodyIntegrator::kCpodes;
    default: break;
  }
  throw std::invalid_argument(std::string("integrator.type = ") + ToString(type) +
                              " is not a Simbody integrator");
}

std::unique_ptr<NominalController> ScenarioController(const Scenario& s, int num_dofs) {
  switch (s.controller.type) {
    case ControllerSpec::Type::kTaskPd: return MakeTaskPdController(s.controller.task_pd, num_dofs);
    case ControllerSpec::Type::kJointPd: return MakeJointPdController(s.controller.joint_pd);
    case ControllerSpec::Type::kTorqueSchedule:
      return MakeTorqueScheduleController(s.controller.torque_schedule);
  }
  throw std::invalid_argument("Simulate: unknown controller type");
}

void FillRow(const ControlLoop& loop, double t, TraceRow* row) {
  row->t = t;
  row->q = loop.data().q();
  row->qdot = loop.data().qdot();
  row->f_o = loop.f_o();
  row->f = loop.f();
  row->f_applied = loop.f_applied();
  row->diag = loop.diag();
  row->nominal_influence = loop.nominal_influence();
  row->tracking_error = NAN;
  row->range_excursion = loop.model().CalcRangeExcursion(row->q);
  if (loop.controller().TrackedPoint(loop.context(t), &row->p_tracked, &row->p_ref))
    row->tracking_error = (row->p_tracked - row->p_ref).norm();
}

// Folds one observed tick into the result's running figures.
void Observe(const ControlLoop& loop, double t, const Eigen::VectorXd& q, TraceRow* row,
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
  if (loop.tick_saturated() && r->saturated_ticks++ == 0) r->first_saturation_time = t;
  int dof = -1;
  const double excursion = loop.model().CalcRangeExcursion(q, &dof);
  if (excursion > 0) {
    if (r->stop_ticks++ == 0) r->first_stop_time = t;
    if (excursion > r->max_range_excursion) {
      r->max_range_excursion = excursion;
      r->range_excursion_dof = dof;
      r->time_of_max_range_excursion = t;
    }
    if (excursion > model::kJointRangeTolerance) r->left_joint_range = true;
  }
  ++r->ticks;
  if (want_row) FillRow(loop, t, row);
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
  if (!scenario.model) throw std::invalid_argument("Simulate: the scenario has no robot model");
  const bool fast = IsFastPlant(scenario.integrator.type);
  if (fast && scenario.control_rate == 0)
    throw std::invalid_argument(std::string("integrator.type = ") +
                                ToString(scenario.integrator.type) +
                                " needs a sampled controller (control_rate > 0); continuous "
                                "control runs on the Simbody plant");
  std::unique_ptr<NominalController> own;
  const NominalController* controller = options.controller;
  const int n_guess = static_cast<int>(scenario.q0.size());
  if (!controller) {
    own = ScenarioController(scenario, n_guess);
    controller = own.get();
  }
  ControlLoop loop(scenario, *controller);
  loop.ProbeNominal(options.probe_nominal);
  const Eigen::VectorXd& q0 = options.q0 ? *options.q0 : scenario.q0;
  const Eigen::VectorXd& qdot0 = options.qdot0 ? *options.qdot0 : scenario.qdot0;
  const model::RobotModel& model = loop.model();
  const int n = model.num_dofs();
  if (q0.size() != n || qdot0.size() != n)
    throw std::invalid_argument("Simulate: the start state has sizes " +
                                std::to_string(q0.size()) + " and " +
                                std::to_string(qdot0.size()) + "; the robot has " +
                                std::to_string(n) + " dofs");

  SimulationResult r;
  r.energy_bound = loop.energy_bound();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  const bool sampled = scenario.control_rate > 0;
  std::unique_ptr<model::SimbodyPlant> simbody;
  std::unique_ptr<FastPlant> plant;
  try {
    if (fast) {
      plant = std::make_unique<FastPlant>(
          model,
          scenario.integrator.type == IntegratorType::kEigenRk4 ? FastPlant::Method::kRk4
                                                                : FastPlant::Method::kRkMerson,
          scenario.integrator.accuracy, scenario.integrator.max_step);
      plant->Reset(0, q0, qdot0);
    } else {
      simbody = std::make_unique<model::SimbodyPlant>(
          model, SimbodyIntegratorOf(scenario.integrator.type), scenario.integrator.accuracy,
          scenario.integrator.max_step, sampled ? nullptr : &loop);
      // Without a zero-order hold to stop at, return after every internal
      // step so that a crawling integrator can be stopped by the wall clock.
      simbody->Reset(q0, qdot0, scenario.duration, !sampled && options.max_wall_s > 0);
    }
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    r.failure = std::string("integrator initialization failed: ") + e.what();
    return r;
  }
  const auto plant_time = [&] { return fast ? plant->time() : simbody->time(); };
  std::function<bool()> timed_out;
  if (options.max_wall_s > 0) timed_out = [&] { return elapsed() > options.max_wall_s; };
  const auto wall_failure = [&](double t) {
    return "wall-clock limit of " + std::to_string(options.max_wall_s) +
           " s reached at t = " + std::to_string(t) + " s (integrator crawling)";
  };

  // Ticks happen at the control rate; in continuous mode the state is
  // observed at 1 kHz (or the trace rate, if finer).
  const double tick_dt = sampled ? 1.0 / scenario.control_rate
                                 : std::min(1e-3, 1.0 / scenario.trace_rate);
  const double trace_dt = 1.0 / scenario.trace_rate;
  const long num_ticks = static_cast<long>(std::ceil(scenario.duration / tick_dt - 1e-9));
  if (options.record_trace)
    r.trace.reserve(static_cast<size_t>(scenario.duration / trace_dt) + 2);

  Eigen::VectorXd q(n), qdot(n);
  // Every integrator but eigen-rk4 (fixed steps) controls its local error;
  // under continuous control Simbody steps past the observations and
  // interpolates them, which its error control does not cover.
  const double accuracy =
      !sampled || scenario.integrator.type == IntegratorType::kEigenRk4
          ? NAN
          : scenario.integrator.accuracy;
  double next_trace = 0;
  TraceRow row;
  try {
    for (long k = 0;; ++k) {
      double t = 0;
      if (fast) {
        t = plant->time();
        q = plant->q();
        qdot = plant->qdot();
      } else {
        t = simbody->time();
        simbody->GetState(&q, &qdot);
      }
      loop.Tick(t, q, qdot);
      if (loop.diag().fault) {
        r.module_fault = true;
        // The module saw a non-finite input and commanded its safe command:
        // the run is no evidence from here on.
        r.failure = "safety module fault at t = " + std::to_string(t) +
                    " s: a non-finite input (state, model terms or distance)";
        Observe(loop, t, q, &row, true, &r);
        break;
      }
      const bool want_trace = options.record_trace && t >= next_trace - 1e-9;
      const bool want_row = want_trace || options.on_tick || k == num_ticks;
      Observe(loop, t, q, &row, want_row || k % 10 == 0, &r);
      row.integrator_steps = fast ? plant->num_steps_taken() : simbody->num_steps_taken();
      row.integrator_accuracy = accuracy;
      if (want_trace) {
        r.trace.push_back(row);
        next_trace += trace_dt;
      }
      if (options.on_tick) options.on_tick(row);
      if (k >= num_ticks) break;
      // The fast plant may crawl inside one long tick: look at the clock on
      // every tick there.
      if (options.max_wall_s > 0 && (fast || k % 64 == 0) && elapsed() > options.max_wall_s) {
        r.failure = wall_failure(t);
        break;
      }
      const double t_next = std::min(scenario.duration, (k + 1) * tick_dt);
      if (fast) {
        // The fast plant: steps end on the tick, the command is held over it;
        // its first stage reuses the tick's M, g and c (the same state).
        const FastPlant::StateTerms terms{&loop.data().q(), &loop.data().qdot(), &loop.M(),
                                          &loop.g(), &loop.c(), &loop.data()};
        if (!plant->AdvanceTo(t_next, loop.f_applied(), &terms)) {
          r.failure = "integrator failed: " + plant->failure();
          break;
        }
        continue;
      }
      const model::SimbodyPlant::Status status =
          simbody->AdvanceTo(t_next, loop.f_applied(), timed_out);
      if (status == model::SimbodyPlant::Status::kTimedOut) r.failure = wall_failure(simbody->time());
      if (status == model::SimbodyPlant::Status::kFailed) r.failure = simbody->failure();
      if (!r.failure.empty()) break;
    }
  } catch (const std::exception& e) {
    r.failure = std::string("integrator failed at t = ") + std::to_string(plant_time()) +
                " s: " + e.what();
  }
  r.completed = r.failure.empty();
  r.saturated = loop.ever_saturated();
  r.max_saturation_ratio = loop.max_saturation_ratio();
  r.sim_time_s = plant_time();
  if (fast) {
    r.integrator_steps = plant->num_steps_taken();
    r.integrator_attempts = plant->num_steps_attempted();
    r.dynamics_evaluations = plant->num_evaluations();
  } else {
    r.integrator_steps = simbody->num_steps_taken();
    r.integrator_attempts = simbody->num_steps_attempted();
    r.dynamics_evaluations = simbody->num_realizations();
  }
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
         "lambda_d,mu,nu,f_o_L_norm,tracking_error,p_x,p_y,p_z,p_ref_x,p_ref_y,p_ref_z,"
         "range_excursion\n";
  for (const TraceRow& r : trace) {
    using model::CsvNumber;  // a non-finite value is an empty field
    out << CsvNumber{r.t};
    for (const Eigen::VectorXd* v : {&r.q, &r.qdot, &r.f_o, &r.f, &r.f_applied})
      for (int i = 0; i < v->size(); ++i) out << "," << CsvNumber{(*v)[i]};
    const SafetyDiagnostics& d = r.diag;
    for (double x : {d.d_star, d.E_A, d.V_A, d.T, d.V_c_hat}) out << "," << CsvNumber{x};
    out << "," << ToString(d.zone);
    for (double x : {d.lambda_E, d.lambda_D, d.lambda_A, d.omega_A, d.d_star_dot, d.lambda_d,
                     d.mu, d.nu, d.f_o_L_norm, r.tracking_error, r.p_tracked.x(), r.p_tracked.y(),
                     r.p_tracked.z(), r.p_ref.x(), r.p_ref.y(), r.p_ref.z(), r.range_excursion})
      out << "," << CsvNumber{x};
    out << "\n";
  }
  return out.str();
}

}  // namespace apverify::analysis
