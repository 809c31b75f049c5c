// apverify campaign: the falsification benchmark protocol (ARCH-COMP) over a
// suite of scenarios: each scenario falsified `runs` times with independent
// seeds and a budget counted in simulations; falsification rate, mean and
// median simulations to falsify.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "analysis/falsification/falsifier.h"
#include "analysis/simulation/scenario.h"
#include "model/yaml_reader.h"
#include "reports/atomic_file.h"
#include "reports/counterexample.h"
#include "reports/json_report.h"
#include "reports/provenance.h"
#include "verifier/commands.h"
#include "verifier/common.h"

namespace apverify::verifier {
namespace {

namespace fs = std::filesystem;

// The scenario files of a suite: every *.yaml of a folder (sorted), one
// scenario (.yaml), or the non-empty, non-comment lines of a list file
// (relative to it).
std::vector<std::string> SuiteFiles(const std::string& suite) {
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(suite, ec)) {
    for (const auto& e : fs::directory_iterator(suite))
      if (e.path().extension() == ".yaml") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  } else if (fs::path(suite).extension() == ".yaml") {
    if (!fs::exists(suite)) throw UsageError(suite + ": no such scenario file");
    files.push_back(suite);
  } else {
    std::ifstream in(suite);
    if (!in) throw UsageError(suite + ": cannot open the suite (a folder or a list of files)");
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      line.erase(0, line.find_first_not_of(" \t"));
      line.erase(line.find_last_not_of(" \t\r") + 1);
      if (line.empty() || line[0] == '#') continue;
      fs::path p(line);
      if (p.is_relative()) p = fs::path(suite).parent_path() / p;
      if (!fs::exists(p))
        throw UsageError(suite + ":" + std::to_string(n) + ": " + line + "; no such file");
      files.push_back(p.string());
    }
  }
  if (files.empty()) throw UsageError(suite + ": the suite holds no scenario (.yaml) files");
  return files;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int RunCampaign(const CampaignOptions& o) {
  if (o.runs < 1) throw UsageError("--runs = " + std::to_string(o.runs) + "; must be >= 1");
  const analysis::FalsifierOptions base = MakeFalsifierOptions(o.search);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto campaign_start = std::chrono::steady_clock::now();
  const std::vector<std::string> files = SuiteFiles(o.suite);
  // Validate every scenario before the first simulation.
  std::vector<analysis::Scenario> scenarios;
  std::vector<std::string> errors;
  for (const auto& f : files) {
    try {
      scenarios.push_back(analysis::LoadScenario(f));
      ApplySearchOverrides(o.search, &scenarios.back());
    } catch (const model::InputError& e) {
      errors.insert(errors.end(), e.messages().begin(), e.messages().end());
    }
  }
  if (!errors.empty()) throw model::InputError(errors);
  for (const auto& sc : scenarios) CheckSearchSpace(sc, base.space);
  reports::MakeDirectories(o.out);

  std::ostringstream csv;
  csv << "scenario,run,seed,falsified,simulations,best_robustness,classification,wall_time_s,"
         "simulations_run,violations,max_saturation_ratio,uniform_samples,"
         "clopper_pearson_upper_95\n";
  nlohmann::json summary;
  summary["protocol"] = SearchOptionsToJson(o.search);
  summary["protocol"]["runs"] = o.runs;
  summary["provenance"] = reports::ProvenanceToJson(reports::CurrentProvenance());
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const analysis::Scenario& sc = scenarios[s];
    const std::string dir = o.out + "/" + sc.name;
    reports::MakeDirectories(dir);
    std::vector<double> sims;
    long falsified = 0;
    double wall_total = 0, best_rho = INFINITY;
    long uniform_total = 0, uniform_violations_total = 0, uniform_incomplete_total = 0;
    long rejected_total = 0;
    nlohmann::json classes = nlohmann::json::object();
    for (int r = 0; r < o.runs; ++r) {
      analysis::FalsifierOptions fo = base;
      fo.seed = analysis::DeriveSeed(o.search.seed, static_cast<uint64_t>(r));
      const auto start = std::chrono::steady_clock::now();
      // Within a run: rewritten in place on a terminal, else a line every 10 s.
      SearchProgress progress("campaign", o.search.budget,
                              sc.name + " run " + std::to_string(r + 1) + "/" +
                                  std::to_string(o.runs),
                              std::numeric_limits<long>::max(), 10, false);
      fo.on_progress = [&](long done, double best) { progress.Update(done, best); };
      const analysis::FalsifierResult res = FalsifyOrUsageError(sc, fo);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      wall_total += wall;
      best_rho = std::min(best_rho, res.best.robustness.rho);
      uniform_total += res.uniform_samples;
      uniform_violations_total += res.uniform_violations;
      uniform_incomplete_total += res.uniform_incomplete;
      rejected_total += res.rejected_starts;
      if (res.falsified) {
        ++falsified;
        sims.push_back(static_cast<double>(res.first_violation_simulations));
        classes[res.classification] = classes.value(res.classification, 0) + 1;
        analysis::Counterexample c = analysis::MakeCounterexample(sc, fo, res);
        c.version = reports::VersionString();
        c.scenario_path = fs::absolute(sc.source).string();
        reports::WriteCounterexample(dir + "/run" + std::to_string(r) + "_counterexample.json", c);
      }
      csv << sc.name << "," << r << "," << fo.seed << "," << (res.falsified ? 1 : 0) << ","
          << (res.falsified ? res.first_violation_simulations : res.simulations) << ","
          << res.best.robustness.rho << "," << res.classification << "," << wall << ","
          << res.simulations << "," << res.violations << "," << res.best.max_saturation_ratio
          << "," << res.uniform_samples << "," << res.violation_probability_upper << "\n";
      const double total_t = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                           campaign_start).count();
      if (tty) std::fprintf(stderr, "\r\033[K");
      std::fprintf(stderr,
                   "campaign: %s run %d/%d: %s after %ld simulations, best rho %.4f (%s), "
                   "%.1f s; %.0f s so far\n",
                   sc.name.c_str(), r + 1, o.runs, res.falsified ? "falsified" : "not falsified",
                   res.falsified ? res.first_violation_simulations : res.simulations,
                   res.best.robustness.rho, res.classification.c_str(), wall, total_t);
      std::fflush(stderr);
    }
    // Clopper-Pearson over every run's uniform samples (an unbiased sample
    // only where runs did not stop at a violation among them).
    double cp = NAN;
    if (uniform_total > 0 && (o.search.keep_going || uniform_violations_total == 0))
      // Incomplete samples count as violations, as in each run's own bound.
      cp = analysis::ClopperPearsonUpper(uniform_total,
                                         uniform_violations_total + uniform_incomplete_total);
    double mean = NAN;
    if (!sims.empty()) {
      mean = 0;
      for (double x : sims) mean += x / sims.size();
    }
    summary["scenarios"][sc.name] = {
        {"file", sc.source},
        {"method", analysis::ToString(sc.method)},
        {"parameters", reports::ParamsToJson(sc.method, sc.params)},
        {"falsification_rate", static_cast<double>(falsified) / o.runs},
        {"falsified_runs", falsified},
        {"mean_simulations", reports::Number(mean)},
        {"median_simulations", reports::Number(Median(sims))},
        {"best_robustness", reports::Number(best_rho)},
        {"classifications", classes},
        {"actuator_scale", sc.actuator_scale},
        {"control_rate", sc.control_rate},
        {"duration", sc.duration},
        {"uniform_samples", uniform_total},
        {"uniform_violations", uniform_violations_total},
        {"uniform_incomplete", uniform_incomplete_total},
        {"rejected_starts", rejected_total},
        {"clopper_pearson_upper_95", reports::Number(cp)},
        {"wall_time_s", wall_total}};
    std::printf("%-40s falsified %ld/%d  mean %.1f  median %.1f simulations  best rho %.4f  %.1f s\n",
                sc.name.c_str(), falsified, o.runs, mean, Median(sims), best_rho, wall_total);
    if (!std::isnan(cp))
      std::printf("%-40s violation probability <= %.3g (Clopper-Pearson 95%%, %ld uniform "
                  "samples)\n", "", cp, uniform_total);
  }
  reports::WriteFileAtomically(o.out + "/campaign.csv", csv.str());
  reports::WriteJson(o.out + "/summary.json", summary);
  std::printf("wrote %s/campaign.csv and %s/summary.json\n", o.out.c_str(), o.out.c_str());
  return kOk;
}

}  // namespace apverify::verifier
