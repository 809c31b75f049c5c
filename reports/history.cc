#include "reports/history.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "analysis/falsification/counterexample.h"
#include "model/bounded_file.h"
#include "model/file_hash.h"
#include "model/yaml_reader.h"
#include "reports/atomic_file.h"
#include "reports/html_page.h"
#include "reports/json_report.h"
#include "reports/plots.h"
#include "reports/printf.h"

namespace apverify::reports {

using nlohmann::json;

json HistoryLine(const std::vector<analysis::Scenario>& scenarios,
                 const analysis::CampaignOptions& o, const analysis::CampaignResult& r,
                 const Provenance& p, const json& corpus) {
  json line = {{"date", p.date_utc},
               {"commit", p.git_commit},
               {"version", p.version},
               {"machine", p.machine},
               {"seed", o.search.seed},
               {"protocol", FalsifierOptionsToJson(o.search)}};
  line["protocol"]["runs"] = o.runs;
  json sc = json::object();
  for (size_t s = 0; s < scenarios.size() && s < r.summaries.size(); ++s) {
    const analysis::CampaignSummary& x = r.summaries[s];
    double energy = INFINITY, distance = INFINITY;
    for (const analysis::CampaignRun& run : r.runs)
      if (run.scenario == static_cast<int>(s)) {
        energy = std::min(energy, run.result.best.robustness.energy_margin);
        distance = std::min(distance, run.result.best.robustness.distance_margin);
      }
    json classes = json::object();
    for (const auto& [v, n] : x.classifications) classes[analysis::ToString(v)] = n;
    const analysis::InputHashes h = analysis::HashInputs(scenarios[s]);
    sc[scenarios[s].name] = {
        {"runs", x.runs},
        {"falsified_runs", x.falsified_runs},
        {"falsification_rate",
         x.runs > 0 ? Number(static_cast<double>(x.falsified_runs) / x.runs) : Number(NAN)},
        {"median_simulations", Number(x.median_simulations)},
        {"best_robustness", Number(x.best_rho)},
        {"energy_margin", Number(energy)},
        {"distance_margin", Number(distance)},
        {"classifications", classes},
        {"inputs", {{"scenario_hash", h.scenario}, {"robot_hash", h.robot},
                    {"params_hash", h.params}}}};
  }
  line["scenarios"] = sc;
  if (!corpus.is_null()) line["corpus"] = corpus;
  return line;
}

void AppendHistoryLine(const std::string& path, const json& line) {
  std::string text;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) text = model::ReadBoundedFile(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(path + ": cannot be opened for writing (" + std::strerror(errno) +
                             ")");
  // A torn last line (a kill mid-write) is cut off.
  const size_t keep = text.empty() || text.back() == '\n' ? text.size()
                                                          : text.rfind('\n') + 1;  // npos+1 = 0
  const std::string add = line.dump() + "\n";
  bool ok = ::ftruncate(fd, static_cast<off_t>(keep)) == 0 &&
            ::lseek(fd, static_cast<off_t>(keep), SEEK_SET) >= 0;
  size_t done = 0;
  while (ok && done < add.size()) {
    const ssize_t n = ::write(fd, add.data() + done, add.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw std::runtime_error(path + ": cannot be appended to (" + std::strerror(err) + ")");
}

std::vector<Night> ReadHistory(const std::string& path) {
  std::string text;
  try {
    text = model::ReadBoundedFile(path);
  } catch (const model::FileError& e) {
    throw model::InputError({e.what()});
  }
  std::vector<Night> nights;
  std::vector<std::string> errors;
  size_t pos = 0;
  for (int n = 1; pos < text.size(); ++n) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // cut short by a kill: dropped
    const std::string where = path + ":" + std::to_string(n);
    const std::string raw = text.substr(pos, end - pos);
    pos = end + 1;
    if (raw.find_first_not_of(" \t\r") == std::string::npos) continue;
    const json j = json::parse(raw, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      errors.push_back(where + ": not a JSON object (a line of campaign --history)");
      continue;
    }
    Night night;
    night.line = n;
    night.date = j.value("date", "");
    night.commit = j.value("commit", "");
    if (!j.contains("scenarios") || !j["scenarios"].is_object()) {
      errors.push_back(where + ": key scenarios " +
                       (j.contains("scenarios") ? "= " + j["scenarios"].dump().substr(0, 40)
                                                : std::string("missing")) +
                       "; must be an object of scenario names");
      continue;
    }
    for (const auto& item : j["scenarios"].items()) {
      // Named, not structured bindings: a lambda may not capture those
      // before C++20 (clang refuses).
      const std::string name = item.key();
      const nlohmann::json& v = item.value();
      NightScenario s;
      const auto num = [&](const char* key, double* out) {
        const std::string k = "scenarios." + name + "." + key;
        if (!v.is_object() || !v.contains(key)) {
          errors.push_back(where + ": key " + k + " missing");
        } else if (v[key].is_number()) {
          *out = v[key].get<double>();
        } else if (!v[key].is_null()) {  // null: not finite when written
          errors.push_back(where + ": key " + k + " = " + v[key].dump().substr(0, 40) +
                           "; must be a number or null");
        }
      };
      num("falsification_rate", &s.falsification_rate);
      num("median_simulations", &s.median_simulations);
      num("best_robustness", &s.best_rho);
      num("energy_margin", &s.energy_margin);
      num("distance_margin", &s.distance_margin);
      night.scenarios[name] = s;
    }
    nights.push_back(std::move(night));
  }
  if (!errors.empty()) throw model::InputError(errors);
  if (nights.empty()) throw model::InputError({path + ": no night recorded (an empty history)"});
  // The marks, against the last night each scenario ran.
  std::map<std::string, double> last;
  for (Night& night : nights)
    for (auto& [name, s] : night.scenarios) {
      const bool falsified = s.falsification_rate > 0;
      const auto it = last.find(name);
      s.newly_falsified = falsified && (it == last.end() || !(it->second > 0));
      s.fixed = !falsified && it != last.end() && it->second > 0;
      last[name] = s.falsification_rate;
    }
  return nights;
}

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                         "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

std::vector<std::string> Names(const std::vector<Night>& nights) {
  std::vector<std::string> names;
  for (const Night& n : nights)
    for (const auto& [name, s] : n.scenarios)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  std::sort(names.begin(), names.end());
  return names;
}

std::string Cell(double x, const char* fmt = "%.4g") {
  return std::isfinite(x) ? Printf(fmt, x) : "—";
}

}  // namespace

std::vector<std::string> WriteHistoryReport(const std::vector<Night>& nights,
                                            const std::string& file, const std::string& out,
                                            bool plots) {
  const std::vector<std::string> names = Names(nights);
  const std::string hash = model::HashFiles({file});
  json doc = {{"history_file", file}, {"history_hash", hash}, {"version", VersionString()},
              {"nights", json::array()}};
  for (size_t i = 0; i < nights.size(); ++i) {
    json n = {{"night", i + 1}, {"line", nights[i].line}, {"date", nights[i].date},
              {"commit", nights[i].commit}, {"scenarios", json::object()}};
    for (const auto& [name, s] : nights[i].scenarios)
      n["scenarios"][name] = {{"falsification_rate", Number(s.falsification_rate)},
                              {"best_robustness", Number(s.best_rho)},
                              {"energy_margin", Number(s.energy_margin)},
                              {"distance_margin", Number(s.distance_margin)},
                              {"median_simulations", Number(s.median_simulations)},
                              {"newly_falsified", s.newly_falsified},
                              {"fixed", s.fixed}};
    doc["nights"].push_back(n);
  }
  std::vector<std::string> written;
  WriteJson(out + "/history.json", doc);
  written.push_back(out + "/history.json");
  if (plots) {
    PlotFigure fig;
    fig.title = "Falsification over the nights";
    fig.header_comments = {"history " + file + " (hash " + hash + ")", VersionString()};
    const char* labels[] = {"best rho (min over runs)", "energy margin", "distance margin"};
    for (int p = 0; p < 3; ++p) {
      PlotPanel panel;
      panel.title = labels[p];
      panel.xlabel = "night";
      panel.ylabel = p == 0 ? "rho" : "margin";
      panel.legend = "outside right top";
      PlotSeries fals, fixed;
      fals.title = p == 0 ? "newly falsified" : "";
      fals.style = PlotStyle::kPoints;
      fals.point_type = 9;  // filled triangle
      fals.point_size = 2;
      fals.color = "#d62728";
      fixed.title = p == 0 ? "fixed" : "";
      fixed.style = PlotStyle::kPoints;
      fixed.point_type = 5;  // filled square
      fixed.point_size = 1.8;
      fixed.color = "#2ca02c";
      for (size_t k = 0; k < names.size(); ++k) {
        PlotSeries line;
        line.title = names[k];
        line.color = kColors[k % 10];
        line.style = PlotStyle::kLines;
        for (size_t i = 0; i < nights.size(); ++i) {
          const auto it = nights[i].scenarios.find(names[k]);
          if (it == nights[i].scenarios.end()) continue;
          const NightScenario& s = it->second;
          const double y = p == 0 ? s.best_rho : p == 1 ? s.energy_margin : s.distance_margin;
          if (!std::isfinite(y)) continue;
          line.x.push_back(static_cast<double>(i + 1));
          line.y.push_back(y);
          if (p == 0 && s.newly_falsified) {
            fals.x.push_back(static_cast<double>(i + 1));
            fals.y.push_back(y);
          }
          if (p == 0 && s.fixed) {
            fixed.x.push_back(static_cast<double>(i + 1));
            fixed.y.push_back(y);
          }
        }
        if (!line.x.empty()) panel.series.push_back(line);
      }
      if (!fals.x.empty()) panel.series.push_back(fals);
      if (!fixed.x.empty()) panel.series.push_back(fixed);
      panel.xmin = 0.5;
      panel.xmax = static_cast<double>(nights.size()) + 0.5;
      fig.panels.push_back(panel);
    }
    fig.width_px = 1000;
    fig.height_px_per_panel = 280;
    RenderPlot(fig, out, "history");
    written.push_back(out + "/history.png");
  }
  HtmlPage page("apverify history", "Falsification over the nights");
  long newly = 0, fixed = 0;
  for (const Night& n : nights)
    for (const auto& [name, s] : n.scenarios) {
      newly += s.newly_falsified;
      fixed += s.fixed;
    }
  page.Paragraph(Printf("%zu nights, %zu scenarios: %ld newly falsified, %ld fixed "
                        "(against the previous night each scenario ran).",
                        nights.size(), names.size(), newly, fixed),
                 "overview");
  page.Section("trend", "Best rho and the margins");
  if (plots) page.Figure(out, "history.png", "Per scenario over the nights; ▲ newly falsified, ■ fixed");
  else page.Paragraph("(figures skipped: --no-plots)");
  page.Section("nights", "Nights");
  HtmlTable t;
  t.id = "nights-table";
  t.header = {"night", "date", "commit", "scenario", "falsification rate", "median sims",
              "best rho", "energy margin", "distance margin", "event"};
  t.compact = true;
  for (size_t i = 0; i < nights.size(); ++i)
    for (const auto& [name, s] : nights[i].scenarios) {
      const std::string event = s.newly_falsified ? "newly falsified" : s.fixed ? "fixed" : "";
      t.rows.push_back({TextCell(std::to_string(i + 1), "num"), TextCell(nights[i].date),
                        TextCell(nights[i].commit), TextCell(name),
                        TextCell(Cell(s.falsification_rate, "%.2f"), "num"),
                        TextCell(Cell(s.median_simulations, "%.1f"), "num"),
                        TextCell(Cell(s.best_rho), "num"), TextCell(Cell(s.energy_margin), "num"),
                        TextCell(Cell(s.distance_margin), "num"),
                        TextCell(event, s.newly_falsified ? "fail" : s.fixed ? "pass" : "")});
    }
  page.Table(t);
  page.Section("provenance", "Provenance");
  page.KeyValueTable({{"history file", file}, {"its hash (FNV-1a)", hash},
                      {"nights", std::to_string(nights.size())}, {"tool", VersionString()}});
  WriteFileAtomically(out + "/history.html", page.Finish());
  written.push_back(out + "/history.html");
  return written;
}

}  // namespace apverify::reports
