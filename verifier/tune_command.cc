// apverify tune: fits AP+ parameters to reachability targets (Ceres) and
// checks the fitted parameters with a falsification run.
#include <cstdio>
#include <iostream>

#include "analysis/certification/certify_config.h"
#include "analysis/tuning/tune_config.h"
#include "analysis/tuning/tune_run.h"
#include "model/robot_block.h"
#include "reports/atomic_file.h"
#include "reports/json_report.h"
#include "reports/tune_outputs.h"
#include "verifier/common.h"

namespace apverify::verifier {

namespace {

// The certification config the fitted one derives from: the one given, or
// the shipped default for the built-in M545; "" (with a note) when there is
// none of the tuned robot. @throws model::InputError for a given config that
// runs another robot.
std::string CertifyTemplate(const TuneOptions& o, const analysis::TuneConfig& c) {
  const std::string path = o.certify_config.empty() ? DefaultCertifyConfig() : o.certify_config;
  const analysis::CertifyConfig t = analysis::LoadCertifyConfig(path);
  if (model::SameRobotSource(t.robot_source, c.base.robot_source)) return path;
  const std::string why = "the certification config " + path + " runs the robot " +
                          model::DescribeRobotSource(t.robot_source) + ", the tuned one is " +
                          model::DescribeRobotSource(c.base.robot_source);
  if (!o.certify_config.empty())
    throw model::InputError({"--certify-config = " + o.certify_config + ": " + why});
  Log("tune: note: no fitted_certify.yaml: " + why + " (give --certify-config FILE)");
  return "";
}

}  // namespace

int RunTune(const TuneOptions& o) {
  const analysis::TuneConfig c = analysis::LoadTuneConfig(o.config);
  const std::string certify_template = CertifyTemplate(o, c);
  reports::PrepareOutputFolder(o.out);
  std::string picked;
  for (const auto& f : c.problem.free)
    picked += std::string(picked.empty() ? "" : ", ") + analysis::ToString(f.param);
  Log("tune " + c.name + ": fitting " + picked + " on " + c.base_path + " (seed " +
      std::to_string(c.seed) + ")");
  analysis::TuneRunHooks hooks;
  hooks.on_stage = Log;
  const analysis::TuneRunResult r = analysis::RunTuning(c, hooks);
  reports::TuneOutputs w =
      reports::WriteTuneOutputs(c, o.config, r, o.out, certify_template, o.plots);
  if (w.fitted_certify && o.certify && r.fit.usable) {
    Log("tune: certifying the chosen point (" + o.out + "/fitted_certify.yaml) into " + o.out +
        "/certify");
    CertifyOptions co;
    co.config = o.out + "/fitted_certify.yaml";
    co.out = o.out + "/certify";
    co.plots = o.plots;
    co.print = false;
    w.certify_verdict = RunCertify(co) == kOk ? "pass" : "fail";
    w.certify_report = "certify/report.html";
  }
  const reports::Provenance provenance = reports::CurrentProvenance();
  reports::WriteFileAtomically(o.out + "/report.html",
                               reports::TuneReportHtml(c, o.config, r, w, o.out, provenance));
  const auto j = reports::TuneJson(c, o.config, r, w, o.out, provenance);
  reports::WriteJson(o.out + "/tune.json", j);
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << reports::TuneSummaryText(c, r, w, o.out);
  return r.held && r.fit.usable && w.certify_verdict != "fail" ? kOk : kFailed;
}

}  // namespace apverify::verifier
