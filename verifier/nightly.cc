#include "verifier/nightly.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "analysis/falsification/corpus.h"
#include "model/bounded_file.h"
#include "model/yaml_reader.h"
#include "reports/atomic_file.h"
#include "reports/counterexample_io.h"
#include "reports/history.h"
#include "reports/json_report.h"
#include "reports/printf.h"
#include "verifier/common.h"

namespace apverify::verifier {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The corpus entries of a folder: every *.json (sorted), file name first.
std::vector<fs::path> CorpusFiles(const std::string& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json" && e.is_regular_file(ec)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

NightlyState PrepareNightly(const CampaignOptions& o,
                            const std::vector<analysis::Scenario>& scenarios) {
  NightlyState st;
  if (!o.corpus.empty()) {
    reports::PrepareOutputFolder(o.corpus, "--corpus");
    for (const fs::path& f : CorpusFiles(o.corpus)) st.corpus_names[f.filename().string()] = "";
  }
  if (!o.history.empty()) {
    std::error_code ec;
    const fs::path h(o.history);
    if (fs::is_directory(h, ec))
      throw model::InputError({"--history = " + o.history + "; a folder, must be a file (the "
                               "JSON lines of the nights)"});
    reports::CheckOutputFolder(h.has_parent_path() ? h.parent_path().string() : ".",
                               "--history");
    if (fs::exists(h, ec)) reports::ReadHistory(o.history);  // a bad line is bad input now
  }
  return st;
}

std::vector<std::string> CorpusReplayFiles(const std::string& dir) {
  std::vector<std::string> files;
  for (const fs::path& f : CorpusFiles(dir)) files.push_back(f.string());
  return files;
}

json ReplayCorpusFile(const std::string& file, const CampaignOptions& o,
                      const std::vector<analysis::Scenario>& scenarios) {
  json entry = {{"file", fs::path(file).filename().string()}};
  const auto unreadable = [&](const std::vector<std::string>& why, const std::string& what) {
    entry["status"] = "unreadable";
    entry["reasons"] = why;
    entry["line"] = "corpus: " + file + ": " + what + ": " + why.front();
    return entry;
  };
  analysis::Counterexample c;
  std::string setting;
  try {
    c = reports::ReadCounterexample(file);
    const json doc = json::parse(model::ReadBoundedFile(file), nullptr, false);
    if (doc.is_object() && doc.contains("corpus") && doc["corpus"].is_object())
      setting = doc["corpus"].value("setting_hash", "");
  } catch (const model::InputError& e) {
    return unreadable(e.messages(), "unreadable");
  } catch (const model::FileError& e) {
    return unreadable({e.what()}, "unreadable");
  }
  const analysis::Scenario* sc = nullptr;
  for (const analysis::Scenario& s : scenarios)
    if (s.name == c.scenario_name) sc = &s;
  if (sc == nullptr) return nullptr;  // another suite's scenario
  analysis::CorpusReplay r;
  try {
    r = analysis::ReplayCorpusEntry(c, setting, *sc, o.campaign.search);
  } catch (const std::exception& e) {  // an input the scenario cannot take
    return unreadable({e.what()}, "cannot be replayed");
  }
  entry["scenario"] = c.scenario_name;
  entry["status"] = analysis::ToString(r.status);
  entry["recorded_robustness"] = reports::Number(c.expected_rho);
  entry["robustness"] = reports::Number(r.rho);
  if (r.status != analysis::CorpusStatus::kStale)
    entry["classification"] = analysis::ToString(r.classification);
  entry["stale"] = r.stale;
  entry["controller_changes"] = r.changes;
  std::string line = "corpus: " + fs::path(file).filename().string() + ": ";
  if (r.status == analysis::CorpusStatus::kStale)
    line += "stale (" + r.stale.front() + ")";
  else
    line += reports::Printf("%s (rho %.4g, recorded %.4g)",
                            r.status == analysis::CorpusStatus::kFixed ? "fixed"
                                                                      : "still violating",
                            r.rho, c.expected_rho);
  for (const std::string& ch : r.changes) line += "; " + ch;
  entry["line"] = line;
  return entry;
}

void RecordCorpusReplay(json entry, NightlyState* st) {
  if (entry.is_null()) return;
  Log(entry["line"].get<std::string>());
  entry.erase("line");
  // In file order whatever order the ranks finished in.
  auto& list = st->corpus_replays;
  auto at = std::find_if(list.begin(), list.end(), [&](const json& e) {
    return e["file"].get<std::string>() > entry["file"].get<std::string>();
  });
  list.insert(at, entry);
}

json CorpusEntry(const std::string& dir, const analysis::Scenario& sc,
                 const analysis::Counterexample& c) {
  const std::string name = sc.name + "-" + analysis::CorpusKey(c) + ".json";
  const json extra = {{"scenario", sc.name}, {"setting_hash", analysis::SettingHash(sc.source)},
                      {"key", analysis::CorpusKey(c)}};
  json files = json::array();
  for (const auto& [path, text] : reports::CounterexampleFiles(dir + "/" + name, c, extra))
    files.push_back({path, text});
  return {{"name", name}, {"scenario", sc.name}, {"files", files}};
}

void AddToCorpus(const json& entry, NightlyState* st) {
  const std::string name = entry["name"].get<std::string>();
  if (st->corpus_names.count(name)) return;  // the same input, found before
  for (const json& f : entry["files"])
    reports::WriteFileAtomically(f[0].get<std::string>(), f[1].get<std::string>());
  st->corpus_names[name] = entry["scenario"].get<std::string>();
  ++st->corpus_added;
}

void FinishNightly(const CampaignOptions& o, const std::vector<analysis::Scenario>& scenarios,
                   const analysis::CampaignResult& result, bool complete, NightlyState* st,
                   json* summary) {
  json corpus;
  if (!o.corpus.empty()) {
    std::map<std::string, long> counts = {
        {"still_violating", 0}, {"fixed", 0}, {"stale", 0}, {"unreadable", 0}};
    for (const json& e : st->corpus_replays) ++counts[e["status"].get<std::string>()];
    corpus = {{"folder", o.corpus},
              {"replayed", st->corpus_replays.size()},
              {"still_violating", counts["still_violating"]},
              {"fixed", counts["fixed"]},
              {"stale", counts["stale"]},
              {"unreadable", counts["unreadable"]},
              {"added", st->corpus_added},
              {"entries_now", st->corpus_names.size()},
              {"replays", st->corpus_replays}};
    (*summary)["corpus"] = corpus;
    Log(reports::Printf("corpus: %zu replayed: %ld still violating, %ld fixed, %ld stale; %ld "
                        "new counterexample(s) added, %zu in %s",
                        st->corpus_replays.size(), counts["still_violating"], counts["fixed"],
                        counts["stale"], st->corpus_added, st->corpus_names.size(),
                        o.corpus.c_str()));
  }
  if (!o.history.empty() && !complete) {
    Log("history: the night not appended to " + o.history +
        " (interrupted; the resumed campaign appends it)");
  } else if (!o.history.empty()) {
    json c = corpus;
    if (!c.is_null()) c.erase("replays");
    reports::AppendHistoryLine(o.history,
                               reports::HistoryLine(scenarios, o.campaign, result,
                                                    reports::CurrentProvenance(), c));
    Log("history: appended the night to " + o.history);
  }
}

}  // namespace apverify::verifier
