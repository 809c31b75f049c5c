#include <cmath>

#include "model/number_format.h"
#include "reports/evidence.h"
#include "reports/html.h"
#include "reports/html_page.h"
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
HtmlCell Num(const std::string& text) { return TextCell(text, "num"); }

HtmlCell VerdictCell(Verdict v, const std::string& title = "") {
  switch (v) {
    case Verdict::kPass: return TextCell("pass", "pass", title);
    case Verdict::kFail: return TextCell("FAIL", "fail", title);
    case Verdict::kNotExercised: return TextCell("not exercised", "na", title);
    case Verdict::kOutsidePremise: return TextCell("outside premise", "na", title);
    default: return TextCell("n/a", "na", title);
  }
}

void Robot(const Evidence& e, HtmlPage* page) {
  page->Section("robot", "Robot");
  page->Paragraph(
      EscapeXml(e.robot.name) + " from <code>" + EscapeXml(e.robot.file) + "</code>" +
      (e.robot.srdf.empty() ? "" : " with <code>" + EscapeXml(e.robot.srdf) + "</code>") +
      " (hash of its files " + EscapeXml(e.robot.hash) + "): total mass " +
      Fixed(e.robot.total_mass, 1) + " kg, moving mass " + Fixed(e.robot.moving_mass, 1) +
      " kg, " + std::to_string(e.robot.collision_pairs) + " collision pairs.");
  HtmlTable t;
  t.header = {"dof", "type", "lower", "upper", "effort"};
  for (const auto& d : e.robot.dofs)
    t.rows.push_back({TextCell(d.name), TextCell(d.type), Num(Fixed(d.lower, 4)),
                      Num(Fixed(d.upper, 4)), Num(Sci(d.effort))});
  page->Table(t);
}

void Parameters(const Evidence& e, HtmlPage* page) {
  page->Section("parameters", "Parameters");
  HtmlTable t;
  t.header = {"parameter", "value"};
  const json params = ParamsToJson(e.method, e.params);
  for (const auto& [k, v] : params.items())
    t.rows.push_back({TextCell(k), TextCell(v.dump())});
  page->Table(t);
  if (e.warnings.empty()) return;
  page->Paragraph("Warnings of the parameters (UNSAFE ones break a precondition of the guarantee "
                  "and fail the verdict; ABLATION ones deviate from the method and are noted):",
                  "", analysis::AnyUnsafe(e.warnings) ? "fail" : "");
  std::vector<std::string> items;
  for (const auto& w : e.warnings) items.push_back(w.text);
  page->List(items);
}

// Every claim with the word its evidence allows and what it rests on.
void Claims(const Evidence& e, HtmlPage* page) {
  const std::vector<Claim> claims = EvidenceClaims(e);
  if (claims.empty()) return;
  page->Section("claims", "Claims, and what each rests on");
  HtmlTable t;
  t.header = {"claim", "about", "label", "statement", "rests on"};
  for (const Claim& c : claims) {
    std::string basis;
    for (const ClaimBasis& b : c.rests_on)
      basis += (basis.empty() ? "" : "; ") + b.id + " (" + b.status + "): " + b.how;
    t.rows.push_back({TextCell(c.id), TextCell(c.subject),
                      TextCell(ClaimLabelText(c), c.holds ? (c.label == "not shown" ? "na" : "pass")
                                                          : "fail"),
                      TextCell(c.statement), TextCell(basis)});
  }
  page->Table(t);
}

// The sampled-data precondition: the enclosure's quantities as [largest
// sample, verified bound] and the bound at every rate the runs use.
void Precondition(const Evidence& e, HtmlPage* page) {
  if (!analysis::HasEnergyLaw(e.method)) return;
  page->Section("precondition", "Sampled-data precondition");
  page->Paragraph(EscapeXml(analysis::bounds::DescribeEnclosure(e.enclosure)) +
                  " (docs/sampled_data.md). Each quantity's supremum over the joint box lies in "
                  "[largest sample, verified bound]; the bound uses the verified one.");
  HtmlTable q;
  q.header = {"quantity", "largest sample", "verified bound", "bound / sample"};
  for (const auto& x : e.enclosure.quantities)
    q.rows.push_back({TextCell(x.name), Num(Sci(x.sampled)), Num(Sci(x.bound)),
                      Num(Fixed(x.sampled > 0 ? x.bound / x.sampled : NAN, 3))});
  page->Table(q);
  HtmlTable t;
  t.header = {"rate [Hz]", "used by", "peak of E_A [J]", "of it S4 [J]", "passes from [Hz]",
              "passes"};
  for (const auto& p : e.sampled_data_rates) {
    std::string users;
    for (const auto& u : p.used_by) users += (users.empty() ? "" : ", ") + u;
    t.rows.push_back({Num(Fixed(p.bound.rate, 0)), TextCell(users), Num(Fixed(p.peak, 1)),
                      Num(Fixed(p.accumulated_tolerance, 3)), Num(Fixed(p.bound.min_rate, 1)),
                      TextCell(p.passes ? "yes" : "NO", p.passes ? "pass" : "fail")});
  }
  page->Table(t);
}

void Invariants(const Evidence& e, HtmlPage* page) {
  page->Section("invariants", "Invariants checked, and how");
  HtmlTable t;
  t.header = {"id", "rule"};
  if (!e.runs.empty())
    for (const auto& i : e.runs.front().invariants) t.rows.push_back({TextCell(i.id), TextCell(i.rule)});
  t.rows.push_back({TextCell("exact_distance"),
                    TextCell("d* at each run's closest approach recomputed with the exact tier "
                             "(CGAL, exact rational arithmetic): exact d* > 0 and |fast − exact| ≤ " +
                             Sci(e.tolerances.distance_agreement) + " m")});
  t.rows.push_back({TextCell("continuous_distance_bound"),
                    TextCell("a lower bound of d* over each run's whole horizon, between the "
                             "ticks too (docs/distance_bound.md): positive, or refined along the "
                             "re-integrated trajectory until positive, a violation, or its "
                             "budget spent (then \"sampled only\")")});
  t.rows.push_back({TextCell("falsification"),
                    TextCell("rho = min over t of min((V_c_hat − E_A)/V_c_hat, d*/d0), d* refined "
                             "between samples; a run with rho ≤ 0 is a violation, classified as "
                             "guarantee (forces feasible), assumption (actuators saturated) or "
                             "numerical")});
  page->Table(t);
  page->Paragraph(
      "Each run is a closed-loop simulation of the nominal controller, the safety module sampled "
      "with a zero-order hold, and the plant its scenario names (column integrator: Simbody's "
      "integrators, or the fast plant's eigen-*) with saturating actuators; every invariant is "
      "evaluated at every control tick. Tolerances: energy rise above E_A,max per period derived "
      "from the integrator's error (its accuracy and steps, docs/certification.md; " +
      Sci(e.tolerances.energy_rise) + " × V_c_hat per tick for an integrator without error "
      "control), |f_o^L| ≤ " +
      Sci(e.tolerances.limited_nominal) + ".");
}

// d* between the ticks: the continuous-time bound per run, beside the
// sampled minimum (docs/distance_bound.md).
void DistanceBounds(const Evidence& e, HtmlPage* page) {
  page->Subsection("d* between the control ticks");
  HtmlTable t;
  t.compact = true;
  t.header = {"run", "sampled min d* [m]", "bound, ticks only [m]", "bound [m]",
              "intervals refined", "samples", "what it shows"};
  for (const RunEvidence& r : e.runs) {
    const bool bounded = DistanceBounded(r);
    const bool violation = r.distance_bound_status == analysis::DistanceBoundStatus::kViolation;
    t.rows.push_back(
        {{EscapeXml(r.name) + (r.counts ? "" : " <em>(comparison)</em>"), "", ""},
         Num(Fixed(r.sampled_min_distance, 4)), Num(Fixed(r.distance_bound_ticks, 4)),
         Num(Fixed(r.distance_bound, 4)),
         Num(std::to_string(r.bound_refined_intervals) + "/" + std::to_string(r.bound_intervals)),
         Num(std::to_string(r.bound_refine_samples)),
         TextCell(DistanceClaim(r), violation ? "fail" : bounded ? "pass" : "na")});
  }
  page->Table(t);
  page->Paragraph(
      "Between two ticks d* falls no faster than the largest relative speed of the closest "
      "bodies' points (joint speeds bounded from the integrator's states at both ends and the "
      "accelerations, times each body's reach from each joint axis); where that bound falls to "
      "≤ 0 while the samples are positive, the interval is re-integrated from the integrator's "
      "state under the held command and sampled more densely, within a budget of " +
      std::to_string(e.tolerances.distance_bound.refine_budget) +
      " samples per run (acceleration margin κ = " +
      Sci(e.tolerances.distance_bound.acceleration_margin) +
      "). The derivation and its assumptions: docs/distance_bound.md. \"Sampled only\" is all "
      "a run shows where the bound is not positive.");
}

void Results(const Evidence& e, HtmlPage* page) {
  page->Section("results", "Results per scenario");
  HtmlTable t;
  t.compact = true;
  t.header = {"group", "run", "method", "integrator", "min d* [m]", "exact d* [m]", "max E_A [J]",
              "V_c_hat [J]"};
  const std::vector<std::string>& ids = analysis::InvariantIds();
  for (std::string head : ids) {  // "energy_bound" -> "energy bound", so headers wrap
    for (char& ch : head)
      if (ch == '_') ch = ' ';
    t.header.push_back(head);
  }
  t.header.push_back("exact");
  for (const RunEvidence& r : e.runs) {
    std::vector<HtmlCell> row = {
        TextCell(r.group),
        {EscapeXml(r.name) + (r.counts ? "" : " <em>(comparison)</em>"), "", ""},
        TextCell(analysis::ToString(r.method)),
        TextCell(std::string(analysis::ToString(r.integrator)) + " " + Fixed(r.control_rate, 0) +
                 " Hz"),
        Num(Fixed(r.min_distance, 4)), Num(Fixed(r.exact.exact, 6)), Num(Fixed(r.max_energy, 0)),
        Num(Fixed(r.energy_bound, 0))};
    for (const auto& id : ids) {
      Verdict v = Verdict::kNotApplicable;
      std::string title;
      for (const auto& i : r.invariants)
        if (i.id == id) v = i.verdict, title = i.detail;
      row.push_back(!r.counts && v == Verdict::kFail ? TextCell("violated", "na", title)
                                                     : VerdictCell(v, title));
    }
    row.push_back(VerdictCell(r.exact.verdict));
    t.rows.push_back(row);
  }
  page->Table(t);
  page->Paragraph("Comparison runs (the AP baseline of the experiments) are shown but do not "
                  "decide the verdict. Hover a cell for its worst value.");
  DistanceBounds(e, page);
}

void Falsification(const Evidence& e, HtmlPage* page) {
  page->Section("falsification", "Falsification");
  HtmlTable t;
  t.compact = true;
  t.header = {"scenario",        "optimizer",      "run",
              "seed",            "simulations",    "best rho",
              "energy margin",   "distance margin", "classification",
              "uniform samples", "violation probability (95% upper)"};
  for (const FalsificationEvidence& f : e.falsification)
    t.rows.push_back({TextCell(f.scenario), TextCell(analysis::ToString(f.optimizer)),
                      Num(std::to_string(f.run)), Num(std::to_string(f.seed)),
                      Num(std::to_string(f.simulations) + "/" + std::to_string(f.budget)),
                      Num(Sci(f.best_rho)), Num(Sci(f.energy_margin)),
                      Num(Sci(f.distance_margin)),
                      TextCell(analysis::ToString(f.classification), f.falsified ? "fail" : "pass"),
                      Num(std::to_string(f.uniform_samples)),
                      Num(Sci(f.violation_probability_upper))});
  page->Table(t);
  page->Paragraph("The upper bound is the one-sided Clopper-Pearson 95% bound on the probability "
                  "that a uniformly drawn input violates the property, from the uniformly sampled "
                  "runs.");
  std::string items;
  for (const FalsificationEvidence& f : e.falsification) {
    if (f.counterexample_file.empty()) continue;
    items += "<li><code>" + EscapeXml(f.counterexample_file) + "</code> (" +
             EscapeXml(analysis::ToString(f.classification)) + ", rho " + Sci(f.best_rho) +
             "): replay with <code>" + EscapeXml(f.replay_command) + "</code></li>\n";
  }
  if (items.empty()) return;
  page->Subsection("Counterexamples");
  page->Html("<ul id=\"counterexamples\">\n" + items + "</ul>\n");
}

void RateSweep(const Evidence& e, HtmlPage* page) {
  if (e.rate_sweep.empty()) return;
  page->Section("rate-sweep", "Control-rate sweep");
  HtmlTable t;
  t.header = {"rate [Hz]", "searched by", "runs x simulations", "simulations", "best rho",
              "violation", "what it shows"};
  for (const RateEvidence& r : e.rate_sweep)
    t.rows.push_back({Num(Fixed(r.rate, 0)),
                      TextCell(r.from_falsification ? "falsification stage"
                               : r.self_check       ? "self-check (fresh seeds)"
                               : r.probe            ? "bisection probe"
                                                    : "sweep"),
                      Num(std::to_string(r.runs_planned) + " x " + std::to_string(r.budget)),
                      Num(std::to_string(r.simulations)), Num(Sci(r.best_rho)),
                      TextCell(r.falsified    ? analysis::ToString(r.classification)
                               : r.unresolved() ? "unresolved"
                                                : "none found",
                               r.clean() ? "pass" : "fail"),
                      TextCell(RateClaim(r, e.fastest_falsified_rate))});
  page->Table(t);
  std::string required;
  if (std::isfinite(e.required_rate))
    required = " The controller is required to run at " + Fixed(e.required_rate, 0) +
               " Hz or faster.";
  std::string analysis_rate;
  for (const Claim& c : EvidenceClaims(e))
    if (c.id == "sampled_data_precondition")
      analysis_rate = " By analysis (" + EscapeXml(ClaimLabelText(c)) + "): " +
                      EscapeXml(c.statement) + ".";
  page->Paragraph("<strong>" + EscapeXml(RateBoundaryClaim(e)) + "</strong> (the scenarios run at " +
                      Fixed(e.configured_rate, 0) + " Hz)." + required + analysis_rate,
                  "slowest-rate");
}

}  // namespace

std::string EvidenceToHtml(const Evidence& e, const Provenance& provenance,
                           const std::string& dir) {
  const auto esc = EscapeXml;
  const std::string verdict = e.pass ? "PASS" : "FAIL";
  HtmlPage page("apverify " + e.command + ": " + e.config_name + " — " + verdict,
                "apverify " + e.command + ": " + e.config_name);
  page.Verdict(e.pass, "Verdict:", verdict,
               e.pass ? "no invariant was violated on any run, the falsification found no "
                        "violation within its budget, and the sampled-data precondition holds at "
                        "every rate the runs use; each claim below says what it rests on."
                      : "see the reasons below.");
  if (!e.reasons.empty()) {
    page.Section("", "Reasons");
    page.List(e.reasons, "reasons");
  }
  if (!e.not_shown.empty() || !e.skipped.empty()) {
    page.Section("", "What this evidence does not show");
    std::vector<std::string> lines = e.not_shown;
    for (const auto& s : e.skipped) lines.push_back("not run by " + e.command + ": " + s);
    page.List(lines, "not-shown");
  }
  page.Nav({{"robot", "robot"},
            {"parameters", "parameters"},
            {"claims", "claims"},
            {"precondition", "sampled-data precondition"},
            {"invariants", "invariants"},
            {"results", "results"},
            {"figures", "figures"},
            {"falsification", "falsification"},
            {"rate-sweep", "control-rate sweep"},
            {"provenance", "provenance"}});
  page.Paragraph("Method <strong>" + esc(analysis::ToString(e.method)) +
                 "</strong> on the robot <strong>" + esc(e.robot.name) + "</strong>; config <code>" +
                 esc(e.config_file) + "</code> (hash " + esc(e.config_hash) + "), master seed " +
                 std::to_string(e.seed) + ".");
  Robot(e, &page);
  Parameters(e, &page);
  Claims(e, &page);
  Precondition(e, &page);
  Invariants(e, &page);
  Results(e, &page);
  if (!e.figures.empty()) {
    page.Section("figures", "Figures");
    if (!e.experiments_table.empty()) page.MarkdownTable(e.experiments_table);
    for (const auto& [file, caption] : e.figures) page.Figure(dir, file, caption);
  }
  Falsification(e, &page);
  RateSweep(e, &page);

  const Provenance& p = provenance;
  page.Section("provenance", "Provenance");
  page.KeyValueTable({{"tool", p.tool + " " + p.version},
                      {"git commit", p.git_commit},
                      {"seed", std::to_string(e.seed)},
                      {"config", e.config_file},
                      {"config hash",
                       e.config_hash + " (FNV-1a 64 of the config, its scenarios and the robot)"},
                      {"date (UTC)", p.date_utc},
                      {"machine", p.machine},
                      {"wall time", Fixed(e.wall_time_s, 1) + " s"}});
  page.Paragraph("Reproduce: <code>apverify " + esc(e.command) + " " + esc(e.config_file) +
                 "</code> with the same version.");
  return page.Finish();
}

}  // namespace apverify::reports
