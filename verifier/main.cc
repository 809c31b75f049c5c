// apverify: the command line. This is the only file that sees CLI11; every
// command is a function of a plain option struct (verifier/commands.h).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "model/package_path.h"
#include "model/yaml_reader.h"
#include "reports/provenance.h"
#include "verifier/commands.h"
#include "verifier/common.h"

using namespace apverify::verifier;

namespace {
// CLI11's PositiveNumber names its range up to DBL_MAX; this says it plainly.
const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      try {
        size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size() && v > 0 && v < 1e300) return "";
      } catch (const std::exception&) {
      }
      return "must be a number > 0, not " + text;
    },
    "> 0");

// --robot FILE --srdf FILE --freeze J=V --group-state NAME (model and
// distance commands); `file_positional`: the file is the first argument.
void AddRobotOptions(CLI::App* cmd, RobotFlags* f, bool file_positional = false) {
  const char* what =
      "Robot description: the project's YAML format (.yaml) or a URDF (.urdf); default: the "
      "built-in M545";
  if (file_positional)
    cmd->add_option("file", f->robot, what)->required()->check(CLI::ExistingFile);
  else
    cmd->add_option("--robot", f->robot, what)->check(CLI::ExistingFile);
  cmd->add_option("--srdf", f->srdf,
                  "MoveIt SRDF: its disable_collisions pairs leave P_c, its group states can "
                  "freeze joints")
      ->check(CLI::ExistingFile);
  cmd->add_option("--freeze", f->freeze,
                  "JOINT=VALUE: hold a joint at a value [rad or m] (a fixed joint there); "
                  "repeatable");
  cmd->add_option("--group-state", f->group_state,
                  "Freeze the joints of this SRDF group_state at its values");
}

// --package-path DIR (repeatable) on every command that loads a robot.
void AddPackagePath(CLI::App* cmd, std::vector<std::string>* dirs) {
  cmd->add_option("--package-path", *dirs,
                  "Folder where package://NAME/... is looked up (DIR/NAME, or DIR itself if "
                  "named NAME or its package.xml names it); repeatable; searched after a "
                  "robot block's package_path and before ROS_PACKAGE_PATH")
      ->check(CLI::ExistingDirectory);
}

// The search flags falsify and campaign share; their defaults are the
// benchmark preset's.
void AddSearchOptions(CLI::App* cmd, apverify::analysis::FalsifierOptions* s, SearchFlags* f) {
  apverify::analysis::ApplyPreset(apverify::analysis::Preset::kBenchmark, s);
  cmd->add_option("--preset", f->preset,
                  "Search configuration: benchmark (the falsification benchmark's NLopt "
                  "configuration: neldermead, --init-samples 1 --restart-after 10 "
                  "--initial-step 1 --box-margin 0.5 --coarse-restarts 2 --saturation-weight "
                  "0.05) or random (uniform random search); both --control-points 3 "
                  "--interpolation linear --effort-fraction 0.5. Flags given explicitly "
                  "override the preset; the outputs record it")
      ->check(CLI::IsMember({"benchmark", "random"}))
      ->capture_default_str();
  cmd->add_option("--optimizer", f->optimizer,
                  "Search method: " + apverify::analysis::OptimizerNames())
      ->capture_default_str();
  cmd->add_option("--budget", s->budget, "Simulations per run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", s->seed, "Master seed")->capture_default_str();
  cmd->add_option("--threads", s->threads, "Threads (random search; results do not depend on it)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--control-points", s->space.control_points, "Control points K per dof")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--interpolation", f->interpolation,
                  "Between control points: constant, linear or pchip")
      ->capture_default_str();
  cmd->add_option("--effort-fraction", s->space.effort_fraction,
                  "Half-width of the torque box around gravity holding, fraction of the "
                  "actuator limits (the box stays within the limits)")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cmd->add_option("--duration", s->duration, "Override the scenario's duration [s]")
      ->check(kPositive);
  cmd->add_option("--max-wall-s", s->max_wall_s, "Wall-clock limit per simulation [s]")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_flag("--keep-going", s->keep_going,
                "Spend the whole budget searching for the smallest rho instead of stopping at "
                "the first violation (simulations to falsify still count to the first)");
  cmd->add_option("--init-samples", s->init_samples,
                  "Uniform samples before an NLopt optimizer starts (from the best of them)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--restart-after", s->restart_after,
                  "Simulations per NLopt optimizer run before a restart (0: until converged)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--initial-step", s->initial_step,
                  "Initial step of the NLopt local optimizers, fraction of each coordinate's "
                  "range (0: NLopt's choice)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--box-margin", s->box_margin,
                  "NLopt searches [-m, 1+m] per coordinate, clamped into the box, so the "
                  "actuator extremes are regions, not points (random search stays uniform)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--coarse-restarts", s->coarse_restarts,
                  "The first N NLopt runs search constant inputs only (every control point "
                  "equal), the later ones the whole space (coarse to fine)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--saturation-weight", s->saturation_weight,
                  "Robustness shaping: NLopt minimizes rho - w * max(0, s - 1), s the largest "
                  "requested-force to actuator-limit ratio of the run (violations are still "
                  "rho <= 0)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--plant", f->plant,
                  "scenario: each scenario's own plant (Simbody, the reference, unless it names "
                  "a fast integrator); fast: the fast plant (eigen-rk-merson, same model, "
                  "cross-checked against Simbody) for every scenario. replay re-simulates on "
                  "the scenario's own plant")
      ->capture_default_str();
  cmd->add_flag("--search-start", s->space.search_start,
                "Also search the initial state over the safe start set (methods ap+, "
                "ap+switch): q within the joint limits with d* > d_end and V_A < E_A_max, qdot "
                "with E_A <= E_A_max");
  cmd->add_option("--start-speed", s->space.start_speed,
                  "With --search-start: the largest start kinetic energy, fraction of "
                  "E_A_max - V_A(q0)")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cmd->add_flag("--search-reference", s->space.search_reference,
                "Search the reference of the scenario's closed-loop controller (task_pd: "
                "every waypoint in the box spanned by the scenario's waypoints widened by the "
                "radius; joint_pd: within the joint limits) instead of open-loop torques");
  cmd->add_option("--reference-radius", s->space.reference_radius,
                  "With --search-reference on task_pd: how far the waypoints' box is widened "
                  "on each axis [m]")
      ->check(kPositive)
      ->capture_default_str();
}
// Fills the search settings the command line did not set from --preset.
void ResolvePreset(const CLI::App* cmd, apverify::analysis::FalsifierOptions* s,
                   SearchFlags* f) {
  using namespace apverify::analysis;
  Preset preset = Preset::kBenchmark;
  ParsePreset(f->preset, &preset);  // CLI11 checked the name
  const FalsifierOptions p = PresetOptions(preset);
  const auto unset = [cmd](const char* flag) { return cmd->count(flag) == 0; };
  if (unset("--optimizer")) f->optimizer = ToString(p.optimizer);
  if (unset("--interpolation")) f->interpolation = ToString(p.space.interpolation);
  if (unset("--control-points")) s->space.control_points = p.space.control_points;
  if (unset("--effort-fraction")) s->space.effort_fraction = p.space.effort_fraction;
  if (unset("--init-samples")) s->init_samples = p.init_samples;
  if (unset("--restart-after")) s->restart_after = p.restart_after;
  if (unset("--initial-step")) s->initial_step = p.initial_step;
  if (unset("--box-margin")) s->box_margin = p.box_margin;
  if (unset("--coarse-restarts")) s->coarse_restarts = p.coarse_restarts;
  if (unset("--saturation-weight")) s->saturation_weight = p.saturation_weight;
  s->preset = p.preset;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "apverify: offline verification of energy-regulated self-collision avoidance (AP and "
      "AP+) for torque-controlled robots, on the built-in Menzi Muck M545 excavator or any "
      "fixed-base robot description."};
  app.set_version_flag("--version", apverify::reports::VersionString());
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 a check failed or a violation was found, 2 bad input.\n"
      "Run 'apverify COMMAND --help' for a command's options.");

  // ---- model ----------------------------------------------------------------
  auto* model = app.add_subcommand("model", "Inspect and validate robot descriptions");
  model->require_subcommand(1);
  ModelShowOptions show;
  auto* show_cmd = model->add_subcommand(
      "show", "Print bodies, joints, degrees of freedom, masses and limits of a robot");
  AddRobotOptions(show_cmd, &show.robot);
  show_cmd->add_flag("--json", show.json, "Print JSON (keys dof, total_mass, moving_mass, joints)");

  ModelCheckOptions check;
  auto* check_cmd = model->add_subcommand(
      "check", "Validate a robot description: exit 0, or print every problem and exit 2");
  AddRobotOptions(check_cmd, &check.robot, true);

  ModelExportOptions exp_model;
  auto* export_cmd = model->add_subcommand(
      "export",
      "Write a robot in the other format: the project's YAML description (--out X.yaml) of a "
      "URDF or YAML robot, or with --urdf a URDF (--out X.urdf, with X.srdf for its disabled "
      "pairs and X_meshes/ with one OBJ per convex piece) of any robot, the M545 included");
  AddRobotOptions(export_cmd, &exp_model.robot);
  export_cmd->add_option("--out", exp_model.out, "File to write (.yaml, or .urdf with --urdf)")
      ->required();
  export_cmd->add_flag("--urdf", exp_model.urdf, "Write a URDF (with its SRDF and meshes)");

  ModelPairsOptions pairs;
  auto* pairs_cmd = model->add_subcommand(
      "pairs",
      "List the collision pairs P_c; with --sample, find pairs always in contact or never "
      "within d0 over random configurations (candidates for disable_collisions)");
  AddRobotOptions(pairs_cmd, &pairs.robot);
  pairs_cmd->add_option("--sample", pairs.sample, "Random configurations to sample")
      ->check(CLI::NonNegativeNumber);
  pairs_cmd->add_option("--seed", pairs.seed, "Seed of the sampling");
  pairs_cmd->add_option("--d0", pairs.d0,
                        "Range of the potential [m] for \"never within d0\"; the default is "
                        "the M545's Table 1 value: give your robot's")
      ->check(kPositive)
      ->capture_default_str();
  pairs_cmd->add_flag("--json", pairs.json, "Print JSON");

  // ---- distance -------------------------------------------------------------
  DistanceOptions dist;
  auto* dist_cmd = app.add_subcommand(
      "distance", "Shortest distance d* between the collision bodies at a configuration q");
  dist_cmd->add_option("--q", dist.q, "Joint positions, comma separated (rad, m)")
      ->delimiter(',')
      ->required();
  AddRobotOptions(dist_cmd, &dist.robot);
  dist_cmd->add_option("--backend", dist.backend,
                       "fast (FCL, double precision) or exact (CGAL, exact arithmetic)")
      ->check(CLI::IsMember({"fast", "exact"}));
  dist_cmd->add_option("--d0", dist.d0,
                       "List every pair within this distance [m] (default: the M545's d0)")
      ->check(kPositive)
      ->capture_default_str();
  dist_cmd->add_flag("--json", dist.json, "Print JSON (keys d_star, pair, p1, p2, pairs)");

  // ---- simulate -------------------------------------------------------------
  SimulateOptions sim;
  auto* sim_cmd = app.add_subcommand(
      "simulate",
      "Run a scenario's closed loop (nominal controller, safety module, Simbody plant) and "
      "write OUT/trace.csv and OUT/summary.json. Exit status: 0 the run completed without "
      "collision and with E_A below V_c_hat; 1 it collided, broke the energy bound or did not "
      "complete; 2 bad input");
  sim_cmd->add_option("scenario", sim.scenario, "Scenario file (YAML)")->required();
  sim_cmd->add_option("--method", sim.method,
                      "Run another safety law than the scenario's; its parameters come from "
                      "--params, or from the scenario if it runs ap+ and ap+switch is asked "
                      "(or back), or, for the built-in M545 only, from Table 1; printed")
      ->check(CLI::IsMember({"none", "ap", "ap+", "ap+switch"}));
  sim_cmd->add_option("--params", sim.params,
                      "YAML file with a `method:` block (name and parameters, as in a scenario) "
                      "to run instead of the scenario's")
      ->check(CLI::ExistingFile);
  sim_cmd->add_option("--out", sim.out, "Output folder")->capture_default_str();
  sim_cmd->add_flag("--json", sim.json, "Print the summary as JSON");

  // ---- experiment -----------------------------------------------------------
  ExperimentCommandOptions exp;
  auto* exp_cmd = app.add_subcommand(
      "experiment",
      "Run the comparison experiments (1 full force into a collision, 2 narrow passage, 3 "
      "scratching) with AP and AP+ (Table 1 parameters): traces, OUT/summary.json, "
      "OUT/table.md and gnuplot figures");
  exp_cmd->add_option("which", exp.which, "1, 2, 3 or all")
      ->required()
      ->check(CLI::IsMember({"1", "2", "3", "all"}));
  exp_cmd->add_option("--out", exp.out, "Output folder")->capture_default_str();
  exp_cmd->add_option("--scenarios", exp.scenarios,
                      "Folder of exp1_full_force.yaml etc.; default: the shipped scenarios");
  exp_cmd->add_option("--duration", exp.duration, "Override the scenarios' durations [s]")
      ->check(kPositive);
  exp_cmd->add_option("--max-wall-s", exp.max_wall_s, "Wall-clock limit per run [s]")
      ->check(kPositive);
  exp_cmd->add_flag("!--no-plots", exp.plots, "Skip the gnuplot figures");
  exp_cmd->add_flag("--json", exp.json, "Print summary.json");

  // ---- falsify / replay ----------------------------------------------------
  FalsifyOptions fal;
  auto* fal_cmd = app.add_subcommand(
      "falsify",
      "Search nominal torque schedules (K control points per dof, within a fraction of the "
      "actuator limits) for a run with robustness rho <= 0; write OUT/result.json and, if "
      "found, OUT/counterexample.json");
  fal_cmd->add_option("scenario", fal.scenario, "Scenario file (YAML)")->required();
  AddSearchOptions(fal_cmd, &fal.search, &fal.flags);
  fal_cmd->add_option("--out", fal.out, "Output folder")->capture_default_str();
  fal_cmd->add_flag("--json", fal.json, "Print result.json");

  ReplayOptions rep;
  auto* rep_cmd = app.add_subcommand(
      "replay",
      "Replay a counterexample from its scenario and robot as they are now: inputs changed "
      "since it was found make it 'stale' (each field named); otherwise its input is re-run on "
      "the scenario's plant 10x finer (accuracy and max_step) and on the other plant, and it "
      "is 'reproduced' only if both complete within the joint ranges and agree with the record "
      "(class, broken margin, rho, violation time; the exact tier's d* where the distance "
      "broke). Exit 0 reproduced, 1 stale or not reproduced, 2 bad input");
  rep_cmd->add_option("file", rep.file, "counterexample.json")->required();
  rep_cmd->add_option("--tolerance", rep.replay.tolerance,
                      "Tolerance on rho (default: the integrator's error bound, accuracy x "
                      "steps, within [1e-4, 0.01])")
      ->check(kPositive);
  rep_cmd->add_flag("--json", rep.json,
                    "Print JSON (keys status, stale, reasons, robustness, broken_margin, "
                    "violation_time, independent, exact_min_distance, classification)");

  // ---- campaign -------------------------------------------------------------
  CampaignOptions camp;
  auto* camp_cmd = app.add_subcommand(
      "campaign",
      "Falsification benchmark over a suite (a folder of scenarios or a list file): each "
      "scenario falsified --runs times with a budget of --budget simulations; writes "
      "OUT/campaign.csv and OUT/summary.json (falsification rate, mean and median simulations). "
      "Under mpirun (or srun) the (scenario, run) tasks are spread over the ranks as they free "
      "up, rank 0 writing the outputs, identical to one process's apart from the times. "
      "Exit 0; 3 if simulations did not complete or it was interrupted (SIGINT/SIGTERM: the "
      "runs done are written; --resume OUT continues); 2 bad input");
  camp_cmd->add_option("suite", camp.suite, "Folder of scenario files, or a file listing them")
      ->required();
  camp_cmd->add_option("--runs", camp.campaign.runs, "Runs per scenario")->capture_default_str();
  AddSearchOptions(camp_cmd, &camp.campaign.search, &camp.flags);
  camp_cmd->add_option("--out", camp.out,
                       "Output folder: campaign.csv, summary.json, journal.jsonl (the "
                       "checkpoint: one fsynced record per finished run) and "
                       "SCENARIO/runN_counterexample.json")
      ->capture_default_str();
  camp_cmd->add_option("--resume", camp.resume,
                       "Resume the campaign of this output folder (killed, or stopped by "
                       "SIGINT/SIGTERM): the runs its journal holds are not run again, the "
                       "others are, and the outputs come out as an uninterrupted campaign's. "
                       "Refused (exit 2, naming the option or the input) if the options or the "
                       "inputs' hashes differ from the journal's. Writes into DIR")
      ->type_name("DIR");
  camp_cmd->add_option("--corpus", camp.corpus,
                       "Counterexample corpus folder (created): first replays its entries of "
                       "the suite's scenarios, each 'still violating', 'fixed' (no longer "
                       "violates) or 'stale' (the robot, the scenario without its controller, "
                       "the horizon or the search space changed), then keeps every new "
                       "counterexample as SCENARIO-HASH.json (HASH: its input; no duplicates). "
                       "summary.json's 'corpus' key")
      ->type_name("DIR");
  camp_cmd->add_option("--history", camp.history,
                       "Append the night's summary (date, commit, seed, per scenario: "
                       "falsification rate, median simulations, best rho, both margins, "
                       "classes) as one JSON line to this file; draw it with 'apverify "
                       "history'")
      ->type_name("FILE");

  HistoryOptions hist;
  auto* hist_cmd = app.add_subcommand(
      "history",
      "Draw the nights of a campaign --history file: best rho, energy margin and distance "
      "margin per scenario over the nights (OUT/history.png, gnuplot), marking the nights a "
      "scenario was newly falsified (rate > 0 after a night at 0) or fixed (rate 0 after a "
      "night above 0); OUT/history.html (self-contained) and OUT/history.json. Exit 0; 2 bad "
      "input");
  hist_cmd->add_option("file", hist.file, "The --history file (JSON lines)")->required();
  hist_cmd->add_option("--out", hist.out, "Output folder")->capture_default_str();
  hist_cmd->add_flag("!--no-plots", hist.plots, "Skip the figure (no gnuplot needed)");

  // ---- tune -----------------------------------------------------------------
  TuneOptions tune;
  auto* tune_cmd = app.add_subcommand(
      "tune",
      "Fit AP+ parameters (any of E_A_max, E_A_trans, d0, alpha, kappa, d_start, d_end, "
      "f_max, a_max, within bounds) to targets on workspace-reachability metrics with Ceres, "
      "keeping the guarantee's preconditions (E_A_max <= alpha d0 - margin, E_A_trans < "
      "E_A_max, d_end < d_start). Metrics: config_access and position_access (fraction of "
      "sampled configurations and shovel positions with d* > d_end and V_A < E_A_trans), "
      "speed_budget (E_A_trans - V_A covering the task's kinetic energy along reference "
      "paths), dynamic_reach (targets reached under AP+), tracking_lag (time off the "
      "reference near obstacles). Prints and writes the fitted parameters, the metrics before "
      "and after, Ceres's summary and a sweep figure of the main metric against the main "
      "parameter, then falsifies the fitted parameters; with a tradeoff block, refits at each "
      "energy margin (V_c_hat - E_A_max) and falsifies each fit at a few control rates. Writes "
      "OUT/report.html (one self-contained page: the fit, the reach map, the speed budget, the "
      "sensitivities, the trade-off, the falsification), OUT/tune.json, "
      "OUT/fitted_scenario.yaml (read by simulate), OUT/fitted_falsify.yaml (read by "
      "falsify), OUT/fitted_certify.yaml (read by certify), OUT/ceres_summary.txt, "
      "OUT/sweep_PARAM.png and OUT/figures/. Exit 0: fitted and no violation found; 1: a "
      "violation (or no usable fit); 2: bad input");
  tune_cmd->add_option("config", tune.config,
                       "Tune config (YAML), e.g. analysis/scenarios/tune/m545_tune.yaml")
      ->required();
  tune_cmd->add_option("--out", tune.out, "Output folder")->capture_default_str();
  tune_cmd->add_flag("!--no-plots", tune.plots, "Skip the figures (no gnuplot needed)");
  tune_cmd->add_flag("--json", tune.json, "Print tune.json");
  tune_cmd->add_option("--certify-config", tune.certify_config,
                       "Certification config of the tuned robot that OUT/fitted_certify.yaml "
                       "derives from (its method replaced by the fitted parameters); default: "
                       "the shipped one for the built-in M545")
      ->check(CLI::ExistingFile);
  tune_cmd->add_option("--resume", tune.resume,
                       "Finish the killed tune of this output folder: the stages its journal "
                       "(tune_journal.jsonl) holds (the fit, each trade-off point) and the "
                       "certification's units are not run again; the outputs come out as an "
                       "uninterrupted run's. Refused (exit 2, naming the key) if the config, its "
                       "inputs, the options or the tool's version differ. Writes into DIR");
  tune_cmd->add_flag("!--no-certify", tune.certify,
                     "Do not certify the chosen point (by default tune runs certify on "
                     "fitted_certify.yaml into OUT/certify and links its verdict)");

  // ---- certify / check --------------------------------------------------------
  CertifyOptions cert;
  auto* cert_cmd = app.add_subcommand(
      "certify",
      "The main job: certification evidence for a config (robot, method and parameters, "
      "scenarios, falsification budget and seed). Validates the model and the parameters, runs "
      "the scenario suite and the comparison experiments monitoring every invariant, a "
      "falsification campaign, the exact (CGAL) check of every run's closest approach and a "
      "sweep of control rates; writes OUT/report.html (self-contained), OUT/evidence.json and "
      "OUT/junit.xml. Every finished unit is journaled (--resume finishes a killed run); under "
      "mpirun the falsification runs are spread over the ranks, the evidence identical to one "
      "process's apart from the times. Exit 0 if the verdict is pass, 1 if not, 2 for bad input");
  cert_cmd->add_option("config", cert.config,
                       "Certification config (YAML); default: the built-in M545 with AP+ (" +
                           DefaultCertifyConfig() + ")");
  cert_cmd->add_option("--out", cert.out, "Output folder")->capture_default_str();
  cert_cmd->add_flag("!--no-plots", cert.plots, "Skip the figures (no gnuplot needed)");
  cert_cmd->add_flag("--json", cert.json, "Print evidence.json");
  const char* resume_help =
      "Finish the killed run of this folder: the units its journal (certify_journal.jsonl) "
      "holds are not run again; the evidence is an uninterrupted run's. Refused (exit 2, naming "
      "the key) if the config, its inputs, the options or the version differ. Writes into DIR";
  cert_cmd->add_option("--resume", cert.resume, resume_help);
  cert_cmd->add_option("--threads", cert.threads,
                       "Threads over the runs of the control-rate search; 0: every core (the "
                       "evidence does not depend on it)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();

  PreconditionOptions pre;
  auto* pre_cmd = app.add_subcommand(
      "precondition",
      "The sampled-data precondition of a certification config alone, in seconds once the "
      "model's verified enclosure is cached: at each control rate the config's runs use (or "
      "--rate) the peak of E_A against V_c_hat, each term of the bound (B1-B3, "
      "docs/sampled_data.md) with its share and the model quantity behind it (P, v_q, v_d, a_d, "
      "L_g, ...), the smallest rate at which it passes, and the change of the peak and of that "
      "rate when each parameter grows by 10 %. Exit 0 if it passes at every rate, 1 if not, 2 for "
      "bad input");
  pre_cmd->add_option("config", pre.config,
                      "Certification config (YAML); default: the built-in M545 with AP+");
  pre_cmd->add_option("--rate", pre.rates, "Control rate [Hz] (repeatable); default: the config's")
      ->check(CLI::Range(1e-3, 1e5));
  pre_cmd->add_flag("--json", pre.json, "Print the figures as JSON");

  CheckOptions chk;
  auto* chk_cmd = app.add_subcommand(
      "check",
      "CI gate on the energy-bound invariant: runs the config's scenario suite and its "
      "budgeted falsification, checking E_A < V_c_hat, d* > 0, dissipation while E_A > "
      "E_A,max and f_o^L = 0 above E_A,max. Exit 0: the invariants hold; 1: violated (prints "
      "the counterexample and its replay command); 2: bad input. Writes a JUnit file");
  chk_cmd->add_option("config", chk.config,
                      "Certification config (YAML); default: the built-in M545 with AP+");
  chk_cmd->add_option("--out", chk.out, "Output folder (evidence.json, counterexamples/)")
      ->capture_default_str();
  chk_cmd->add_option("--junit", chk.junit, "JUnit XML file; default: OUT/junit.xml");
  chk_cmd->add_option("--resume", chk.resume, resume_help);

  std::vector<std::string> package_paths;
  for (CLI::App* cmd : {show_cmd, check_cmd, export_cmd, pairs_cmd, dist_cmd, sim_cmd, fal_cmd,
                        rep_cmd, camp_cmd, tune_cmd, cert_cmd, pre_cmd, chk_cmd})
    AddPackagePath(cmd, &package_paths);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::fprintf(stderr, "error: %s\nRun with --help for more information.\n", e.what());
    return kBadInput;
  }

  if (*fal_cmd) ResolvePreset(fal_cmd, &fal.search, &fal.flags);
  if (*camp_cmd) ResolvePreset(camp_cmd, &camp.campaign.search, &camp.flags);
  if (*camp_cmd) camp.out_given = camp_cmd->count("--out") > 0;
  cert.out_given = cert_cmd->count("--out") > 0, chk.out_given = chk_cmd->count("--out") > 0;
  tune.out_given = tune_cmd->count("--out") > 0;

  apverify::model::SetCommandLinePackagePaths(package_paths);
  try {
    if (*show_cmd) return RunModelShow(show);
    if (*check_cmd) return RunModelCheck(check);
    if (*export_cmd) return RunModelExport(exp_model);
    if (*pairs_cmd) return RunModelPairs(pairs);
    if (*dist_cmd) return RunDistance(dist);
    if (*sim_cmd) return RunSimulate(sim);
    if (*camp_cmd) return RunCampaign(camp);
    if (*hist_cmd) return RunHistory(hist);
    if (*exp_cmd) return RunExperimentCommand(exp);
    if (*fal_cmd) return RunFalsify(fal);
    if (*rep_cmd) return RunReplay(rep);
    if (*tune_cmd) return RunTune(tune);
    if (*cert_cmd) return RunCertify(cert);
    if (*pre_cmd) return RunPrecondition(pre);
    if (*chk_cmd) return RunCheck(chk);
  } catch (const apverify::model::InputError& e) {
    for (const auto& m : e.messages()) std::fprintf(stderr, "error: %s\n", m.c_str());
    return kBadInput;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kFailed;
  }
  return kBadInput;
}
