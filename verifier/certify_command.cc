// apverify certify: the certification evidence (report.html, evidence.json,
// junit.xml) of a config; apverify check: the CI gate on the energy-bound
// invariant (the scenario suite and a budgeted falsification, JUnit output).
#include <cmath>
#include <cstdio>
#include <map>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "analysis/certification/certify_config.h"
#include "analysis/certification/engine.h"
#include "reports/atomic_file.h"
#include "reports/counterexample_io.h"
#include "reports/evidence.h"
#include "reports/experiment_outputs.h"
#include "reports/figures.h"
#include "reports/plots.h"
#include "verifier/certify_session.h"
#include "verifier/common.h"
#include "verifier/task_pool.h"

#ifndef APVERIFY_SCENARIO_DIR
#define APVERIFY_SCENARIO_DIR "analysis/scenarios"
#endif

namespace apverify::verifier {
namespace {

std::string ConfigPath(const std::string& given) {
  return given.empty() ? DefaultCertifyConfig() : given;
}

void PrintVerdict(const analysis::Evidence& e) {
  std::printf("verdict: %s (%s, %zu runs, %zu falsification runs, %.1f s)\n",
              e.pass ? "PASS" : "FAIL", e.config_name.c_str(), e.runs.size(),
              e.falsification.size(), e.wall_time_s);
  for (const auto& r : e.reasons) std::printf("  - %s\n", r.c_str());
  // The claims and the word each may use (the distance bounds counted by it).
  std::map<std::string, int> bounds;
  for (const reports::Claim& c : reports::EvidenceClaims(e)) {
    if (c.id == "continuous_distance_bound") {
      ++bounds[reports::ClaimLabelText(c)];
      continue;
    }
    std::printf("  claim, %s: %s\n", reports::ClaimLabelText(c).c_str(), c.statement.c_str());
  }
  for (const auto& [label, n] : bounds)
    std::printf("  claim, %s: d* stays positive between the ticks in %d deciding run(s)\n",
                label.c_str(), n);
  for (const auto& n : e.not_shown) std::printf("  not shown: %s\n", n.c_str());
  for (const auto& s : e.skipped) std::printf("  not run by %s: %s\n", e.command.c_str(), s.c_str());
  for (const auto& f : e.falsification)
    if (!f.counterexample_file.empty())
      std::printf("counterexample: %s\n  replay: %s\n", f.counterexample_file.c_str(),
                  f.replay_command.c_str());
}

// The engine's hooks: the log and progress on stderr, counterexamples and
// the experiments' outputs written as they come.
analysis::CertificationHooks Hooks(const std::string& command, const std::string& out,
                                   bool plots, const reports::Provenance& provenance) {
  analysis::CertificationHooks h;
  h.on_stage = [command](const std::string& line) { Log(command + ": " + line); };
  // On a terminal only: the stage lines are the log otherwise.
  auto progress = std::make_shared<std::unique_ptr<SearchProgress>>();
  h.on_search_progress = [progress](const std::string& label, long done, long total,
                                    double best) {
    if (done == 1 || !*progress)
      *progress = std::make_unique<SearchProgress>(label, total, "",
                                                   std::numeric_limits<long>::max(), INFINITY,
                                                   false);
    (*progress)->Update(done, best);
  };
  h.on_run_progress = [](const std::string& label, double t, double duration, double d,
                         double E) {
    char extra[80];
    std::snprintf(extra, sizeof extra, "s  d* = %.3f m  E_A = %.0f J", d, E);
    ProgressLine(label + " t", static_cast<long>(t * 10) / 10,
                 static_cast<long>(std::ceil(duration)), extra);
  };
  h.on_counterexample = [out](const analysis::Counterexample& c, const std::string& file) {
    analysis::Counterexample cx = c;
    cx.version = reports::VersionString();
    reports::MakeDirectories(out + "/counterexamples");
    reports::WriteCounterexample(out + "/" + file, cx);
    return true;
  };
  h.on_experiment = [out, plots, provenance](const analysis::ExperimentResult& x) {
    reports::WriteExperimentRuns(x, out + "/experiments", provenance);
    std::vector<std::pair<std::string, std::string>> figures;
    if (!plots) return figures;
    reports::PlotExperimentTimeFigure(x, out + "/figures", provenance);
    reports::PlotExperimentZoneFigure(x, out + "/figures", provenance);
    const std::string n = std::to_string(x.spec.number);
    figures.push_back({"figures/" + x.spec.figure + "_" + x.spec.key + ".png",
                       "Experiment " + n + ": " + x.spec.title +
                           " — AP black, AP+ red; nominal dashed, applied solid"});
    figures.push_back({"figures/fig2_zones_" + x.spec.key + ".png",
                       "Experiment " + n +
                           ": both runs' paths in the d*-E_A plane over the AP+ zones"});
    return figures;
  };
  return h;
}

}  // namespace

std::string DefaultCertifyConfig() {
  return std::string(APVERIFY_SCENARIO_DIR) + "/certify/m545_ap_plus.yaml";
}

int RunCertify(const CertifyOptions& o) {
  if (o.plots && !reports::GnuplotAvailable())
    throw UsageError(
        "gnuplot not found on the PATH: the report's figures need it (Debian: apt-get install "
        "gnuplot-nox), or pass --no-plots");
  TaskPool pool;
  CertifySession s;
  s.command = "certify";
  s.config = ConfigPath(o.config);
  s.out = o.out;
  s.out_given = o.out_given;
  s.resume = o.resume;
  s.plots = o.plots;
  s.threads = o.threads;
  const reports::Provenance provenance = reports::CurrentProvenance();
  std::string out;
  std::optional<analysis::Evidence> run =
      RunCertifySession(pool, s, &out, [&](const std::string& folder) {
        if (o.plots) reports::MakeDirectories(folder + "/figures");
        return Hooks("certify", folder, o.plots, provenance);
      });
  if (!run) return pool.rank() == 0 ? kBadInput : kOk;
  analysis::Evidence& e = *run;
  const std::string evidence = out + "/evidence.json", junit = out + "/junit.xml",
                    report = out + "/report.html";
  if (o.plots && analysis::HasEnergyLaw(e.method)) {
    reports::PlotCertifiedZones(e, provenance, out + "/figures");
    e.figures.insert(e.figures.begin(),
                     {"figures/fig2_zones.png",
                      "Fig. 2 zones for the certified parameters, with the path of every run "
                      "that decides the verdict"});
  }
  // Rendered first, then written, each atomically, evidence.json last: a run
  // killed before the end leaves no evidence.json.
  const std::string junit_text = reports::EvidenceToJUnit(e);
  const std::string html = reports::EvidenceToHtml(e, provenance, out);
  const std::string json = reports::EvidenceToJson(e, provenance).dump(2) + "\n";
  reports::WriteFileAtomically(junit, junit_text);
  reports::WriteFileAtomically(report, html);
  reports::WriteFileAtomically(evidence, json);
  FinishCertifySession(out);
  if (!o.print) {
    Log(std::string("certify: verdict: ") + (e.pass ? "PASS" : "FAIL") + " (" + out +
        "/report.html)");
    return e.pass ? kOk : kFailed;
  }
  if (o.json) std::cout << json;
  PrintVerdict(e);
  std::printf("wrote %s/report.html, %s/evidence.json and %s/junit.xml\n", out.c_str(),
              out.c_str(), out.c_str());
  return e.pass ? kOk : kFailed;
}

int RunCheck(const CheckOptions& o) {
  const std::string folder = o.resume.empty() ? o.out : o.resume;
  const std::string junit = o.junit.empty() ? folder + "/junit.xml" : o.junit;
  const std::filesystem::path junit_dir = std::filesystem::path(junit).parent_path();
  if (!o.junit.empty()) {
    reports::CheckOutputFolder(junit_dir.empty() ? "." : junit_dir.string(), "--junit's folder");
    if (std::filesystem::is_directory(o.junit))
      throw UsageError("--junit = " + o.junit + ": is a folder; it must name a file");
  }
  TaskPool pool;
  CertifySession s;
  s.command = "check";
  s.config = ConfigPath(o.config);
  s.out = o.out;
  s.out_given = o.out_given;
  s.resume = o.resume;
  s.junit = junit;
  s.plots = false;
  s.experiments = false;
  s.rate_sweep = false;
  const reports::Provenance provenance = reports::CurrentProvenance();
  std::string out;
  const std::optional<analysis::Evidence> run =
      RunCertifySession(pool, s, &out, [&](const std::string& f) {
        if (!o.junit.empty() && !junit_dir.empty()) reports::MakeDirectories(junit_dir.string());
        return Hooks("check", f, false, provenance);
      });
  if (!run) return pool.rank() == 0 ? kBadInput : kOk;
  const analysis::Evidence& e = *run;
  reports::WriteFileAtomically(junit, reports::EvidenceToJUnit(e));
  reports::WriteFileAtomically(out + "/evidence.json",
                               reports::EvidenceToJson(e, provenance).dump(2) + "\n");
  FinishCertifySession(out);
  PrintVerdict(e);
  std::printf("wrote %s and %s/evidence.json\n", junit.c_str(), out.c_str());
  return e.pass ? kOk : kFailed;
}

}  // namespace apverify::verifier
