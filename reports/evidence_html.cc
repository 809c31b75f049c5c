#include <cmath>
#include <sstream>

#include "model/number_format.h"
#include "reports/evidence.h"
#include "reports/html.h"
#include "reports/json_report.h"

namespace apverify::reports {
namespace {

using analysis::Evidence;
using analysis::FalsificationEvidence;
using analysis::RateEvidence;
using analysis::RunEvidence;
using analysis::Verdict;
using nlohmann::json;

std::string Fixed(double x, int digits) { return model::FormatFixed(x, digits); }
std::string Sci(double x) { return model::FormatSignificant(x); }

std::string VerdictCell(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "<td class=\"pass\">pass</td>";
    case Verdict::kFail: return "<td class=\"fail\">FAIL</td>";
    default: return "<td class=\"na\">n/a</td>";
  }
}

}  // namespace

std::string EvidenceToHtml(const Evidence& e, const Provenance& provenance,
                           const std::string& dir) {
  const auto esc = EscapeXml;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<title>apverify " << esc(e.command) << ": " << esc(e.config_name) << " — "
    << (e.pass ? "PASS" : "FAIL") << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:1300px;margin:1.5em auto;padding:0 1em;color:#111}\n"
    << "h1{font-size:1.6em}h2{border-bottom:1px solid #bbb;margin-top:1.6em}\n"
    << "table{border-collapse:collapse;margin:.6em 0;font-size:.92em}\n"
    << "td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}\n"
    << "th{background:#f2f2f2}.pass{background:#d8f3d8}.fail{background:#f7c8c8;font-weight:bold}"
    << ".na{color:#777}\n#verdict{font-size:1.5em;padding:.6em 1em;border-radius:6px;margin:1em 0}\n"
    << "#verdict.pass{border:2px solid #2a7a2a}#verdict.fail{border:2px solid #a00}\n"
    << "figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}\n"
    << "code{background:#f4f4f4;padding:0 .2em}pre{background:#f4f4f4;padding:.5em;overflow-x:auto}\n"
    << "</style></head><body>\n";
  h << "<h1>apverify " << esc(e.command) << ": " << esc(e.config_name) << "</h1>\n";
  h << "<div id=\"verdict\" class=\"" << (e.pass ? "pass" : "fail") << "\" data-verdict=\""
    << (e.pass ? "pass" : "fail") << "\">Verdict: <strong>"
    << (e.pass ? "PASS" : "FAIL") << "</strong> — "
    << (e.pass ? "no invariant was violated on any run and the falsification found no violation "
                 "within its budget."
               : "see the reasons below.")
    << "</div>\n";
  if (!e.reasons.empty()) {
    h << "<h2>Reasons</h2><ul id=\"reasons\">\n";
    for (const auto& r : e.reasons) h << "<li>" << esc(r) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<nav>Contents: <a href=\"#robot\">robot</a> · <a href=\"#parameters\">parameters</a> · "
       "<a href=\"#invariants\">invariants</a> · <a href=\"#results\">results</a> · "
       "<a href=\"#figures\">figures</a> · <a href=\"#falsification\">falsification</a> · "
       "<a href=\"#rate-sweep\">control-rate sweep</a> · <a href=\"#provenance\">provenance</a></nav>\n";
  h << "<p>Method <strong>" << esc(analysis::ToString(e.method)) << "</strong> on the robot <strong>"
    << esc(e.robot.name) << "</strong>; config <code>" << esc(e.config_file)
    << "</code> (hash " << esc(e.config_hash) << "), master seed " << e.seed << ".</p>\n";

  // Robot.
  h << "<h2 id=\"robot\">Robot</h2>\n<p>" << esc(e.robot.file) << ": total mass " << Fixed(e.robot.total_mass, 0)
    << " kg, moving mass " << Fixed(e.robot.moving_mass, 0) << " kg, "
    << e.robot.collision_pairs << " collision pairs.</p>\n"
    << "<table><tr><th>dof</th><th>type</th><th>lower</th><th>upper</th><th>effort</th></tr>\n";
  for (const auto& d : e.robot.dofs)
    h << "<tr><td>" << esc(d.name) << "</td><td>" << esc(d.type) << "</td><td>"
      << Fixed(d.lower, 4) << "</td><td>" << Fixed(d.upper, 4) << "</td><td>" << Sci(d.effort)
      << "</td></tr>\n";
  h << "</table>\n";

  // Parameters.
  h << "<h2 id=\"parameters\">Parameters</h2>\n<table><tr><th>parameter</th><th>value</th></tr>\n";
  const json params = ParamsToJson(e.method, e.params);
  for (const auto& [k, v] : params.items())
    h << "<tr><td>" << esc(k) << "</td><td>" << esc(v.dump()) << "</td></tr>\n";
  h << "</table>\n";
  if (!e.warnings.empty()) {
    h << "<p" << (analysis::AnyUnsafe(e.warnings) ? " class=\"fail\"" : "")
      << ">Warnings of the parameters (UNSAFE ones break a precondition of the guarantee and "
         "fail the verdict; ABLATION ones deviate from the method and are noted):</p><ul>\n";
    for (const auto& w : e.warnings) h << "<li>" << esc(w.text) << "</li>\n";
    h << "</ul>\n";
  }

  // Invariants.
  h << "<h2 id=\"invariants\">Invariants checked, and how</h2>\n<table><tr><th>id</th><th>rule</th></tr>\n";
  if (!e.runs.empty())
    for (const auto& i : e.runs.front().invariants)
      h << "<tr><td>" << esc(i.id) << "</td><td>" << esc(i.rule) << "</td></tr>\n";
  h << "<tr><td>exact_distance</td><td>d* at each run's closest approach recomputed with the exact "
       "tier (CGAL, exact rational arithmetic): exact d* &gt; 0 and |fast − exact| ≤ "
    << Sci(e.tolerances.distance_agreement) << " m</td></tr>\n";
  h << "<tr><td>falsification</td><td>rho = min over t of min((V_c_hat − E_A)/V_c_hat, d*/d0), "
       "d* refined between samples; a run with rho ≤ 0 is a violation, classified as guarantee "
       "(forces feasible), assumption (actuators saturated) or numerical</td></tr>\n</table>\n"
    << "<p>Each run is a closed-loop simulation of the nominal controller, the safety module "
       "sampled with a zero-order hold, and the plant its scenario names (column integrator: Simbody's "
       "integrators, or the fast plant's eigen-*) with saturating actuators; every "
       "invariant is evaluated at every control tick. Tolerances: energy rise "
    << Sci(e.tolerances.energy_rise) << " × V_c_hat per tick, |f_o^L| ≤ "
    << Sci(e.tolerances.limited_nominal) << ".</p>\n";

  // Per-run results.
  h << "<h2 id=\"results\">Results per scenario</h2>\n<table><tr><th>group</th><th>run</th><th>method</th>"
       "<th>integrator</th>"
       "<th>min d* [m]</th><th>exact d* [m]</th><th>max E_A [J]</th><th>V_c_hat [J]</th>";
  const std::vector<std::string>& ids = analysis::InvariantIds();
  for (const auto& id : ids) {  // "energy_bound" -> "energy bound", so headers wrap
    std::string head = id;
    for (char& ch : head)
      if (ch == '_') ch = ' ';
    h << "<th>" << esc(head) << "</th>";
  }
  h << "<th>exact</th></tr>\n";
  for (const RunEvidence& r : e.runs) {
    h << "<tr><td>" << esc(r.group) << "</td><td>" << esc(r.name)
      << (r.counts ? "" : " <em>(comparison)</em>") << "</td><td>" << esc(analysis::ToString(r.method)) << "</td><td>"
      << esc(analysis::ToString(r.integrator)) << " " << Fixed(r.control_rate, 0) << " Hz</td><td>"
      << Fixed(r.min_distance, 4) << "</td><td>" << Fixed(r.exact.exact, 6) << "</td><td>"
      << Fixed(r.max_energy, 0) << "</td><td>" << Fixed(r.energy_bound, 0) << "</td>";
    for (const auto& id : ids) {
      Verdict v = Verdict::kNotApplicable;
      std::string title;
      for (const auto& i : r.invariants)
        if (i.id == id) v = i.verdict, title = i.detail;
      if (!r.counts && v == Verdict::kFail)
        h << "<td class=\"na\" title=\"" << esc(title) << "\">violated</td>";
      else
        h << VerdictCell(v).insert(3, " title=\"" + esc(title) + "\"");
    }
    h << VerdictCell(r.exact.verdict) << "</tr>\n";
  }
  h << "</table>\n<p>Comparison runs (the AP baseline of the experiments) are shown but do not "
       "decide the verdict. Hover a cell for its worst value.</p>\n";

  // Figures.
  if (!e.figures.empty()) {
    h << "<h2 id=\"figures\">Figures</h2>\n";
    if (!e.experiments_table.empty()) h << MarkdownTableToHtml(e.experiments_table);
    for (const auto& [file, caption] : e.figures) h << FigureHtml(dir, file, caption);
  }

  // Falsification.
  h << "<h2 id=\"falsification\">Falsification</h2>\n<table><tr><th>scenario</th><th>optimizer</th><th>run</th>"
       "<th>seed</th><th>simulations</th><th>best rho</th><th>energy margin</th>"
       "<th>distance margin</th><th>classification</th><th>uniform samples</th>"
       "<th>violation probability (95% upper)</th></tr>\n";
  for (const FalsificationEvidence& f : e.falsification)
    h << "<tr><td>" << esc(f.scenario) << "</td><td>" << esc(analysis::ToString(f.optimizer)) << "</td><td>" << f.run
      << "</td><td>" << f.seed << "</td><td>" << f.simulations << "/" << f.budget << "</td><td>"
      << Sci(f.best_rho) << "</td><td>" << Sci(f.energy_margin) << "</td><td>"
      << Sci(f.distance_margin) << "</td>"
      << (f.falsified ? "<td class=\"fail\">" : "<td class=\"pass\">") << esc(analysis::ToString(f.classification))
      << "</td><td>" << f.uniform_samples << "</td><td>" << Sci(f.violation_probability_upper)
      << "</td></tr>\n";
  h << "</table>\n<p>The upper bound is the one-sided Clopper-Pearson 95% bound on the probability "
       "that a uniformly drawn input violates the property, from the uniformly sampled runs.</p>\n";
  bool any = false;
  for (const FalsificationEvidence& f : e.falsification) {
    if (f.counterexample_file.empty()) continue;
    if (!any) h << "<h3>Counterexamples</h3>\n<ul id=\"counterexamples\">\n";
    any = true;
    h << "<li><code>" << esc(f.counterexample_file) << "</code> (" << esc(analysis::ToString(f.classification))
      << ", rho " << Sci(f.best_rho) << "): replay with <code>" << esc(f.replay_command)
      << "</code></li>\n";
  }
  if (any) h << "</ul>\n";

  // Rate sweep.
  if (!e.rate_sweep.empty()) {
    h << "<h2 id=\"rate-sweep\">Control-rate sweep</h2>\n<table><tr><th>rate [Hz]</th><th>simulations</th>"
         "<th>best rho</th><th>violation</th><th>95% upper bound</th></tr>\n";
    for (const RateEvidence& r : e.rate_sweep)
      h << "<tr><td>" << Fixed(r.rate, 0) << "</td><td>" << r.simulations << "</td><td>"
        << Sci(r.best_rho) << "</td>"
        << (r.falsified ? "<td class=\"fail\">" : "<td class=\"pass\">")
        << esc(r.falsified ? analysis::ToString(r.classification) : "none found") << "</td><td>"
        << Sci(r.violation_probability_upper) << "</td></tr>\n";
    h << "</table>\n<p id=\"slowest-rate\">Slowest rate with no violation found there or at any "
         "faster rate of the sweep: <strong>"
      << (std::isfinite(e.slowest_safe_rate) ? Fixed(e.slowest_safe_rate, 0) + " Hz" : "none")
      << "</strong> (the scenarios run at " << Fixed(e.configured_rate, 0) << " Hz).</p>\n";
  }

  // Provenance.
  const Provenance& p = provenance;
  h << "<h2 id=\"provenance\">Provenance</h2>\n<table>"
    << "<tr><td>tool</td><td>" << esc(p.tool) << " " << esc(p.version) << "</td></tr>"
    << "<tr><td>git commit</td><td>" << esc(p.git_commit) << "</td></tr>"
    << "<tr><td>seed</td><td>" << e.seed << "</td></tr>"
    << "<tr><td>config</td><td>" << esc(e.config_file) << "</td></tr>"
    << "<tr><td>config hash</td><td>" << esc(e.config_hash)
    << " (FNV-1a 64 of the config, its scenarios and the robot)</td></tr>"
    << "<tr><td>date (UTC)</td><td>" << esc(p.date_utc) << "</td></tr>"
    << "<tr><td>machine</td><td>" << esc(p.machine) << "</td></tr>"
    << "<tr><td>wall time</td><td>" << Fixed(e.wall_time_s, 1) << " s</td></tr></table>\n"
    << "<p>Reproduce: <code>apverify " << esc(e.command) << " " << esc(e.config_file)
    << "</code> with the same version.</p>\n";
  // Lets a headless browser confirm that every embedded figure decoded.
  h << "<script>\nwindow.addEventListener('load', function () {\n"
       "  var imgs = document.images, ok = 0;\n"
       "  for (var i = 0; i < imgs.length; ++i) if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok;\n"
       "  document.body.setAttribute('data-images-loaded', ok + '/' + imgs.length);\n"
       "});\n</script>\n</body></html>\n";
  return h.str();
}

}  // namespace apverify::reports
