// report.html of `apverify tune`: the fit, its reach, its sensitivities, the
// trade-off between reach and margin, the falsification and the provenance,
// on the page skeleton certify's report uses (reports/html_page.h).
#include <algorithm>
#include <cmath>

#include "model/file_hash.h"
#include "model/number_format.h"
#include "reports/html.h"
#include "reports/html_page.h"
#include "reports/tune_outputs.h"

namespace apverify::reports {
namespace {

using analysis::Metric;
using analysis::TradeoffPoint;

std::string Sig(double x, int digits = 4) { return model::FormatSignificant(x, digits); }
HtmlCell Num(const std::string& text, const std::string& cls = "num") { return TextCell(text, cls); }
std::string Code(const std::string& text) { return "<code>" + EscapeXml(text) + "</code>"; }

void Parameters(const analysis::TuneConfig& c, const analysis::TuneRunResult& r, HtmlPage* page) {
  const analysis::TuningProblem& problem = c.problem;
  page->Section("parameters", "Parameters: start, fit, bounds");
  HtmlTable t;
  t.id = "parameter-table";
  t.header = {"parameter", "start", "fitted", "lower", "upper", "limits it sits on at the fit"};
  const auto limits = analysis::FindBindingLimits(problem, r.fit.fitted);
  for (size_t i = 0; i < problem.free.size(); ++i) {
    const analysis::FreeParam& f = problem.free[i];
    std::string on;
    for (const std::string& l : limits[i]) on += (on.empty() ? "" : "; ") + l;
    t.rows.push_back({TextCell(analysis::ToString(f.param)),
                      Num(Sig(GetParam(problem.initial, f.param), 6)),
                      Num(Sig(GetParam(r.fit.fitted, f.param), 6)), Num(Sig(f.lower, 6)),
                      Num(Sig(f.upper, 6)), TextCell(on.empty() ? "interior" : on)});
  }
  page->Table(t);
  const analysis::ApPlusParams& s = r.fit.start;
  const analysis::ApPlusParams& f = r.fit.fitted;
  const auto row = [](const std::string& rule, double start, double fit, double bound_fit) {
    const bool binds = std::abs(fit - bound_fit) <= 1e-7 * std::max(1.0, std::abs(bound_fit));
    return std::vector<HtmlCell>{TextCell(rule), Num(Sig(start, 6)), Num(Sig(fit, 6)),
                                 Num(Sig(bound_fit, 6)),
                                 TextCell(binds ? "binds" : "slack", binds ? "fail" : "")};
  };
  HtmlTable pre;
  pre.id = "preconditions";
  pre.header = {"precondition of the guarantee", "start", "fit", "its bound at the fit", ""};
  pre.rows = {row("E_A_max <= V_c_hat - energy_margin (eqs. 11, 14, 19)", s.E_A_max, f.E_A_max,
                  f.VcHat() - problem.energy_margin),
              row("E_A_trans <= E_A_max - energy_gap", s.E_A_trans, f.E_A_trans,
                  f.E_A_max - problem.energy_gap),
              row("d_end <= d_start - distance_gap (eq. 23)", s.d_end, f.d_end,
                  f.d_start - problem.distance_gap)};
  page->Table(pre);
  page->Paragraph(
      "V_c_hat = alpha d0 = " + Sig(f.VcHat(), 6) + " J. The energy margin (" +
      Sig(problem.energy_margin, 6) +
      " J, <code>constraints.energy_margin</code>) is the config's: a derived sampled-data bound "
      "at the control rate does not exist yet; the trade-off below shows what each joule of it "
      "costs and buys. Statically the robot may go where d* &gt; max(d_end, d0 − E_A,trans / "
      "alpha): " + Sig(analysis::RequiredDistance(s)) + " m at the start, " +
      Sig(analysis::RequiredDistance(f)) + " m at the fit.");
}

void Metrics(const analysis::TuneConfig& c, const analysis::TuneRunResult& r, HtmlPage* page) {
  page->Section("metrics", "Metrics before and after");
  HtmlTable t;
  t.id = "metrics-table";
  t.header = {"metric", "objective (target, weight)", "start", "fit", "smooth start",
              "smooth fit"};
  for (int i = 0; i < analysis::kNumMetrics; ++i) {
    const auto m = static_cast<Metric>(i);
    if (std::isnan(r.before.Hard(m))) continue;
    std::string objective = "measured";
    for (const auto& o : c.problem.objectives)
      if (o.metric == m) objective = Sig(o.target) + ", " + Sig(o.weight);
    const std::string unit = m == Metric::kTrackingLag ? " s" : "";
    t.rows.push_back({TextCell(analysis::ToString(m)), TextCell(objective),
                      Num(Sig(r.before.Hard(m)) + unit), Num(Sig(r.after.Hard(m)) + unit),
                      Num(Sig(r.before.Smooth(m))), Num(Sig(r.after.Smooth(m)))});
  }
  page->Table(t);
  page->Paragraph(std::to_string(c.samples) + " configurations, " + std::to_string(r.voxels) +
                  " occupied voxels of " + model::FormatNumber(c.voxel) + " m; " +
                  std::to_string(c.paths.size()) + " reference path(s), " +
                  std::to_string(c.targets.size()) + " target(s), " +
                  std::to_string(c.lags.size()) + " lag case(s) (on " +
                  EscapeXml(analysis::PlantName(c.plant)) + ").");
}

void Reach(const TuneOutputs& w, const std::string& out, HtmlPage* page) {
  page->Section("reach", "Where reach was gained");
  if (!w.reach_figure.empty())
    page->Figure(out, w.reach_figure,
                 "Where the tracked point is reachable statically: a voxel is reachable if one of "
                 "its configurations has d* > max(d_end, d0 - E_A,trans/alpha); each square is a "
                 "column of voxels seen from the side (x-z) or from above (x-y): light green if "
                 "all its voxels are reachable, grey if one is not, dark green if the fit gained "
                 "one. Start left, fit right");
  if (!w.speed_figure.empty())
    page->Figure(out, w.speed_figure,
                 "Speed budget E_A,trans - V_A along the reference paths against the task's "
                 "kinetic energy T");
  if (!w.sweep_figure.empty()) {
    const std::string file = w.sweep_figure.substr(w.sweep_figure.find_last_of('/') + 1);
    page->Figure(out, file, "The main metric against the plotted parameter, the others at the fit");
  }
  if (w.reach_figure.empty() && w.speed_figure.empty())
    page->Paragraph("No figures (run without --no-plots, with gnuplot installed).");
}

void Sensitivities(const analysis::TuneConfig& c, const analysis::TuneResult& fit,
                   HtmlPage* page) {
  page->Section("sensitivities", "Sensitivities at the fit (the Jacobian Ceres used)");
  HtmlTable t;
  t.id = "sensitivities";
  t.header = {"residual", "value"};
  for (const auto& f : c.problem.free) {
    const std::string p = analysis::ToString(f.param);
    t.header.push_back("∂r/∂s(" + p + ")");
    t.header.push_back("∂r/∂" + p + " [1/unit]");
  }
  const std::vector<std::string> names = analysis::ResidualNames(c.problem);
  for (Eigen::Index row = 0; row < fit.jacobian.rows(); ++row) {
    std::vector<HtmlCell> cells = {
        TextCell(row < static_cast<Eigen::Index>(names.size()) ? names[row] : "?"),
        Num(row < fit.residuals.size() ? Sig(fit.residuals[row]) : "–")};
    for (Eigen::Index i = 0; i < fit.jacobian.cols(); ++i) {
      const double scale = fit.fraction_scale[static_cast<size_t>(i)];
      cells.push_back(Num(Sig(fit.jacobian(row, i))));
      cells.push_back(Num(scale > 0 ? Sig(fit.jacobian(row, i) / scale) : "–"));
    }
    t.rows.push_back(cells);
  }
  page->Table(t);
  std::string scales;
  for (size_t i = 0; i < c.problem.free.size(); ++i)
    scales += std::string(i ? ", " : "") + analysis::ToString(c.problem.free[i].param) + " " +
              Sig(fit.fraction_scale[i], 6);
  page->Paragraph(
      "Residuals weight × (smooth metric − target), then prior_weight × (p − p_start)/p_start. "
      "Ceres's variables are the fractions s in [0, 1] that place each parameter in the interval "
      "the boxes and the preconditions leave it; ∂r/∂s is the difference over the fit's own "
      "stencil (central, one-sided at a face; step " +
      Sig(c.problem.static_fd_step) + " of the interval for the closed-form metrics, " +
      Sig(c.problem.fd_step) + " where a simulation is involved). ∂r/∂p divides by the "
      "interval's width at the fit (the others' fractions held): " + EscapeXml(scales) + ".");
}

void Ceres(const analysis::TuneRunResult& r, HtmlPage* page) {
  page->Section("ceres", "The Ceres fit");
  page->KeyValueTable({{"termination", r.fit.termination},
                       {"iterations", std::to_string(r.fit.iterations)},
                       {"metric evaluations", std::to_string(r.fit.evaluations)},
                       {"simulations of the fit", std::to_string(r.fit_simulations) + " (+" +
                                                      std::to_string(r.fit_cache_hits) +
                                                      " from the cache)"},
                       {"cost", Sig(r.fit.initial_cost) + " → " + Sig(r.fit.final_cost)},
                       {"wall time", model::FormatFixed(r.fit_s, 2) + " s"}},
                      "ceres-table");
  page->Pre(r.fit.full_report);
}

HtmlCell MarginCell(const TradeoffPoint& p) {
  return Num(Sig(p.margin.margin, 6) + (p.chosen() ? " (chosen)" : ""),
             p.chosen() ? "num pass" : "num");
}

void Tradeoff(const analysis::TuneConfig& c, const analysis::TuneRunResult& r,
              const TuneOutputs& w, const std::string& out, HtmlPage* page) {
  const analysis::TradeoffResult& t = r.tradeoff;
  if (t.points.empty()) return;
  page->Section("tradeoff", "Trade-off: reach against energy margin and robustness");
  HtmlTable fits;
  fits.id = "tradeoff-fits";
  fits.header = {"margin [J]", "E_A_max [J]", "E_A_trans [J]", "d_end [m]", "Ceres"};
  std::vector<Metric> shown;
  for (int i = 0; i < analysis::kNumMetrics; ++i)
    if (!std::isnan(t.points.front().metrics.Hard(static_cast<Metric>(i))))
      shown.push_back(static_cast<Metric>(i));
  for (Metric m : shown)
    fits.header.push_back(std::string(analysis::ToString(m)) +
                          (m == Metric::kTrackingLag ? " [s]" : ""));
  for (const TradeoffPoint& p : t.points) {
    std::vector<HtmlCell> row = {
        MarginCell(p), Num(Sig(p.fit.fitted.E_A_max, 6)), Num(Sig(p.fit.fitted.E_A_trans, 6)),
        Num(Sig(p.fit.fitted.d_end, 4)),
        TextCell(std::to_string(p.fit.iterations) + " it." + (p.fit.converged ? "" : ", not converged"),
                 p.fit.usable ? "" : "fail", p.fit.termination)};
    for (Metric m : shown) row.push_back(Num(Sig(p.metrics.Hard(m))));
    fits.rows.push_back(row);
  }
  page->Table(fits);

  HtmlTable rob;
  rob.id = "tradeoff-table";
  rob.compact = true;
  rob.header = {"margin [J]", "best rho", "violation", "95% upper bound"};
  const std::vector<analysis::TradeoffRate>& rates = t.points.front().rates;
  for (const auto& q : rates) rob.header.push_back("rho at " + model::FormatFixed(q.rate, 0) + " Hz");
  rob.header.push_back("search boundary (effort per rate)");
  rob.header.push_back("precondition margin V_c_hat - peak [J]");
  for (const TradeoffPoint& p : t.points) {
    const analysis::FalsifierResult& f = p.falsification;
    std::vector<HtmlCell> row = {
        MarginCell(p), Num(Sig(f.best.robustness.rho)),
        f.falsified ? TextCell(std::string("VIOLATION (") + analysis::ToString(f.classification) + ")",
                               "fail violation")
                    : TextCell("none found", "pass"),
        Num(Sig(f.violation_probability_upper))};
    for (const auto& q : p.rates)
      row.push_back(Num(Sig(q.best_rho) + (q.falsified ? " ✗" : q.unresolved ? " ?" : ""),
                        q.falsified || q.unresolved ? "num fail" : "num"));
    row.push_back(TextCell(analysis::SearchBoundary(p)));
    row.push_back(Num(std::isfinite(p.precondition_peak)
                          ? Sig(p.fit.fitted.VcHat() - p.precondition_peak)
                          : std::string("-")));
    rob.rows.push_back(row);
  }
  page->Table(rob);
  page->Paragraph(
      "Each row is the fit of the config's problem with E_A_max ≤ V_c_hat − margin, its metrics, "
      "and a falsification of its parameters on " + Code(c.falsify.scenario_path) + " (" +
      EscapeXml(analysis::ToString(c.falsify.options.optimizer)) + ", " +
      std::to_string(t.falsify_budget) + " simulations, seed " + std::to_string(t.falsify_seed) +
      ", the same inputs at every point). At each rate of the list (the scenario's own "
      "included) certify's rate search runs " + std::to_string(c.tradeoff.rate_runs) +
      " independent runs of " + std::to_string(t.falsify_budget) + " simulations, each violation "
      "replayed before it counts (✗: a violation that replays; ?: only violations that do not, "
      "unresolved). The search boundary is (the fastest violated rate, the slowest rate clean "
      "there and at every faster rate], with that effort: a search result, not a proof. The "
      "chosen point is the main fit (constraints.energy_margin). " + std::to_string(t.points.size()) +
      " points in " + std::to_string(t.threads) + " thread(s), " +
      model::FormatFixed(t.wall_s, 1) + " s.");
  if (!w.tradeoff_figure.empty())
    page->Figure(out, w.tradeoff_figure,
                 "Reach against the energy margin and against the falsifier's best rho; the "
                 "chosen point circled, points with a violation crossed in red");
}

void Falsification(const analysis::TuneConfig& c, const analysis::TuneRunResult& r,
                   const TuneOutputs& w, HtmlPage* page) {
  const analysis::FalsifierResult& f = r.falsification;
  const analysis::Robustness& b = f.best.robustness;
  page->Section("falsification", "Falsification of the fitted parameters");
  HtmlTable t;
  t.id = "falsification-table";
  t.header = {"scenario", "plant", "optimizer", "seed", "simulations", "best rho",
              "energy margin", "distance margin", "classification",
              "violation probability (95% upper)"};
  t.rows.push_back({PathCell(c.falsify.scenario_path),
                    TextCell(analysis::ToString(r.falsify_scenario.integrator.type)),
                    TextCell(analysis::ToString(c.falsify.options.optimizer)),
                    Num(std::to_string(c.falsify.options.seed)),
                    Num(std::to_string(f.simulations) + "/" +
                        std::to_string(c.falsify.options.budget)),
                    Num(Sig(b.rho)), Num(Sig(b.energy_margin)), Num(Sig(b.distance_margin)),
                    TextCell(analysis::ToString(f.classification), f.falsified ? "fail" : "pass"),
                    Num(Sig(f.violation_probability_upper))});
  page->Table(t);
  page->Paragraph("The upper bound is the one-sided Clopper-Pearson 95% bound on the probability "
                  "that a uniformly drawn input violates the property, from the " +
                  std::to_string(f.uniform_samples) + " uniformly sampled runs." +
                  (w.counterexample.empty()
                       ? std::string()
                       : " Counterexample: " + Code(w.counterexample) + " (replay with " +
                             Code("apverify replay " + w.counterexample) + ")."));
}

std::vector<std::string> InputFiles(const analysis::TuneConfig& c, const std::string& config_file) {
  std::vector<std::string> files = {config_file, c.base_path, c.base.robot_path};
  for (const std::string& p : c.path_files) files.push_back(p);
  for (const auto& t : c.targets) files.push_back(t.scenario.source);
  for (const auto& l : c.lags) files.push_back(l.scenario.source);
  files.push_back(c.falsify.scenario_path);
  std::vector<std::string> unique;
  for (const std::string& f : files)
    if (!f.empty() && std::find(unique.begin(), unique.end(), f) == unique.end())
      unique.push_back(f);
  return unique;
}

}  // namespace

std::string TuneReportHtml(const analysis::TuneConfig& c, const std::string& config_file,
                           const analysis::TuneRunResult& r, const TuneOutputs& w,
                           const std::string& out, const Provenance& provenance) {
  const bool pass = r.held && r.fit.usable && w.certify_verdict != "fail";
  HtmlPage page("apverify tune: " + c.name + " — " + (pass ? "HELD" : "FAIL"),
                "apverify tune: " + c.name);
  std::string picked;
  for (const auto& f : c.problem.free)
    picked += std::string(picked.empty() ? "" : ", ") + analysis::ToString(f.param);
  const char* label = !r.fit.usable ? "NO USABLE FIT"
                      : !r.held      ? "VIOLATED"
                      : w.certify_verdict == "fail" ? "HELD, NOT CERTIFIED"
                                                    : "HELD";
  page.Verdict(pass, "Fitted parameters:", label,
               EscapeXml(picked) + " fitted in " + std::to_string(r.fit.iterations) +
                   " iterations (" + EscapeXml(r.fit.termination.substr(0, r.fit.termination.find(':'))) +
                   "); the falsifier " +
                   (r.held ? "found no violation" : "found a violation") + " in " +
                   std::to_string(r.falsification.simulations) + " simulations (best rho " +
                   Sig(r.falsification.best.robustness.rho) + ")" +
                   (w.certify_verdict.empty()
                        ? std::string(".")
                        : std::string("; certification of the chosen point: <a href=\"") +
                              EscapeXml(w.certify_report) + "\">" +
                              (w.certify_verdict == "pass" ? "PASS" : "FAIL") + "</a>."));
  HtmlRows nav = {{"parameters", "parameters"},   {"metrics", "metrics"},
                  {"reach", "reach"},             {"sensitivities", "sensitivities"},
                  {"ceres", "Ceres"},             {"tradeoff", "trade-off"},
                  {"falsification", "falsification"}, {"outputs", "outputs"},
                  {"provenance", "provenance"}};
  if (r.tradeoff.points.empty()) nav.erase(nav.begin() + 5);
  page.Nav(nav);
  std::string objectives;
  for (const auto& o : c.problem.objectives)
    objectives += std::string(objectives.empty() ? "" : ", ") + analysis::ToString(o.metric);
  page.Paragraph("Config " + Code(config_file) + ": AP+ on " + Code(c.base_path) +
                 ", objectives " + EscapeXml(objectives) + ", master seed " +
                 std::to_string(c.seed) + ".");
  Parameters(c, r, &page);
  Metrics(c, r, &page);
  Reach(w, out, &page);
  Sensitivities(c, r.fit, &page);
  Ceres(r, &page);
  Tradeoff(c, r, w, out, &page);
  Falsification(c, r, w, &page);

  page.Section("outputs", "Outputs and the next step");
  page.List({out + "/tune.json", out + "/fitted_scenario.yaml (apverify simulate)",
             out + "/fitted_falsify.yaml (apverify falsify)",
             w.fitted_certify ? out + "/fitted_certify.yaml (apverify certify)"
                              : std::string("no fitted_certify.yaml (no certification config "
                                            "of the tuned robot)"),
             out + "/ceres_summary.txt"});
  if (!w.certify_verdict.empty()) {
    const bool pass = w.certify_verdict == "pass";
    page.Paragraph(std::string("<span id=\"certify-verdict\" data-certify-verdict=\"") +
                   w.certify_verdict + "\">Certification of the chosen point: <strong>" +
                   (pass ? "PASS" : "FAIL") + "</strong></span> (" +
                   Code("apverify certify " + out + "/fitted_certify.yaml") + "): <a href=\"" +
                   EscapeXml(w.certify_report) +
                   "\">its report</a> has the runs, the invariants, the exact distance checks "
                   "and the control-rate search.");
  } else if (w.fitted_certify) {
    page.Paragraph("Not certified here (tune --no-certify). Certify the chosen point: " +
                   Code("apverify certify " + out + "/fitted_certify.yaml --out " + out +
                        "/certify") +
                   ".");
  }

  page.Section("provenance", "Provenance");
  const Provenance& p = provenance;
  const std::vector<std::string> files = InputFiles(c, config_file);
  HtmlRows rows = {{"tool", p.tool + " " + p.version},
                   {"git commit", p.git_commit},
                   {"seed", std::to_string(c.seed)},
                   {"inputs hash", model::HashFiles(files) + " (FNV-1a 64 of the files below)"}};
  for (const std::string& f : files) rows.push_back({"input " + f, model::HashFiles({f})});
  rows.push_back({"date (UTC)", p.date_utc});
  rows.push_back({"machine", p.machine});
  rows.push_back({"wall time",
                  model::FormatFixed(r.total_s, 1) + " s (setup " + model::FormatFixed(r.setup_s, 1) +
                      ", fit " + model::FormatFixed(r.fit_s, 1) + ", falsification " +
                      model::FormatFixed(r.falsify_s, 1) + ", trade-off " +
                      model::FormatFixed(r.tradeoff_s, 1) + ")"});
  page.KeyValueTable(rows, "provenance-table");
  page.Paragraph("Reproduce: " + Code("apverify tune " + config_file + " --out " + out) +
                 " with the same version.");
  return page.Finish();
}

}  // namespace apverify::reports
