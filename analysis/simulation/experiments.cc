#include "analysis/simulation/experiments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "model/robot_model.h"

namespace apverify::analysis {
namespace {

std::vector<ExperimentSpec> MakeSpecs() {
  std::vector<ExperimentSpec> specs(3);
  ExperimentSpec& e1 = specs[0];
  e1.number = 1;
  e1.key = "exp1";
  e1.title = "driving with full force into a collision";
  e1.scenario_file = "exp1_full_force.yaml";
  e1.plotted_dof = "boom";
  e1.plotted_label = "boom joint torque tau_B";
  e1.paper_quantity = "boom cylinder force F_B";
  e1.lower_plot = ExperimentPlot::kDistance;
  e1.figure = "fig3";

  ExperimentSpec& e2 = specs[1];
  e2.number = 2;
  e2.key = "exp2";
  e2.title = "steering through a narrow passage";
  e2.scenario_file = "exp2_narrow_passage.yaml";
  e2.plotted_dof = "cabin_turn";
  e2.plotted_label = "turn joint torque tau_T";
  e2.paper_quantity = "turn joint torque tau_T";
  e2.lower_plot = ExperimentPlot::kExtension;
  e2.figure = "fig4";
  // Between the front legs of the built-in M545 (model/data/m545.yaml): from
  // the chassis' front face (x = 1.0 m) to the rear edge of the front wheels
  // (hub x 2.385 m - radius 0.53 m = 1.855 m), where the legs flank the
  // shovel; inside the leg mounts (|y| <= 0.85 m), from the ground
  // (z = -0.95 m) up to the mounts' height (z = 0.13 m).
  e2.has_passage = true;
  e2.passage.lower = Eigen::Vector3d(1.0, -0.85, -0.95);
  e2.passage.upper = Eigen::Vector3d(1.855, 0.85, 0.13);
  e2.passage_tolerance = 0.05;

  ExperimentSpec& e3 = specs[2];
  e3.number = 3;
  e3.key = "exp3";
  e3.title = "\"scratching\" collision";
  e3.scenario_file = "exp3_scratching.yaml";
  e3.plotted_dof = "dipper";
  e3.plotted_label = "dipper joint torque tau_D";
  e3.paper_quantity = "dipper cylinder force F_D";
  e3.lower_plot = ExperimentPlot::kExtension;
  e3.figure = "fig5";
  return specs;
}

int FindDof(const model::RobotModel& model, const std::string& name) {
  for (int i = 0; i < model.num_dofs(); ++i)
    if (model.dofs()[i].name == name) return i;
  return -1;
}

ExperimentRun RunOne(const ExperimentSpec& spec, const Scenario& base, Method method,
                     int dof, const ExperimentOptions& options) {
  ExperimentRun run;
  run.method = method;
  run.scenario = base;
  run.scenario.method = method;
  run.scenario.params = options.params;  // Table 1 unless the caller sets them
  run.scenario.warnings = run.scenario.params.Warnings(method);
  if (options.duration > 0) run.scenario.duration = options.duration;

  SimulationOptions sim;
  sim.max_wall_s = options.max_wall_s;
  if (options.on_tick) sim.on_tick = [&](const TraceRow& row) { options.on_tick(method, row); };
  run.result = Simulate(run.scenario, sim);

  // The slewing axis and the boom plane's offset, from the model at q0.
  const model::RobotModel& model = *run.scenario.model;
  auto data = model.MakeData();
  const int cabin = model.dofs()[0].body;  // dof 0 is the cabin turn (checked)
  const int n = model.num_dofs();
  model.SetState(run.scenario.q0, Eigen::VectorXd::Zero(n), data.get());
  const Eigen::Isometry3d& X_WC = model.body_pose(*data, cabin);
  const Eigen::Vector2d axis_xy = X_WC.translation().head<2>();
  const TaskPdParams& tp = run.scenario.controller.task_pd;
  const Eigen::Vector3d p0 = model.CalcPointPosition(*data, tp.body, tp.p_B);
  const double offset = std::abs((X_WC.inverse() * p0).y());

  Eigen::VectorXd g(n);
  for (const TraceRow& row : run.result.trace) {
    run.x_s.push_back(ShovelExtension(row.p_tracked, axis_xy, offset));
    run.x_s_ref.push_back(ShovelExtension(row.p_ref, axis_xy, offset));
    model.SetState(row.q, Eigen::VectorXd::Zero(n), data.get());
    model.CalcGravityCompensation(*data, &g);
    run.g_plotted.push_back(g[dof]);
  }
  run.metrics = ComputeMetrics(spec, dof, run.result, run.x_s, run.x_s_ref, run.g_plotted);
  return run;
}

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

}  // namespace

const std::vector<ExperimentSpec>& ExperimentSpecs() {
  static const std::vector<ExperimentSpec> specs = MakeSpecs();
  return specs;
}

const ExperimentSpec& FindExperiment(int number) {
  for (const ExperimentSpec& s : ExperimentSpecs())
    if (s.number == number) return s;
  throw std::invalid_argument("experiment = " + std::to_string(number) +
                              " violates experiment in {1, 2, 3}");
}

double ShovelExtension(const Eigen::Vector3d& p_W, const Eigen::Vector2d& axis_xy,
                       double plane_offset) {
  const double r2 = (p_W.head<2>() - axis_xy).squaredNorm();
  return std::sqrt(std::max(0.0, r2 - plane_offset * plane_offset));
}

ExperimentMetrics ComputeMetrics(const ExperimentSpec& spec, int dof,
                                 const SimulationResult& r, const std::vector<double>& x_s,
                                 const std::vector<double>& x_s_ref,
                                 const std::vector<double>& g_plotted) {
  ExperimentMetrics m;
  m.min_distance = r.min_distance;
  m.max_energy = r.max_energy;
  m.collided = r.collided;
  m.max_tracking_error = r.max_tracking_error;
  m.final_tracking_error = r.final_tracking_error;
  m.saturated = r.saturated;
  m.completed = r.completed;
  m.resumed_tracking = std::isfinite(r.final_tracking_error) &&
                       r.final_tracking_error < spec.resume_tolerance;
  if (!r.trace.empty()) m.final_distance = r.trace.back().diag.d_star;
  double peak = 0, min_x = INFINITY;
  for (size_t k = 0; k < r.trace.size(); ++k) {
    const TraceRow& row = r.trace[k];
    if (std::isnan(m.first_contact_time) && row.diag.d_star <= 0) m.first_contact_time = row.t;
    if (k < x_s.size() && k < x_s_ref.size()) {
      peak = std::max(peak, std::abs(x_s[k] - x_s_ref[k]));
      min_x = std::min(min_x, x_s[k]);
    }
    if (std::isnan(m.pull_back_time) && k < g_plotted.size() && dof >= 0 &&
        row.diag.d_star > 0 && row.f_o[dof] < g_plotted[k] && row.f_applied[dof] > g_plotted[k])
      m.pull_back_time = row.t;
    if (spec.has_passage && spec.passage.Contains(row.p_tracked)) m.entered_passage = true;
  }
  if (!x_s.empty()) {
    m.peak_deflection = peak;
    m.min_x_s = min_x;
    m.final_x_s = x_s.back();
    m.final_x_s_ref = x_s_ref.back();
  }
  if (spec.has_passage && !r.trace.empty())
    m.final_in_passage = spec.passage.Contains(r.trace.back().p_tracked) &&
                         r.final_tracking_error <= spec.passage_tolerance;
  return m;
}

ExperimentResult RunExperiment(const ExperimentSpec& spec, const std::string& scenario_dir,
                               const ExperimentOptions& options) {
  const std::string path = scenario_dir + "/" + spec.scenario_file;
  const Scenario base = LoadScenario(path);
  if (base.controller.type != ControllerSpec::Type::kTaskPd)
    throw std::invalid_argument(path + ": controller.type = " +
                                ToString(base.controller.type) +
                                " violates the experiments' rule controller.type == task_pd");
  ExperimentResult out;
  out.spec = spec;
  {
    const model::RobotModel& model = *base.model;
    for (const auto& d : model.dofs()) out.dof_names.push_back(d.name);
    out.plotted_dof_index = FindDof(model, spec.plotted_dof);
    if (out.plotted_dof_index < 0)
      throw std::invalid_argument(path + ": robot " + base.robot().name + " has no dof '" +
                                  spec.plotted_dof + "' (experiment " + spec.key +
                                  " plots it)");
    if (model.dofs()[0].name != "cabin_turn")
      throw std::invalid_argument(path + ": dof 0 = " + model.dofs()[0].name +
                                  " violates the experiments' rule dof 0 == cabin_turn");
  }
  out.ap = RunOne(spec, base, Method::kAp, out.plotted_dof_index, options);
  out.ap_plus = RunOne(spec, base, Method::kApPlus, out.plotted_dof_index, options);
  return out;
}

std::string ExperimentTableMarkdown(const std::vector<ExperimentResult>& results) {
  std::ostringstream o;
  o << "| experiment | method | min d* [m] | max E_A [J] | collided | max tracking error [m] "
       "| final tracking error [m] | peak deflection [m] |\n"
       "|---|---|---:|---:|---|---:|---:|---:|\n";
  for (const ExperimentResult& e : results) {
    for (const ExperimentRun* run : {&e.ap, &e.ap_plus}) {
      const ExperimentMetrics& m = run->metrics;
      o << "| " << e.spec.number << ": " << e.spec.title << " | " << ToString(run->method)
        << " | " << Fixed(m.min_distance, 3) << " | " << Fixed(m.max_energy, 0) << " | "
        << (m.collided ? "**yes**" : "no") << " | " << Fixed(m.max_tracking_error, 3) << " | "
        << Fixed(m.final_tracking_error, 3) << " | " << Fixed(m.peak_deflection, 3) << " |\n";
    }
  }
  return o.str();
}

}  // namespace apverify::analysis
