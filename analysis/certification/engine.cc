#include "analysis/certification/engine.h"

#include <chrono>
#include <filesystem>

#include "analysis/certification/run_watch.h"
#include "analysis/bounds/enclosure_cache.h"
#include "analysis/bounds/enclosures.h"
#include "model/file_hash.h"
#include "model/number_format.h"
#include "model/robot_block.h"
#include "analysis/falsification/statistics.h"
#include "analysis/simulation/simulator.h"

namespace apverify::analysis {
namespace {

namespace fs = std::filesystem;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

Certification::Certification(const CertifyConfig& c, CertificationOptions o,
                             CertificationHooks hooks)
    : c_(c), o_(std::move(o)), hooks_(std::move(hooks)), start_(Now()) {
  e_.command = o_.command;
  e_.config_file = c.source;
  e_.config_name = c.name;
  e_.config_hash = model::HashFiles(c.inputs);
  e_.seed = c.seed;
  e_.method = c.method;
  e_.params = c.params;
  e_.warnings = c.warnings;
  e_.tolerances = c.tolerances;
  e_.floor = c.floor;
  e_.control_points = c.falsification.search.space.control_points;
  Stage("validating the robot " + model::DescribeRobotSource(c.robot_source) + " and the " + std::string(ToString(c.method)) +
        " parameters");
  model_ = std::make_shared<const model::RobotModel>(c.robot);
  const model::RobotModel& model = *model_;
  e_.robot.name = c.robot.name;
  e_.robot.file = c.robot_path;
  e_.robot.srdf = c.robot_source.srdf;
  e_.robot.hash = model::HashFiles(c.robot.input_files);
  e_.robot.total_mass = model.total_mass();
  e_.robot.moving_mass = model.moving_mass();
  e_.robot.collision_pairs = static_cast<int>(model.collision_pairs().size());
  for (const auto& d : model.dofs())
    e_.robot.dofs.push_back({d.name, d.type == model::JointType::kPrismatic ? "prismatic" : "revolute",
                             d.lower, d.upper, d.effort});
  for (const auto& w : c.warnings) Stage("warning: " + w.text);
  if (!c.falsification.scenarios.empty())
    e_.configured_rate = c.falsification.scenarios.front().control_rate;
  else if (!c.scenarios.empty())
    e_.configured_rate = c.scenarios.front().control_rate;
  tol_ = c.tolerances;
  // The sampled-data precondition, before any simulation: the model's
  // quantities enclosed over the whole joint box (no seed decides them),
  // then the bound at every rate the runs will use (DecideVerdict adds the
  // experiments' and judges each).
  if (HasEnergyLaw(c.method)) {
    const double vc = c.params.ap_plus.VcHat();
    Stage("sampled-data precondition: enclosing the model's speeds, accelerations and free power "
          "over the whole joint box at E = V_c_hat = " + model::FormatSignificant(vc, 6) + " J");
    e_.enclosure = bounds::EncloseModelCached(model, vc, c.enclosure, bounds::DefaultCacheDir());
    bool fell_back = false;
    e_.sampled_data_maxima = PreconditionMaxima(e_.enclosure, model, &fell_back);
    e_.sampled_data_samples = MaximaFromEnclosure(e_.enclosure, model, true);
    Stage(DescribeEnclosure(e_.enclosure));
    if (fell_back) {
      // The budget ran out with boxes whose bounds are infinite: nothing is
      // proved. The enclosure's own samples (its boxes' centres, no seed)
      // stand in, and every output calls the precondition estimated.
      Stage("the enclosure bounds nothing where boxes stayed open: the precondition falls back to "
            "the largest values over its " + std::to_string(e_.enclosure.boxes) +
            " sampled box centres, an estimate (raise precondition.max_boxes to prove it)");
    }
    const SampledDataMaxima& m = e_.sampled_data_maxima;
    maxima_ = std::make_shared<const SampledDataMaxima>(m);
    if (m.computed && std::isfinite(m.a_q) && std::isfinite(m.free_power)) {
      // The verified acceleration bound replaces assumption A3 of the
      // distance bound wherever its premises are shown.
      tol_.distance_bound.proven_acceleration = m.a_q;
      tol_.distance_bound.free_power_rate = m.free_power / std::sqrt(2 * vc);
      tol_.distance_bound.energy_limit = vc;
    }
    for (const Scenario& s : c.scenarios)
      if (s.control_rate > 0) PreconditionAt(&e_, s.control_rate, "scenario " + s.name);
    for (const Scenario& s : c.falsification.scenarios)
      if (s.control_rate > 0) PreconditionAt(&e_, s.control_rate, "falsification " + s.name);
    if (std::isfinite(c.rate_sweep.required_rate) && c.rate_sweep.required_rate > 0)
      PreconditionAt(&e_, c.rate_sweep.required_rate, "required rate");
    for (const Evidence::RatePrecondition& r : e_.sampled_data_rates)
      Stage(DescribeSampledData(m, r.bound));
    if (!m.computed) Stage("sampled-data precondition not computed: " + m.why_not);
  }
}

Certification::~Certification() = default;

InvariantTolerances Certification::TolerancesAt(double rate) const {
  InvariantTolerances t = tol_;
  if (!(rate > 0) || !e_.sampled_data_maxima.computed) return t;
  const SampledDataBound b =
      BoundSampledData(e_.sampled_data_maxima, c_.method, c_.params.ap_plus, rate);
  const double margin = c_.params.ap_plus.VcHat() - b.peak;
  if (margin > 0) t.max_period_tolerance = kMaxPeriodToleranceShare * margin;
  return t;
}

void Certification::Stage(const std::string& line) const {
  if (hooks_.on_stage) hooks_.on_stage(line);
}

bool Certification::Recall(const std::string& key, EvidencePart* part) const {
  return hooks_.recall && hooks_.recall(key, part);
}

void Certification::Commit(const std::string& key, EvidencePart* part) const {
  for (const auto& [file, cx] : part->counterexamples) {
    const bool written = hooks_.on_counterexample && hooks_.on_counterexample(cx, file);
    if (written) continue;
    // Not written: nothing may name it.
    for (auto& f : part->falsification)
      if (f.counterexample_file == file) f.counterexample_file.clear(), f.replay_command.clear();
    for (auto& r : part->rates)
      if (r.counterexample_file == file) r.counterexample_file.clear(), r.replay_command.clear();
  }
  part->counterexamples.clear();
  if (hooks_.record) hooks_.record(key, *part);
}

void Certification::Add(EvidencePart part, bool log) {
  if (log)
    for (const std::string& line : part.log) Stage(line);
  for (auto& r : part.runs) e_.runs.push_back(std::move(r));
  for (auto& f : part.falsification) e_.falsification.push_back(std::move(f));
  for (auto& r : part.rates) e_.rate_sweep.push_back(std::move(r));
  for (auto& f : part.figures) e_.figures.push_back(std::move(f));
  if (!part.experiments_table.empty()) e_.experiments_table = part.experiments_table;
  for (auto& s : part.skipped) e_.skipped.push_back(std::move(s));
}

void Certification::RunSuite() {
  for (size_t i = 0; i < c_.scenarios.size(); ++i) {
    const Scenario& s = c_.scenarios[i];
    const std::string key = "suite/" + std::to_string(i) + "/" + s.name;
    EvidencePart part;
    if (Recall(key, &part)) {
      Stage("scenario " + std::to_string(i + 1) + "/" + std::to_string(c_.scenarios.size()) +
            ": " + s.name + ": from the journal");
      Add(std::move(part), true);
      continue;
    }
    Stage("scenario " + std::to_string(i + 1) + "/" + std::to_string(c_.scenarios.size()) + ": " +
          s.name + " (" + std::to_string(s.duration) + " s)");
    const InvariantTolerances tol = TolerancesAt(s.control_rate);
    internal::RunWatch watch(s.method, s.params, tol, s.name, s.duration, *model_,
                             hooks_.on_run_progress);
    SimulationOptions so;
    so.record_trace = false;
    so.on_tick = [&](const TraceRow& row) { watch.Observe(row); };
    so.probe_nominal = true;
    const SimulationResult r = Simulate(s, so);
    part.runs.push_back(
        internal::MakeRun("scenario", s.name, s, r, watch, *model_, tol, true));
    part.log.push_back(internal::RunLine(part.runs.back()));
    Stage(part.log.back());
    Commit(key, &part);
    Add(std::move(part), false);
  }
}

Evidence Certification::Finish() {
  e_.wall_time_s = Now() - start_;
  DecideVerdict(&e_);
  return e_;
}

Evidence RunCertification(const CertifyConfig& config, const CertificationOptions& options,
                          const CertificationHooks& hooks) {
  Certification c(config, options, hooks);
  c.RunSuite();
  if (options.experiments) c.RunExperiments();
  c.RunFalsification();
  if (options.rate_sweep) c.RunRateSweep();
  Evidence e = c.Finish();
  if (!options.experiments && config.experiments)
    e.skipped.push_back("experiments: the paper's three comparison experiments, AP against AP+ "
                        "(only certify runs them)");
  if (!options.rate_sweep && !config.rate_sweep.rates.empty())
    e.skipped.push_back("control-rate search: the falsification plan's search at other control "
                        "rates, the boundary and the required rate (only certify runs it)");
  return e;
}

}  // namespace apverify::analysis
