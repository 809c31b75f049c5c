// apverify tune: fits AP+ parameters to reachability targets (Ceres) and
// checks the fitted parameters with a falsification run.
#include <cstdio>
#include <iostream>

#include "analysis/tuning/tune_config.h"
#include "analysis/tuning/tune_run.h"
#include "reports/atomic_file.h"
#include "reports/json_report.h"
#include "reports/tune_outputs.h"
#include "verifier/common.h"

namespace apverify::verifier {

int RunTune(const TuneOptions& o) {
  const analysis::TuneConfig c = analysis::LoadTuneConfig(o.config);
  reports::PrepareOutputFolder(o.out);
  std::string picked;
  for (const auto& f : c.problem.free)
    picked += std::string(picked.empty() ? "" : ", ") + analysis::ToString(f.param);
  Log("tune " + c.name + ": fitting " + picked + " on " + c.base_path + " (seed " +
      std::to_string(c.seed) + ")");
  analysis::TuneRunHooks hooks;
  hooks.on_stage = Log;
  const analysis::TuneRunResult r = analysis::RunTuning(c, hooks);
  const reports::TuneOutputs w =
      reports::WriteTuneOutputs(c, o.config, r, o.out, DefaultCertifyConfig(), o.plots);
  const reports::Provenance provenance = reports::CurrentProvenance();
  reports::WriteFileAtomically(o.out + "/report.html",
                               reports::TuneReportHtml(c, o.config, r, w, o.out, provenance));
  const auto j = reports::TuneJson(c, o.config, r, w, o.out, provenance);
  reports::WriteJson(o.out + "/tune.json", j);
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << reports::TuneSummaryText(c, r, w, o.out);
  return r.held && r.fit.usable ? kOk : kFailed;
}

}  // namespace apverify::verifier
