// apverify certify: the certification evidence (report.html, evidence.json,
// junit.xml) of a config; apverify check: the CI gate on the energy-bound
// invariant (the scenario suite and a budgeted falsification, JUnit output).
#include <cstdio>
#include <filesystem>
#include <vector>
#include <iostream>

#include "analysis/certification/certify_config.h"
#include "reports/atomic_file.h"
#include "reports/evidence.h"
#include "reports/json_report.h"
#include "reports/plots.h"
#include "verifier/certification.h"
#include "verifier/commands.h"
#include "verifier/common.h"

#ifndef APVERIFY_SCENARIO_DIR
#define APVERIFY_SCENARIO_DIR "analysis/scenarios"
#endif

namespace apverify::verifier {
namespace {

std::string ConfigPath(const std::string& given) {
  return given.empty() ? DefaultCertifyConfig() : given;
}

void PrintVerdict(const reports::Evidence& e) {
  std::printf("verdict: %s (%s, %zu runs, %zu falsification runs, %.1f s)\n",
              e.pass ? "PASS" : "FAIL", e.config_name.c_str(), e.runs.size(),
              e.falsification.size(), e.wall_time_s);
  for (const auto& r : e.reasons) std::printf("  - %s\n", r.c_str());
  for (const auto& f : e.falsification)
    if (!f.counterexample_file.empty())
      std::printf("counterexample: %s\n  replay: %s\n", f.counterexample_file.c_str(),
                  f.replay_command.c_str());
}

// Removes what an earlier run left in OUT, so that a run that fails midway
// cannot leave an old verdict (or old counterexamples) behind.
void ClearOutputs(const std::string& out, const std::vector<std::string>& files) {
  std::error_code ec;
  for (const auto& f : files) std::filesystem::remove(f, ec);
  std::filesystem::remove_all(out + "/counterexamples", ec);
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
  const analysis::CertifyConfig config = analysis::LoadCertifyConfig(ConfigPath(o.config));
  reports::MakeDirectories(o.out);
  const std::string evidence = o.out + "/evidence.json", junit = o.out + "/junit.xml",
                    report = o.out + "/report.html";
  ClearOutputs(o.out, {evidence, junit, report});
  CertificationOptions co;
  co.command = "certify";
  co.out = o.out;
  co.plots = o.plots;
  const reports::Evidence e = RunCertification(config, co);
  // Rendered first, then written, each atomically, evidence.json last: a run
  // killed before the end leaves no evidence.json.
  const std::string junit_text = reports::EvidenceToJUnit(e);
  const std::string html = reports::EvidenceToHtml(e, o.out);
  const std::string json = reports::EvidenceToJson(e).dump(2) + "\n";
  reports::WriteFileAtomically(junit, junit_text);
  reports::WriteFileAtomically(report, html);
  reports::WriteFileAtomically(evidence, json);
  if (o.json) std::cout << json;
  PrintVerdict(e);
  std::printf("wrote %s/report.html, %s/evidence.json and %s/junit.xml\n", o.out.c_str(),
              o.out.c_str(), o.out.c_str());
  return e.pass ? kOk : kFailed;
}

int RunCheck(const CheckOptions& o) {
  const analysis::CertifyConfig config = analysis::LoadCertifyConfig(ConfigPath(o.config));
  reports::MakeDirectories(o.out);
  const std::string junit = o.junit.empty() ? o.out + "/junit.xml" : o.junit;
  const std::string evidence = o.out + "/evidence.json";
  ClearOutputs(o.out, {evidence, junit});
  CertificationOptions co;
  co.command = "check";
  co.out = o.out;
  co.experiments = false;
  co.rate_sweep = false;
  co.plots = false;
  const reports::Evidence e = RunCertification(config, co);
  reports::WriteFileAtomically(junit, reports::EvidenceToJUnit(e));
  reports::WriteFileAtomically(evidence, reports::EvidenceToJson(e).dump(2) + "\n");
  PrintVerdict(e);
  std::printf("wrote %s and %s/evidence.json\n", junit.c_str(), o.out.c_str());
  return e.pass ? kOk : kFailed;
}

}  // namespace apverify::verifier
