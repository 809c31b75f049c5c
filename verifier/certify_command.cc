// apverify certify: the certification evidence (report.html, evidence.json,
// junit.xml) of a config; apverify check: the CI gate on the energy-bound
// invariant (the scenario suite and a budgeted falsification, JUnit output).
#include <cstdio>
#include <iostream>

#include "analysis/certify_config.h"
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
  CertificationOptions co;
  co.command = "certify";
  co.out = o.out;
  co.plots = o.plots;
  const reports::Evidence e = RunCertification(config, co);
  // Written last, each atomically: a killed run leaves the previous files or none.
  reports::WriteJson(o.out + "/evidence.json", reports::EvidenceToJson(e));
  reports::WriteFileAtomically(o.out + "/junit.xml", reports::EvidenceToJUnit(e));
  reports::WriteFileAtomically(o.out + "/report.html", reports::EvidenceToHtml(e, o.out));
  if (o.json) std::cout << reports::EvidenceToJson(e).dump(2) << "\n";
  PrintVerdict(e);
  std::printf("wrote %s/report.html, %s/evidence.json and %s/junit.xml\n", o.out.c_str(),
              o.out.c_str(), o.out.c_str());
  return e.pass ? kOk : kFailed;
}

int RunCheck(const CheckOptions& o) {
  const analysis::CertifyConfig config = analysis::LoadCertifyConfig(ConfigPath(o.config));
  reports::MakeDirectories(o.out);
  CertificationOptions co;
  co.command = "check";
  co.out = o.out;
  co.experiments = false;
  co.rate_sweep = false;
  co.plots = false;
  const reports::Evidence e = RunCertification(config, co);
  const std::string junit = o.junit.empty() ? o.out + "/junit.xml" : o.junit;
  reports::WriteJson(o.out + "/evidence.json", reports::EvidenceToJson(e));
  reports::WriteFileAtomically(junit, reports::EvidenceToJUnit(e));
  PrintVerdict(e);
  std::printf("wrote %s and %s/evidence.json\n", junit.c_str(), o.out.c_str());
  return e.pass ? kOk : kFailed;
}

}  // namespace apverify::verifier
