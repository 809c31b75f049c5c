#include "reports/campaign_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "analysis/falsification/counterexample.h"
#include "model/yaml_reader.h"
#include "reports/json_fields.h"
#include "reports/json_report.h"
#include "reports/provenance.h"

namespace apverify::reports {

using nlohmann::json;

namespace {

// The flag of a protocol key (its command-line spelling).
std::string Flag(const std::string& key) {
  std::string f = "--" + key;
  for (char& ch : f)
    if (ch == '_') ch = '-';
  return f;
}

}  // namespace

json CampaignRunToJson(const std::string& name, const analysis::CampaignRun& run) {
  const analysis::FalsifierResult& r = run.result;
  const analysis::Robustness& b = r.best.robustness;
  return {{"scenario", name},
          {"index", run.scenario},
          {"run", run.run},
          {"seed", run.seed},
          {"wall_time_s", Exact(run.wall_time_s)},
          {"falsified", r.falsified},
          {"simulations", r.simulations},
          {"first_violation_simulations", r.first_violation_simulations},
          {"violations", r.violations},
          {"classification", analysis::ToString(r.classification)},
          {"numerical_failures", r.numerical_failures},
          {"invalid_runs", r.invalid_runs},
          {"saturated_runs", r.saturated_runs},
          {"rejected_starts", r.rejected_starts},
          {"uniform_samples", r.uniform_samples},
          {"uniform_violations", r.uniform_violations},
          {"uniform_incomplete", r.uniform_incomplete},
          {"violation_probability_upper", Exact(r.violation_probability_upper)},
          {"best_index", r.best_index},
          {"best",
           {{"rho", Exact(b.rho)},
            {"energy_margin", Exact(b.energy_margin)},
            {"distance_margin", Exact(b.distance_margin)},
            {"min_distance", Exact(b.min_distance)},
            {"broken_margin", analysis::ToString(b.broken)},
            {"violation_time", Exact(b.violation_time)},
            {"classification", analysis::ToString(r.best.classification)},
            {"max_saturation_ratio", Exact(r.best.max_saturation_ratio)},
            {"completed", r.best.completed}}}};
}

analysis::CampaignRun CampaignRunFromJson(const json& j, const std::string& where,
                                          const analysis::CampaignOptions& o) {
  JsonFieldReader rd{where, {}};
  analysis::CampaignRun run;
  if (!j.is_object()) throw model::InputError({where + ": not a JSON object"});
  run.scenario = static_cast<int>(rd.Long(j, "index", "index", 0));
  run.run = static_cast<int>(rd.Long(j, "run", "run", 0));
  if (const json* s = rd.Get(j, "seed", "seed")) {
    if (s->is_number_unsigned()) run.seed = s->get<uint64_t>();
    else if (s->is_number_integer() && s->get<long long>() >= 0) run.seed = s->get<uint64_t>();
    else rd.Bad("seed", *s, "must be an integer >= 0");
  }
  run.options = o.search;
  run.options.seed = run.seed;
  run.wall_time_s = rd.Double(j, "wall_time_s", "wall_time_s");
  analysis::FalsifierResult& r = run.result;
  r.falsified = rd.Bool(j, "falsified", "falsified");
  r.simulations = rd.Long(j, "simulations", "simulations", 0);
  r.first_violation_simulations =
      rd.Long(j, "first_violation_simulations", "first_violation_simulations", -1);
  r.violations = rd.Long(j, "violations", "violations", 0);
  const auto violation = [&](const json& obj, const std::string& key, const std::string& path,
                             analysis::Violation* v) {
    const std::string s = rd.String(obj, key, path);
    if (!s.empty() && !analysis::ParseViolation(s, v)) rd.Bad(path, s, "must be a class name");
  };
  violation(j, "classification", "classification", &r.classification);
  r.numerical_failures = rd.Long(j, "numerical_failures", "numerical_failures", 0);
  r.invalid_runs = rd.Long(j, "invalid_runs", "invalid_runs", 0);
  r.saturated_runs = rd.Long(j, "saturated_runs", "saturated_runs", 0);
  r.rejected_starts = rd.Long(j, "rejected_starts", "rejected_starts", 0);
  r.uniform_samples = rd.Long(j, "uniform_samples", "uniform_samples", 0);
  r.uniform_violations = rd.Long(j, "uniform_violations", "uniform_violations", 0);
  r.uniform_incomplete = rd.Long(j, "uniform_incomplete", "uniform_incomplete", 0);
  r.violation_probability_upper =
      rd.Double(j, "violation_probability_upper", "violation_probability_upper");
  r.best_index = rd.Long(j, "best_index", "best_index", -1);
  if (const json* b = rd.Get(j, "best", "best")) {
    analysis::Robustness& rb = r.best.robustness;
    rb.rho = rd.Double(*b, "rho", "best.rho");
    rb.energy_margin = rd.Double(*b, "energy_margin", "best.energy_margin");
    rb.distance_margin = rd.Double(*b, "distance_margin", "best.distance_margin");
    rb.min_distance = rd.Double(*b, "min_distance", "best.min_distance");
    const std::string m = rd.String(*b, "broken_margin", "best.broken_margin");
    if (!m.empty() && !analysis::ParseMargin(m, &rb.broken))
      rd.Bad("best.broken_margin", m, "must be none, energy or distance");
    rb.violation_time = rd.Double(*b, "violation_time", "best.violation_time");
    violation(*b, "classification", "best.classification", &r.best.classification);
    r.best.max_saturation_ratio = rd.Double(*b, "max_saturation_ratio", "best.max_saturation_ratio");
    r.best.completed = rd.Bool(*b, "completed", "best.completed");
  }
  if (!rd.errors.empty()) throw model::InputError(rd.errors);
  return run;
}

json JournalHeader(const std::vector<analysis::Scenario>& scenarios,
                   const analysis::CampaignOptions& o) {
  json options = FalsifierOptionsToJson(o.search);
  options.erase("threads");  // the results do not depend on it
  options["runs"] = o.runs;
  json inputs = json::array();
  for (const analysis::Scenario& sc : scenarios) {
    const analysis::InputHashes h = analysis::HashInputs(sc);
    inputs.push_back({{"scenario", sc.name},
                      {"file", sc.source},
                      {"scenario_hash", h.scenario},
                      {"robot_hash", h.robot},
                      {"params_hash", h.params}});
  }
  return {{"journal", "apverify campaign"}, {"format", 1}, {"options", options},
          {"inputs", inputs}, {"version", VersionString()}};
}

std::vector<std::string> JournalMismatches(const json& was, const json& now) {
  std::vector<std::string> out;
  if (!was.is_object() || was.value("journal", "") != "apverify campaign" ||
      was.value("format", 0) != 1) {
    out.push_back("the header is not an apverify campaign journal of format 1");
    return out;
  }
  const json& wo = was.contains("options") ? was["options"] : json::object();
  for (const auto& [key, value] : now["options"].items()) {
    const std::string recorded = wo.contains(key) ? wo[key].dump() : "(absent)";
    if (recorded != value.dump())
      out.push_back("option " + Flag(key) + " (" + key + "): the journal's " + recorded +
                    ", this campaign's " + value.dump());
  }
  const json& wi = was.contains("inputs") && was["inputs"].is_array() ? was["inputs"]
                                                                       : json::array();
  const json& ni = now["inputs"];
  if (wi.size() != ni.size())
    out.push_back("the suite: the journal's " + std::to_string(wi.size()) +
                  " scenarios, this campaign's " + std::to_string(ni.size()));
  for (size_t i = 0; i < wi.size() && i < ni.size(); ++i) {
    const std::string name = ni[i].value("scenario", "");
    for (const char* key : {"scenario", "scenario_hash", "robot_hash", "params_hash"}) {
      const std::string a = wi[i].is_object() ? wi[i].value(key, "") : "";
      const std::string b = ni[i].value(key, "");
      if (a != b)
        out.push_back("scenario " + std::to_string(i + 1) + " (" + name + ", " +
                      ni[i].value("file", "") + "): " + key + ": the journal's " + a +
                      ", now " + b);
    }
  }
  return out;
}

Journal ReadJournalLines(const std::string& path, const std::string& kind) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw model::InputError({path + ": cannot be read (" + std::strerror(errno) + ")"});
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Journal j;
  size_t pos = 0;
  for (int line = 1; pos < text.size(); ++line) {
    const size_t end = text.find('\n', pos);
    const bool last = end == std::string::npos || end + 1 == text.size();
    const std::string where = path + ":" + std::to_string(line);
    if (end == std::string::npos) {  // cut short by a kill: dropped
      j.torn_tail = true;
      break;
    }
    json doc = json::parse(text.begin() + pos, text.begin() + end, nullptr, false);
    if (doc.is_discarded()) {
      if (last) {
        j.torn_tail = true;
        break;
      }
      throw model::InputError(
          {where + ": not a JSON line (only the last line may be cut short)"});
    }
    if (line == 1) {
      if (!doc.is_object() || doc.value("journal", "") != kind)
        throw model::InputError({where + ": key journal: not an " + kind + " journal"});
      j.header = doc;
    } else {
      if (!doc.is_object())
        throw model::InputError({where + ": a record must be a JSON object"});
      j.records.push_back(doc);
      j.record_lines.push_back(line);
    }
    pos = end + 1;
    j.valid_bytes = static_cast<long>(pos);
  }
  if (j.header.is_null()) throw model::InputError({path + ":1: no header line (an empty journal)"});
  return j;
}

Journal ReadJournal(const std::string& path) {
  Journal j = ReadJournalLines(path, "apverify campaign");
  std::vector<std::string> errors;
  const json& header = j.header;
  const size_t scenarios =
      header.contains("inputs") && header["inputs"].is_array() ? header["inputs"].size() : 0;
  for (size_t k = 0; k < j.records.size(); ++k) {
    const json& doc = j.records[k];
    const std::string where = path + ":" + std::to_string(j.record_lines[k]);
    const int index = doc.contains("index") && doc["index"].is_number_integer()
                          ? doc["index"].get<int>()
                          : -1;
    if (index < 0 || static_cast<size_t>(index) >= scenarios) {
      errors.push_back(where + ": key index = " +
                       (doc.contains("index") ? doc["index"].dump() : std::string("(absent)")) +
                       "; must name a scenario of the header (0 to " +
                       std::to_string(static_cast<long>(scenarios) - 1) + ")");
    } else if (doc.value("scenario", "") != header["inputs"][index].value("scenario", "")) {
      errors.push_back(where + ": key scenario = " + doc.value("scenario", "") +
                       "; must be scenario " + std::to_string(index) + " of the header");
    }
  }
  if (!errors.empty()) throw model::InputError(errors);
  return j;
}

JournalWriter::JournalWriter(const std::string& path, const json* header, long keep_bytes)
    : path_(path) {
  const int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (header ? O_TRUNC : 0);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0)
    throw std::runtime_error(path + ": cannot be opened for writing (" + std::strerror(errno) +
                             ")");
  if (header == nullptr && ::ftruncate(fd_, keep_bytes) != 0)
    throw std::runtime_error(path + ": cannot be cut to its intact records (" +
                             std::strerror(errno) + ")");
  if (header != nullptr) {
    WriteLine(header->dump());
    // The new file's name durable too.
    const std::string dir = std::filesystem::path(path).parent_path().string();
    const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::Append(const json& record) { WriteLine(record.dump()); }

void JournalWriter::WriteLine(const std::string& line) {
  const std::string text = line + "\n";
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw std::runtime_error(path_ + ": cannot be written (" + std::strerror(errno) + ")");
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd_) != 0)
    throw std::runtime_error(path_ + ": cannot be synced (" + std::strerror(errno) + ")");
}

}  // namespace apverify::reports
