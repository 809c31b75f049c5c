#pragma once
/// @file
/// What `apverify tune` writes: tune.json, the fitted scenario, falsification
/// and certification configs, Ceres's summary, the sweep figure and, if the
/// fitted parameters were falsified, the counterexample; and its console
/// summary.

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/tuning/tune_config.h"
#include "analysis/tuning/tune_run.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// Where the outputs went (empty: not written).
struct TuneOutputs {
  std::string counterexample;   ///< OUT/counterexample.json
  std::string sweep_figure;     ///< OUT/sweep_PARAM.png
  /// Relative to OUT: figures/reach_map.png, figures/speed_budget.png,
  /// figures/tradeoff.png.
  std::string reach_figure, speed_figure, tradeoff_figure;
  bool fitted_certify{false};   ///< OUT/fitted_certify.yaml written
  /// The certification of the chosen point (tune runs it on
  /// fitted_certify.yaml into OUT/certify unless told not to): "pass",
  /// "fail", or "" when it did not run.
  std::string certify_verdict;
  std::string certify_report;   ///< relative to OUT: certify/report.html
};

/// Writes every output into `out` but tune.json and report.html.
/// `certify_config` is the certification config the fitted one derives from
/// (its method replaced by the fitted parameters; it must run the tuned
/// robot), or "" for none; `plots` asks for the figures (gnuplot; skipped
/// with a warning if it is missing).
TuneOutputs WriteTuneOutputs(const analysis::TuneConfig& config, const std::string& config_file,
                             const analysis::TuneRunResult& result, const std::string& out,
                             const std::string& certify_config, bool plots);
/// tune.json.
nlohmann::json TuneJson(const analysis::TuneConfig& config, const std::string& config_file,
                        const analysis::TuneRunResult& result, const TuneOutputs& outputs,
                        const std::string& out, const Provenance& provenance);
/// report.html: one self-contained page (reports/html_page.h) with the
/// figures of `outputs` embedded.
std::string TuneReportHtml(const analysis::TuneConfig& config, const std::string& config_file,
                           const analysis::TuneRunResult& result, const TuneOutputs& outputs,
                           const std::string& out, const Provenance& provenance);
/// The console summary.
std::string TuneSummaryText(const analysis::TuneConfig& config,
                            const analysis::TuneRunResult& result, const TuneOutputs& outputs,
                            const std::string& out);

}  // namespace apverify::reports
