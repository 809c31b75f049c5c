// apverify experiment: the three comparison experiments, AP against AP+, on
// the built-in M545 (traces, summary.json, a Markdown table and the plots).
#include <cstdio>
#include <iostream>

#include "analysis/simulation/experiments.h"
#include "reports/atomic_file.h"
#include "reports/experiment_outputs.h"
#include "reports/figures.h"
#include "reports/json_report.h"
#include "reports/plots.h"
#include "verifier/common.h"

#ifndef APVERIFY_SCENARIO_DIR
#define APVERIFY_SCENARIO_DIR "analysis/scenarios"
#endif

namespace apverify::verifier {

int RunExperimentCommand(const ExperimentCommandOptions& o) {
  std::vector<int> numbers;
  if (o.which == "all") numbers = {1, 2, 3};
  else if (o.which == "1" || o.which == "2" || o.which == "3") numbers = {o.which[0] - '0'};
  else throw UsageError("experiment = " + o.which + "; must be 1, 2, 3 or all");
  if (o.plots && !reports::GnuplotAvailable())
    throw UsageError("gnuplot not found on the PATH: the plots need it (Debian: apt-get install "
                     "gnuplot-nox), or pass --no-plots");
  const std::string scenario_dir = o.scenarios.empty() ? APVERIFY_SCENARIO_DIR : o.scenarios;
  reports::PrepareOutputFolder(o.out);
  const reports::Provenance prov = reports::CurrentProvenance();
  std::vector<analysis::ExperimentResult> results;
  for (int number : numbers) {
    const analysis::ExperimentSpec& spec = analysis::FindExperiment(number);
    analysis::ExperimentOptions opt;
    opt.duration = o.duration;
    opt.max_wall_s = o.max_wall_s;
    long last = -1;
    opt.on_tick = [&](analysis::Method m, const analysis::TraceRow& row) {
      if (static_cast<long>(row.t * 10) == last) return;
      last = static_cast<long>(row.t * 10);
      char extra[96];
      std::snprintf(extra, sizeof extra, " %s t = %.1f s  d* = %.3f m", analysis::ToString(m),
                    row.t, row.diag.d_star);
      ProgressLine(spec.key, number, static_cast<long>(numbers.back()), extra);
    };
    results.push_back(analysis::RunExperiment(spec, scenario_dir, opt));
    reports::WriteExperimentRuns(results.back(), o.out, prov);
    if (o.plots) {
      reports::PlotExperimentTimeFigure(results.back(), o.out, prov);
      reports::PlotExperimentZoneFigure(results.back(), o.out, prov);
    }
  }
  const auto summary = reports::ExperimentsSummaryJson(results, scenario_dir, prov);
  reports::WriteJson(o.out + "/summary.json", summary);
  const std::string table = "<!-- apverify experiment " + o.which + ", " +
                            reports::VersionString() + ", " + prov.date_utc +
                            "; Table 1 parameters for both methods -->\n" +
                            analysis::ExperimentTableMarkdown(results);
  reports::WriteFileAtomically(o.out + "/table.md", table);
  if (o.json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << table;
    std::printf("wrote %s/summary.json, %s/table.md, the traces (%s/expN/METHOD/)%s\n",
                o.out.c_str(), o.out.c_str(), o.out.c_str(),
                o.plots ? " and the plots (figN_expN.png, fig2_zones_expN.png)" : "");
  }
  bool ok = true;
  for (const auto& e : results) ok = ok && e.ap.result.completed && e.ap_plus.result.completed;
  return ok ? kOk : kFailed;
}

}  // namespace apverify::verifier
