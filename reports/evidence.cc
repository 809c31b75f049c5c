#include "reports/evidence.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "reports/json_report.h"

namespace apverify::reports {
namespace {

using analysis::InvariantResult;
using analysis::Verdict;
using nlohmann::json;

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return std::isnan(x) ? "–" : (x > 0 ? "∞" : "−∞");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}
std::string Sci(double x) {
  if (!std::isfinite(x)) return Fixed(x, 0);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

json InvariantJson(const InvariantResult& r) {
  return {{"id", r.id},
          {"rule", r.rule},
          {"verdict", analysis::ToString(r.verdict)},
          {"worst", Number(r.worst)},
          {"limit", Number(r.limit)},
          {"time", Number(r.time)},
          {"ticks_checked", r.ticks_checked},
          {"detail", r.detail}};
}

json ExactJson(const analysis::ExactDistanceCheck& c) {
  return {{"evaluated", c.evaluated},
          {"exact", Number(c.exact)},
          {"fast", Number(c.fast)},
          {"pair", {c.body_i, c.body_j}},
          {"verdict", analysis::ToString(c.verdict)},
          {"detail", c.detail}};
}

// A warning that voids the guarantee ("UNSAFE: ..."), as opposed to a
// deviation from the method that keeps it ("ABLATION: ...", a note).
bool BreaksPrecondition(const std::string& warning) { return warning.rfind("UNSAFE", 0) == 0; }

bool PreconditionsMet(const Evidence& e) {
  for (const auto& w : e.warnings)
    if (BreaksPrecondition(w)) return false;
  return true;
}

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", std::isfinite(t) && t > 0 ? t : 0.0);
  return buf;
}

std::string XmlCase(const std::string& classname, const std::string& name, Verdict v,
                    const std::string& message, double time) {
  std::ostringstream x;
  x << "    <testcase classname=\"" << EscapeXml(classname) << "\" name=\"" << EscapeXml(name)
    << "\" time=\"" << Seconds(time) << "\"";
  if (v == Verdict::kPass) {
    x << "/>\n";
  } else if (v == Verdict::kFail) {
    x << ">\n      <failure message=\"" << EscapeXml(message) << "\">" << EscapeXml(message)
      << "</failure>\n    </testcase>\n";
  } else {
    x << ">\n      <skipped message=\"" << EscapeXml(message) << "\"/>\n    </testcase>\n";
  }
  return x.str();
}

std::string VerdictCell(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "<td class=\"pass\">pass</td>";
    case Verdict::kFail: return "<td class=\"fail\">FAIL</td>";
    default: return "<td class=\"na\">n/a</td>";
  }
}

// A Markdown table ("| a | b |" rows, the second the alignment row) as HTML.
std::string MarkdownTableToHtml(const std::string& md) {
  std::istringstream in(md);
  std::ostringstream h;
  h << "<table>\n";
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != '|') continue;
    if (row++ == 1) continue;  // |---|---|
    std::vector<std::string> cells;
    size_t pos = 1;
    for (size_t bar; (bar = line.find('|', pos)) != std::string::npos; pos = bar + 1) {
      std::string cell = line.substr(pos, bar - pos);
      cell.erase(0, cell.find_first_not_of(' '));
      cell.erase(cell.find_last_not_of(' ') + 1);
      cells.push_back(cell);
    }
    h << "<tr>";
    for (const auto& c : cells) {
      std::string text = c;
      bool bold = text.size() > 4 && text.rfind("**", 0) == 0;
      if (bold) text = text.substr(2, text.size() - 4);
      h << (row == 1 ? "<th>" : "<td>") << (bold ? "<strong>" : "") << EscapeXml(text)
        << (bold ? "</strong>" : "") << (row == 1 ? "</th>" : "</td>");
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

}  // namespace

void DecideVerdict(Evidence* e) {
  e->reasons.clear();
  for (const auto& w : e->warnings)
    if (BreaksPrecondition(w)) e->reasons.push_back("parameters: " + w);
  for (const RunEvidence& r : e->runs) {
    if (!r.counts) continue;
    for (const InvariantResult& i : r.invariants)
      if (i.verdict == Verdict::kFail)
        e->reasons.push_back(r.group + " " + r.name + ": " + i.id + " violated: " + i.detail);
    if (r.exact.verdict == Verdict::kFail)
      e->reasons.push_back(r.group + " " + r.name + ": exact distance check failed: " +
                           r.exact.detail);
  }
  for (const FalsificationEvidence& f : e->falsification) {
    if (f.numerical_failures > 0)
      e->reasons.push_back("falsification of " + f.scenario + " (" + f.optimizer + ", run " +
                           std::to_string(f.run) + "): " + std::to_string(f.numerical_failures) +
                           " simulations did not complete (integrator failure or wall-clock "
                           "limit): inconclusive");
    if (f.falsified)
      e->reasons.push_back("falsification of " + f.scenario + " (" + f.optimizer + ", run " +
                           std::to_string(f.run) + "): " + f.classification +
                           " violation, rho = " + Sci(f.best_rho) + " after " +
                           std::to_string(f.simulations) + " simulations; replay: " +
                           f.replay_command);
  }
  e->pass = e->reasons.empty();
}

json EvidenceToJson(const Evidence& e) {
  json j;
  j["command"] = e.command;
  j["verdict"] = e.pass ? "pass" : "fail";
  j["reasons"] = e.reasons;
  j["config"] = {{"file", e.config_file}, {"name", e.config_name}, {"hash", e.config_hash}};
  j["seed"] = e.seed;
  j["provenance"] = ProvenanceToJson(e.provenance);
  json dofs = json::array();
  for (const auto& d : e.robot.dofs)
    dofs.push_back({{"name", d.name}, {"type", d.type}, {"lower", d.lower}, {"upper", d.upper},
                    {"effort", d.effort}});
  j["robot"] = {{"name", e.robot.name},
                {"file", e.robot.file},
                {"total_mass", e.robot.total_mass},
                {"moving_mass", e.robot.moving_mass},
                {"collision_pairs", e.robot.collision_pairs},
                {"dofs", dofs}};
  j["parameters"] = ParamsToJson(e.method, e.params);
  j["parameter_warnings"] = e.warnings;
  j["tolerances"] = {{"energy_rise", e.tolerances.energy_rise},
                     {"limited_nominal", e.tolerances.limited_nominal},
                     {"distance_agreement", e.tolerances.distance_agreement}};
  json runs = json::array();
  for (const RunEvidence& r : e.runs) {
    json inv = json::array();
    for (const auto& i : r.invariants) inv.push_back(InvariantJson(i));
    runs.push_back({{"group", r.group},
                    {"name", r.name},
                    {"source", r.source},
                    {"method", r.method},
                    {"counts_for_verdict", r.counts},
                    {"duration", r.duration},
                    {"control_rate", r.control_rate},
                    {"integrator", r.integrator},
                    {"min_distance_refined_between_ticks", r.refined},
                    {"min_distance", Number(r.min_distance)},
                    {"max_energy", Number(r.max_energy)},
                    {"energy_bound", Number(r.energy_bound)},
                    {"collided", r.collided},
                    {"saturated", r.saturated},
                    {"completed", r.completed},
                    {"failure", r.failure},
                    {"wall_time_s", r.wall_time_s},
                    {"invariants", inv},
                    {"exact_distance", ExactJson(r.exact)}});
  }
  j["runs"] = runs;
  json fal = json::array();
  for (const FalsificationEvidence& f : e.falsification)
    fal.push_back({{"scenario", f.scenario},
                   {"source", f.source},
                   {"optimizer", f.optimizer},
                   {"run", f.run},
                   {"seed", f.seed},
                   {"budget", f.budget},
                   {"duration", f.duration},
                   {"falsified", f.falsified},
                   {"simulations", f.simulations},
                   {"best_robustness", Number(f.best_rho)},
                   {"energy_margin", Number(f.energy_margin)},
                   {"distance_margin", Number(f.distance_margin)},
                   {"min_distance", Number(f.min_distance)},
                   {"classification", f.classification},
                   {"uniform_samples", f.uniform_samples},
                   {"uniform_violations", f.uniform_violations},
                   {"violation_probability_upper_95", Number(f.violation_probability_upper)},
                   {"numerical_failures", f.numerical_failures},
                   {"wall_time_s", f.wall_time_s},
                   {"counterexample", f.counterexample_file},
                   {"replay_command", f.replay_command}});
  j["falsification"] = fal;
  json sweep = json::array();
  for (const RateEvidence& r : e.rate_sweep)
    sweep.push_back({{"control_rate", r.rate},
                     {"simulations", r.simulations},
                     {"falsified", r.falsified},
                     {"best_robustness", Number(r.best_rho)},
                     {"classification", r.classification},
                     {"violation_probability_upper_95", Number(r.violation_probability_upper)}});
  j["rate_sweep"] = {{"rates", sweep},
                     {"slowest_safe_rate", Number(e.slowest_safe_rate)},
                     {"configured_rate", Number(e.configured_rate)}};
  json figs = json::array();
  for (const auto& f : e.figures) figs.push_back({{"file", f.first}, {"caption", f.second}});
  j["figures"] = figs;
  j["wall_time_s"] = e.wall_time_s;
  return j;
}

std::string EvidenceToJUnit(const Evidence& e) {
  std::ostringstream x;
  long tests = 0, failures = 0, skipped = 0;
  std::ostringstream suites;
  auto count = [&](Verdict v) {
    ++tests;
    if (v == Verdict::kFail) ++failures;
    if (v == Verdict::kNotApplicable) ++skipped;
  };
  auto suite = [&](const std::string& name, const std::string& cases, long n, long f, long s) {
    suites << "  <testsuite name=\"" << EscapeXml(name) << "\" tests=\"" << n << "\" failures=\""
           << f << "\" skipped=\"" << s << "\">\n"
           << cases << "  </testsuite>\n";
  };
  {
    const Verdict v = PreconditionsMet(e) ? Verdict::kPass : Verdict::kFail;
    std::string msg;
    for (const auto& w : e.warnings) msg += w + "; ";
    count(v);
    suite("apverify.parameters",
          XmlCase("apverify.parameters", "guarantee_preconditions", v, msg, 0), 1,
          v == Verdict::kFail, 0);
  }
  for (const RunEvidence& r : e.runs) {
    const std::string cls = "apverify." + r.group + "." + r.name;
    std::string cases;
    long n = 0, f = 0, s = 0;
    auto add = [&](const std::string& name, Verdict v, const std::string& msg) {
      // Comparison runs are reported, never failed.
      const Verdict shown = (!r.counts && v == Verdict::kFail) ? Verdict::kNotApplicable : v;
      const std::string m = (!r.counts && v == Verdict::kFail)
                                ? "comparison run (does not decide the verdict): " + msg
                                : msg;
      cases += XmlCase(cls, name, shown, m, r.wall_time_s);
      ++n;
      f += shown == Verdict::kFail;
      s += shown == Verdict::kNotApplicable;
      count(shown);
    };
    for (const auto& i : r.invariants) add(i.id, i.verdict, i.detail);
    add("exact_distance", r.exact.verdict, r.exact.detail);
    suite(cls, cases, n, f, s);
  }
  if (!e.falsification.empty()) {
    std::string cases;
    long n = 0, f = 0;
    for (const FalsificationEvidence& fe : e.falsification) {
      const Verdict v = fe.falsified ? Verdict::kFail : Verdict::kPass;
      const std::string msg = fe.classification + " violation after " +
                              std::to_string(fe.simulations) + " simulations (rho " +
                              Sci(fe.best_rho) + "); counterexample " + fe.counterexample_file +
                              "; replay: " + fe.replay_command;
      cases += XmlCase("apverify.falsification." + fe.scenario,
                       fe.optimizer + "_run" + std::to_string(fe.run), v, msg, fe.wall_time_s);
      ++n;
      f += fe.falsified;
      count(v);
    }
    suite("apverify.falsification", cases, n, f, 0);
  }
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"apverify " << EscapeXml(e.command) << " " << EscapeXml(e.config_name)
    << "\" tests=\"" << tests << "\" failures=\"" << failures << "\" skipped=\"" << skipped
    << "\" time=\"" << Seconds(e.wall_time_s) << "\">\n"
    << suites.str() << "</testsuites>\n";
  return x.str();
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default:
        // XML 1.0 allows no control characters but tab, LF and CR.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += '?';
        else
          out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = uint8_t(bytes[i]) << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string EvidenceToHtml(const Evidence& e, const std::string& dir) {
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
    h << "<p" << (PreconditionsMet(e) ? "" : " class=\"fail\"")
      << ">Warnings of the parameters (UNSAFE ones break a precondition of the guarantee and "
         "fail the verdict; ABLATION ones deviate from the method and are noted):</p><ul>\n";
    for (const auto& w : e.warnings) h << "<li>" << esc(w) << "</li>\n";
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
      << (r.counts ? "" : " <em>(comparison)</em>") << "</td><td>" << esc(r.method) << "</td><td>"
      << esc(r.integrator) << " " << Fixed(r.control_rate, 0) << " Hz</td><td>"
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
    for (const auto& [file, caption] : e.figures) {
      std::ifstream in(dir + "/" + file, std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      h << "<figure>";
      if (in && !bytes.str().empty())
        h << "<img alt=\"" << esc(caption) << "\" src=\"data:image/png;base64,"
          << Base64(bytes.str()) << "\">";
      else
        h << "<p class=\"fail\">figure " << esc(file) << " is missing</p>";
      h << "<figcaption>" << esc(caption) << " (" << esc(file) << ")</figcaption></figure>\n";
    }
  }

  // Falsification.
  h << "<h2 id=\"falsification\">Falsification</h2>\n<table><tr><th>scenario</th><th>optimizer</th><th>run</th>"
       "<th>seed</th><th>simulations</th><th>best rho</th><th>energy margin</th>"
       "<th>distance margin</th><th>classification</th><th>uniform samples</th>"
       "<th>violation probability (95% upper)</th></tr>\n";
  for (const FalsificationEvidence& f : e.falsification)
    h << "<tr><td>" << esc(f.scenario) << "</td><td>" << esc(f.optimizer) << "</td><td>" << f.run
      << "</td><td>" << f.seed << "</td><td>" << f.simulations << "/" << f.budget << "</td><td>"
      << Sci(f.best_rho) << "</td><td>" << Sci(f.energy_margin) << "</td><td>"
      << Sci(f.distance_margin) << "</td>"
      << (f.falsified ? "<td class=\"fail\">" : "<td class=\"pass\">") << esc(f.classification)
      << "</td><td>" << f.uniform_samples << "</td><td>" << Sci(f.violation_probability_upper)
      << "</td></tr>\n";
  h << "</table>\n<p>The upper bound is the one-sided Clopper-Pearson 95% bound on the probability "
       "that a uniformly drawn input violates the property, from the uniformly sampled runs.</p>\n";
  bool any = false;
  for (const FalsificationEvidence& f : e.falsification) {
    if (f.counterexample_file.empty()) continue;
    if (!any) h << "<h3>Counterexamples</h3>\n<ul id=\"counterexamples\">\n";
    any = true;
    h << "<li><code>" << esc(f.counterexample_file) << "</code> (" << esc(f.classification)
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
        << esc(r.falsified ? r.classification : "none found") << "</td><td>"
        << Sci(r.violation_probability_upper) << "</td></tr>\n";
    h << "</table>\n<p id=\"slowest-rate\">Slowest rate with no violation found there or at any "
         "faster rate of the sweep: <strong>"
      << (std::isfinite(e.slowest_safe_rate) ? Fixed(e.slowest_safe_rate, 0) + " Hz" : "none")
      << "</strong> (the scenarios run at " << Fixed(e.configured_rate, 0) << " Hz).</p>\n";
  }

  // Provenance.
  const Provenance& p = e.provenance;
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
