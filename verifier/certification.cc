#include "verifier/certification.h"

#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "analysis/simulation/experiments.h"
#include "analysis/falsification/falsifier.h"
#include "analysis/certification/invariants.h"
#include "analysis/simulation/nominal_controller.h"
#include "analysis/simulation/simulator.h"
#include "reports/atomic_file.h"
#include "reports/counterexample.h"
#include "reports/json_report.h"
#include "reports/plots.h"
#include "verifier/common.h"
#include "verifier/experiment_outputs.h"

#ifndef APVERIFY_SCENARIO_DIR
#define APVERIFY_SCENARIO_DIR "analysis/scenarios"
#endif

namespace apverify::verifier {
namespace {

namespace fs = std::filesystem;
using analysis::InvariantMonitor;
using analysis::Method;
using reports::Evidence;
using reports::RunEvidence;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A stage line on stderr, always (a log when stderr is not a terminal).
void Stage(const std::string& command, const std::string& text) {
  std::fprintf(stderr, "%s: %s\n", command.c_str(), text.c_str());
  std::fflush(stderr);
}

constexpr long kNever = std::numeric_limits<long>::max();

bool EnergyLaw(Method m) { return m == Method::kApPlus || m == Method::kApPlusSwitch; }

// Watches a run: the invariants, d* refined between the ticks around each of
// its local minima below d0 (golden section on the straight segments, as the
// falsifier's robustness does), a thinned (d*, E_A) path, progress.
struct RunWatch {
  RunWatch(Method method, const analysis::SafetyParams& params,
           const analysis::InvariantTolerances& tol, std::string label, double duration,
           const model::RobotModel& model)
      : monitor(method, params, tol),
        label(std::move(label)),
        duration(duration),
        model(model),
        data(model.MakeData()),
        d0(method == Method::kAp ? params.ap.d0 : params.ap_plus.d0) {}
  void Observe(const analysis::TraceRow& row) {
    monitor.Observe(row);
    const double d = row.diag.d_star;
    if (std::isfinite(d)) {
      if (d < min_d) {
        min_d = d;
        q_min = row.q;
      }
      if (seen >= 2 && d1 < d0 && d1 <= d2 && d1 <= d) {
        const std::pair<const Eigen::VectorXd*, double> ends[] = {{&q2, d2}, {&row.q, d}};
        for (const auto& [qa, da] : ends) {
          const double m =
              analysis::RefineSegmentMinDistance(model, data.get(), *qa, da, q1, d1, 12, &q_ref);
          if (m < min_d) {
            min_d = m;
            q_min = q_ref;
          }
        }
      }
      q2 = q1;
      d2 = d1;
      q1 = row.q;
      d1 = d;
      ++seen;
    }
    if (ticks++ % 10 == 0 && std::isfinite(row.diag.d_star) && std::isfinite(row.diag.E_A)) {
      path_d.push_back(row.diag.d_star);
      path_E.push_back(row.diag.E_A);
    }
    const long tenth = static_cast<long>(row.t * 10);
    if (tenth != last_tenth) {
      last_tenth = tenth;
      char extra[80];
      std::snprintf(extra, sizeof extra, "s  d* = %.3f m  E_A = %.0f J", row.diag.d_star,
                    row.diag.E_A);
      ProgressLine(label + " t", tenth / 10, static_cast<long>(std::ceil(duration)), extra);
    }
  }
  InvariantMonitor monitor;
  std::string label;
  double duration;
  const model::RobotModel& model;
  std::unique_ptr<model::ModelData> data;
  double d0;
  long ticks{0}, last_tenth{-1}, seen{0};
  double d1{INFINITY}, d2{INFINITY};      // d* at the last two ticks
  Eigen::VectorXd q1, q2, q_ref;
  double min_d{INFINITY};                 // refined
  Eigen::VectorXd q_min;
  std::vector<double> path_d, path_E;
};

// A file name of [A-Za-z0-9_.-] only.
std::string Sanitize(std::string name) {
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '.' && ch != '-')
      ch = '_';
  return name;
}

// Quoted for a POSIX shell.
std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// The falsifier's options of the config's plan: the torque box, threads and
// wall-clock limit, and (`searched`) the start search and NLopt settings.
analysis::FalsifierOptions PlanOptions(const analysis::FalsificationPlan& fp, bool searched) {
  analysis::FalsifierOptions fo;
  fo.threads = fp.threads;
  fo.max_wall_s = fp.max_wall_s;
  fo.space.control_points = fp.control_points;
  fo.space.effort_fraction = fp.effort_fraction;
  if (searched) {
    fo.space.search_start = fp.search_start;
    fo.init_samples = fp.init_samples;
    fo.restart_after = fp.restart_after;
    fo.initial_step = fp.initial_step;
    fo.box_margin = fp.box_margin;
    fo.coarse_restarts = fp.coarse_restarts;
    fo.saturation_weight = fp.saturation_weight;
  }
  return fo;
}

uint64_t HashName(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return h;
}

RunEvidence MakeRun(const std::string& group, const std::string& name,
                    const analysis::Scenario& s, const analysis::SimulationResult& r,
                    RunWatch& watch, const model::RobotModel& model,
                    const analysis::InvariantTolerances& tol, bool counts) {
  RunEvidence e;
  e.group = group;
  e.name = name;
  e.source = s.source;
  e.method = analysis::ToString(s.method);
  e.counts = counts;
  e.duration = s.duration;
  e.control_rate = s.control_rate;
  e.integrator = analysis::ToString(s.integrator.type);
  e.min_distance = std::min(r.min_distance, watch.min_d);
  e.refined = watch.min_d < r.min_distance;
  e.max_energy = r.max_energy;
  e.energy_bound = r.energy_bound;
  e.collided = r.collided;
  e.saturated = r.saturated;
  e.completed = r.completed;
  e.failure = r.failure;
  e.wall_time_s = r.wall_time_s;
  e.invariants = watch.monitor.Finish(r);
  e.exact = analysis::CertifyDistance(model, e.refined ? watch.q_min : r.q_at_min_distance, tol);
  e.path_d = std::move(watch.path_d);
  e.path_E = std::move(watch.path_E);
  return e;
}

std::string RunLine(const RunEvidence& r) {
  int failed = 0;
  for (const auto& i : r.invariants) failed += i.verdict == analysis::Verdict::kFail;
  char buf[256];
  std::snprintf(buf, sizeof buf, "  %-34s min d* %.4f m (exact %.6f)  max E_A %.0f J  %s", r.name.c_str(),
                r.min_distance, r.exact.exact, r.max_energy,
                failed == 0 ? "invariants hold"
                            : (std::to_string(failed) + " invariant(s) violated").c_str());
  return buf;
}

// Fig. 2 for the certified parameters: every counted run's path over the
// zones of the d*-E_A plane.
void PlotCertifiedZones(const Evidence& e, const std::string& dir) {
  const analysis::ApPlusParams& p = e.params.ap_plus;
  double e_top = 1.25 * p.VcHat();
  for (const RunEvidence& r : e.runs)
    if (r.counts && std::isfinite(r.max_energy))
      e_top = std::max(e_top, std::min(1.05 * r.max_energy, 4 * p.VcHat()));
  double d_right = 1.5 * p.d0;  // wide enough for the paths, at most 3 d0
  for (const RunEvidence& r : e.runs)
    for (double d : r.path_d)
      if (r.counts && std::isfinite(d)) d_right = std::max(d_right, std::min(1.05 * d, 3 * p.d0));
  reports::PlotFigure fig;
  fig.title = "Zones of the d*-E_A plane (Fig. 2) for the certified parameters, with every run's path";
  fig.header_comments = {"parameters: " + reports::ParamsToJson(e.method, e.params).dump(),
                         "config: " + e.config_file + " hash " + e.config_hash,
                         "provenance: " + reports::ProvenanceToJson(e.provenance).dump()};
  fig.height_px_per_panel = 560;
  reports::PlotPanel z = ZonePanel(p, d_right, e_top);
  z.legend = "outside right top";
  static const char* colors[] = {"#d00000", "#0050d0", "#008000", "#a000a0", "#c06000",
                                 "#008080", "#505050", "#806000"};
  int k = 0;
  for (const RunEvidence& r : e.runs) {
    if (!r.counts || r.path_d.empty()) continue;
    z.series.push_back({r.name, r.path_d, r.path_E, colors[k++ % 8], 1, 1.2});
  }
  fig.panels = {z};
  fig.width_px = 1100;
  reports::RenderPlot(fig, dir, "fig2_zones");
}

}  // namespace

Evidence RunCertification(const analysis::CertifyConfig& c, const CertificationOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Evidence e;
  e.command = o.command;
  e.config_file = c.source;
  e.config_name = c.name;
  e.config_hash = analysis::HashFiles(c.inputs);
  e.seed = c.seed;
  e.provenance = reports::CurrentProvenance();
  e.method = c.method;
  e.params = c.params;
  e.warnings = c.warnings;
  e.tolerances = c.tolerances;
  const std::string& cmd = o.command;

  // ---- 1. the model and the parameters -----------------------------------------
  Stage(cmd, "validating the robot " + c.robot_path + " and the " +
                 std::string(analysis::ToString(c.method)) + " parameters");
  const model::RobotModel model(c.robot);
  e.robot.name = c.robot.name;
  e.robot.file = c.robot_path;
  e.robot.total_mass = model.total_mass();
  e.robot.moving_mass = model.moving_mass();
  e.robot.collision_pairs = static_cast<int>(model.collision_pairs().size());
  for (const auto& d : model.dofs())
    e.robot.dofs.push_back({d.name, d.type == model::JointType::kPrismatic ? "prismatic" : "revolute",
                            d.lower, d.upper, d.effort});
  for (const auto& w : c.warnings) Stage(cmd, "warning: " + w);
  if (!c.scenarios.empty()) e.configured_rate = c.scenarios.front().control_rate;

  const std::string fig_dir = o.out + "/figures";
  if (o.plots) reports::MakeDirectories(fig_dir);

  // ---- 2. the scenario suite ---------------------------------------------------
  for (size_t i = 0; i < c.scenarios.size(); ++i) {
    const analysis::Scenario& s = c.scenarios[i];
    Stage(cmd, "scenario " + std::to_string(i + 1) + "/" + std::to_string(c.scenarios.size()) +
                   ": " + s.name + " (" + std::to_string(s.duration) + " s)");
    RunWatch watch(s.method, s.params, c.tolerances, s.name, s.duration, model);
    analysis::SimulationOptions so;
    so.record_trace = false;
    so.on_tick = [&](const analysis::TraceRow& row) { watch.Observe(row); };
    const analysis::SimulationResult r = analysis::Simulate(s, so);
    e.runs.push_back(MakeRun("scenario", s.name, s, r, watch, model, c.tolerances, true));
    Stage(cmd, RunLine(e.runs.back()));
  }

  // ---- 3. the comparison experiments --------------------------------------------
  const bool builtin_robot =
      fs::weakly_canonical(c.robot_path) == fs::weakly_canonical(model::BuiltinRobotPath());
  if (o.experiments && c.experiments && !builtin_robot)
    Stage(cmd, "experiments skipped: they are defined on the built-in M545");
  if (o.experiments && c.experiments && builtin_robot) {
    std::vector<analysis::ExperimentResult> results;
    for (const analysis::ExperimentSpec& spec : analysis::ExperimentSpecs()) {
      Stage(cmd, "experiment " + spec.key + ": " + spec.title + " (AP and AP+)");
      analysis::ExperimentOptions opt;
      opt.params = c.params;
      opt.duration = c.experiment_duration;
      RunWatch ap_watch(Method::kAp, c.params, c.tolerances, spec.key + " ap", 1, model);
      RunWatch plus_watch(Method::kApPlus, c.params, c.tolerances, spec.key + " ap+", 1, model);
      opt.on_tick = [&](Method m, const analysis::TraceRow& row) {
        (m == Method::kAp ? ap_watch : plus_watch).Observe(row);
      };
      results.push_back(analysis::RunExperiment(spec, APVERIFY_SCENARIO_DIR, opt));
      const analysis::ExperimentResult& x = results.back();
      // The experiments run AP and AP+ (eqs. 14-28): a run is evidence for the
      // config only if it runs the config's method.
      const bool plus_counts = c.method == Method::kApPlus;
      e.runs.push_back(MakeRun("experiment", spec.key + " ap", x.ap.scenario, x.ap.result,
                               ap_watch, model, c.tolerances, c.method == Method::kAp));
      e.runs.push_back(MakeRun("experiment", spec.key + " ap+", x.ap_plus.scenario,
                               x.ap_plus.result, plus_watch, model, c.tolerances, plus_counts));
      Stage(cmd, RunLine(e.runs[e.runs.size() - 2]));
      Stage(cmd, RunLine(e.runs.back()));
      const std::string run_dir = o.out + "/experiments/" + spec.key;
      for (const analysis::ExperimentRun* run : {&x.ap, &x.ap_plus}) {
        const std::string d = run_dir + "/" + analysis::ToString(run->method);
        reports::MakeDirectories(d);
        reports::WriteFileAtomically(d + "/trace.csv",
                                     analysis::TraceToCsv(x.dof_names, run->result.trace));
        reports::WriteJson(d + "/summary.json", reports::SimulationSummaryJson(
                                                    run->scenario, run->result, e.provenance));
      }
      if (o.plots) {
        PlotExperimentTimeFigure(x, fig_dir, e.provenance);
        PlotExperimentZoneFigure(x, fig_dir, e.provenance);
        e.figures.push_back({"figures/" + spec.figure + "_" + spec.key + ".png",
                             "Experiment " + std::to_string(spec.number) + ": " + spec.title +
                                 " — AP black, AP+ red; nominal dashed, applied solid"});
        e.figures.push_back({"figures/fig2_zones_" + spec.key + ".png",
                             "Experiment " + std::to_string(spec.number) +
                                 ": both runs' paths in the d*-E_A plane over the AP+ zones"});
      }
    }
    e.experiments_table = analysis::ExperimentTableMarkdown(results);
  }

  // ---- 4. falsification -----------------------------------------------------------
  const analysis::FalsificationPlan& fp = c.falsification;
  const std::string cx_dir = o.out + "/counterexamples";
  size_t scenario_index = 0;
  const long total_runs =
      static_cast<long>(fp.scenarios.size() * fp.optimizers.size()) * fp.runs;
  long run_no = 0;
  for (const analysis::Scenario& base : fp.scenarios) {
    ++scenario_index;
    analysis::Scenario s = base;
    if (fp.duration > 0) s.duration = fp.duration;
    for (const std::string& optimizer : fp.optimizers) {
      for (int r = 0; r < fp.runs; ++r) {
        ++run_no;
        analysis::FalsifierOptions fo = PlanOptions(fp, true);
        fo.optimizer = optimizer;
        fo.budget = fp.budget;
        // Seeded by what the run is, not by its position: adding a scenario or
        // an optimizer to the config leaves the other runs' seeds alone.
        fo.seed = analysis::DeriveSeed(
            c.seed, HashName(s.name + "/" + optimizer) + static_cast<uint64_t>(r));
        const std::string label = "falsify " + s.name + " " + optimizer;
        Stage(cmd, "falsification " + std::to_string(run_no) + "/" + std::to_string(total_runs) +
                       ": " + s.name + " with " + optimizer + ", budget " +
                       std::to_string(fp.budget) + " simulations, seed " +
                       std::to_string(fo.seed));
        const auto t0 = std::chrono::steady_clock::now();
        // On a terminal only: the stage lines are the log otherwise.
        SearchProgress progress(label, fp.budget, "", kNever, INFINITY, false);
        fo.on_progress = [&](long done, double best) { progress.Update(done, best); };
        const analysis::FalsifierResult res = analysis::Falsify(s, fo);
        reports::FalsificationEvidence f;
        f.scenario = s.name;
        f.source = s.source;
        f.optimizer = optimizer;
        f.run = r;
        f.seed = fo.seed;
        f.budget = fp.budget;
        f.duration = s.duration;
        f.falsified = res.falsified;
        f.simulations = res.simulations;
        f.best_rho = res.best.robustness.rho;
        f.energy_margin = res.best.robustness.energy_margin;
        f.distance_margin = res.best.robustness.distance_margin;
        f.min_distance = res.best.robustness.min_distance;
        f.classification = res.classification;
        f.uniform_samples = res.uniform_samples;
        f.uniform_violations = res.uniform_violations;
        f.violation_probability_upper = res.violation_probability_upper;
        f.numerical_failures = res.numerical_failures;
        f.wall_time_s = Seconds(t0);
        if (res.falsified) {
          analysis::Counterexample cx = analysis::MakeCounterexample(s, fo, res);
          cx.version = reports::VersionString();
          cx.scenario_path = fs::absolute(s.source).string();
          reports::MakeDirectories(cx_dir);
          const std::string file = "counterexamples/" + std::to_string(scenario_index) + "_" +
                                   Sanitize(s.name) + "_" + optimizer + "_run" +
                                   std::to_string(r) + ".json";
          reports::WriteCounterexample(o.out + "/" + file, cx);
          f.counterexample_file = file;
          f.replay_command = "apverify replay " + ShellQuote(o.out + "/" + file);
        }
        char line[200];
        std::snprintf(line, sizeof line, "  %s after %ld simulations, best rho %.4f (%s)",
                      res.falsified ? "VIOLATION" : "no violation", res.simulations, f.best_rho,
                      res.classification.c_str());
        Stage(cmd, line);
        if (!f.replay_command.empty()) Stage(cmd, "  counterexample: " + f.replay_command);
        e.falsification.push_back(f);

        // The adversarial input itself, re-simulated under the invariant monitor
        // (dissipation and limiting are not part of rho).
        if (res.best.x.size() > 0) {
          const analysis::InputMapping mapping(s, *s.model, fo.space);
          auto controller = mapping.MakeController(res.best.x);
          const std::string name = s.name + " worst input (" + optimizer + " run " +
                                   std::to_string(r) + ")";
          RunWatch watch(s.method, s.params, c.tolerances, name, s.duration, model);
          analysis::SimulationOptions so;
          so.record_trace = false;
          so.controller = controller.get();
          if (res.best.q0.size() > 0) so.q0 = &res.best.q0, so.qdot0 = &res.best.qdot0;
          // It completed inside the falsifier: a busy machine must not stop it here.
          so.max_wall_s = 5 * fp.max_wall_s;
          so.on_tick = [&](const analysis::TraceRow& row) { watch.Observe(row); };
          const analysis::SimulationResult sr = analysis::Simulate(s, so);
          e.runs.push_back(MakeRun("falsification", name, s, sr, watch, model, c.tolerances, true));
          // Certify the lower of the two dense-time minima (the falsifier's and
          // the re-run's; they differ only by the integrator's round-off).
          const analysis::Robustness& rb = res.best.robustness;
          RunEvidence& last = e.runs.back();
          if (rb.q_at_min_distance.size() == model.num_dofs() && rb.min_distance < last.min_distance) {
            last.min_distance = rb.min_distance;
            last.refined = true;
            last.exact = analysis::CertifyDistance(model, rb.q_at_min_distance, c.tolerances);
          }
          Stage(cmd, RunLine(e.runs.back()));
        }
      }
    }
  }

  // ---- 5. the control-rate sweep ----------------------------------------------------
  if (o.rate_sweep && !c.rate_sweep.rates.empty() && !fp.scenarios.empty()) {
    analysis::Scenario s = fp.scenarios.front();
    if (fp.duration > 0) s.duration = fp.duration;
    for (size_t i = 0; i < c.rate_sweep.rates.size(); ++i) {
      s.control_rate = c.rate_sweep.rates[i];
      // Torque schedules from the scenario's start only: the rates compared.
      analysis::FalsifierOptions fo = PlanOptions(fp, false);
      fo.optimizer = c.rate_sweep.optimizer;
      fo.budget = c.rate_sweep.budget;
      // The same seed at every rate: the rates are compared on the same inputs.
      fo.seed = analysis::DeriveSeed(c.seed, HashName("rate_sweep"));
      char label[64];
      std::snprintf(label, sizeof label, "rate %.0f Hz", s.control_rate);
      Stage(cmd, std::string("control-rate sweep: ") + label + ", " +
                     std::to_string(fo.budget) + " simulations with " + fo.optimizer);
      SearchProgress progress(label, fo.budget, "", kNever, INFINITY, false);
      fo.on_progress = [&](long done, double best) { progress.Update(done, best); };
      const analysis::FalsifierResult res = analysis::Falsify(s, fo);
      reports::RateEvidence re;
      re.rate = s.control_rate;
      re.simulations = res.simulations;
      re.falsified = res.falsified;
      re.best_rho = res.best.robustness.rho;
      re.classification = res.classification;
      re.violation_probability_upper = res.violation_probability_upper;
      e.rate_sweep.push_back(re);
      char line[160];
      std::snprintf(line, sizeof line, "  %s, best rho %.4f after %ld simulations",
                    res.falsified ? ("violation (" + res.classification + ")").c_str()
                                  : "no violation",
                    re.best_rho, res.simulations);
      Stage(cmd, line);
    }
    for (auto it = e.rate_sweep.rbegin(); it != e.rate_sweep.rend() && !it->falsified; ++it)
      e.slowest_safe_rate = it->rate;
  }

  if (o.plots && EnergyLaw(c.method)) {
    PlotCertifiedZones(e, fig_dir);
    e.figures.insert(e.figures.begin(),
                     {"figures/fig2_zones.png",
                      "Fig. 2 zones for the certified parameters, with the path of every run "
                      "that decides the verdict"});
  }
  e.wall_time_s = Seconds(start);
  reports::DecideVerdict(&e);
  return e;
}

}  // namespace apverify::verifier
