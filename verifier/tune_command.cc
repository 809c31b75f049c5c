// apverify tune: fits AP+ parameters to reachability targets (Ceres) and
// checks the fitted parameters with a falsification run and, by default, a
// certification of the chosen point. Every finished stage is journaled
// (OUT/tune_journal.jsonl): --resume finishes a killed run.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "analysis/certification/certify_config.h"
#include "analysis/tuning/tradeoff.h"
#include "analysis/tuning/tune_config.h"
#include "analysis/tuning/tune_run.h"
#include "model/robot_block.h"
#include "reports/atomic_file.h"
#include "reports/campaign_journal.h"
#include "reports/certify_journal.h"
#include "reports/json_report.h"
#include "reports/printf.h"
#include "reports/tune_journal.h"
#include "reports/tune_outputs.h"
#include "verifier/common.h"

namespace apverify::verifier {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The certification config the fitted one derives from: the one given, or
// the shipped default for the built-in M545; "" (with a note) when there is
// none of the tuned robot. @throws model::InputError for a given config that
// runs another robot.
std::string CertifyTemplate(const TuneOptions& o, const analysis::TuneConfig& c) {
  const std::string path = o.certify_config.empty() ? DefaultCertifyConfig() : o.certify_config;
  const analysis::CertifyConfig t = analysis::LoadCertifyConfig(path);
  if (model::SameRobotSource(t.robot_source, c.base.robot_source)) return path;
  const std::string why = "the certification config " + path + " runs the robot " +
                          model::DescribeRobotSource(t.robot_source) + ", the tuned one is " +
                          model::DescribeRobotSource(c.base.robot_source);
  if (!o.certify_config.empty())
    throw model::InputError({"--certify-config = " + o.certify_config + ": " + why});
  Log("tune: note: no fitted_certify.yaml: " + why + " (give --certify-config FILE)");
  return "";
}

// The note an unfinished tune leaves in its folder.
std::string IncompleteNote(const TuneOptions& o, const analysis::TuneConfig& c,
                           const std::set<std::string>& done, const std::string& out) {
  long points = 0;
  for (const std::string& k : done) points += k.rfind("tradeoff/", 0) == 0 ? 1 : 0;
  std::string t =
      "This folder holds a tune run that has not finished: report.html and tune.json are "
      "written only when every stage is done.\n\nDone (in " +
      std::string(reports::kTuneJournalFile) + "):\n";
  t += std::string("  the metrics, the fit, the sweep and the falsification: ") +
       (done.count("main") ? "done" : "not done") + "\n";
  if (!c.tradeoff.margins.empty())
    t += reports::Printf("  trade-off: %ld of %zu points\n", points,
                         analysis::TradeoffMargins(c).size());
  if (o.certify)
    t += "  the chosen point's certification (certify/): see certify/INCOMPLETE.txt if it "
         "started\n";
  t += "\nMissing: everything not listed as done above.\nTo finish it (the stages done are not "
       "run again):\n  apverify tune " + analysis::ShellQuote(o.config) + " --resume " +
       analysis::ShellQuote(out) + "\n";
  return t;
}

}  // namespace

int RunTune(const TuneOptions& o) {
  if (!o.resume.empty() && o.out_given &&
      fs::path(o.out).lexically_normal() != fs::path(o.resume).lexically_normal())
    throw UsageError("--out = " + o.out + " and --resume = " + o.resume +
                     "; a resumed tune writes into the folder it resumes (give one)");
  const std::string out = o.resume.empty() ? o.out : o.resume;
  const analysis::TuneConfig c = analysis::LoadTuneConfig(o.config);
  const std::string certify_template = CertifyTemplate(o, c);
  const json header = reports::TuneJournalHeader(c, o.plots, o.certify, certify_template);
  const std::string journal_path = out + "/" + reports::kTuneJournalFile;
  const std::string note_path = out + "/" + reports::kIncompleteFile;
  std::map<std::string, std::pair<json, std::string>> recorded;  // unit -> (stage, where)
  std::set<std::string> done;
  std::unique_ptr<reports::JournalWriter> writer;
  std::error_code ec;
  if (o.resume.empty()) {
    reports::PrepareOutputFolder(out);
    // Nothing of an earlier run may pass for this one's.
    for (const char* f : {"report.html", "tune.json", "counterexample.json"})
      fs::remove(out + "/" + std::string(f), ec);
    fs::remove_all(out + "/certify", ec);
    writer = std::make_unique<reports::JournalWriter>(journal_path, &header);
  } else {
    if (!fs::is_regular_file(journal_path))
      throw model::InputError({"--resume " + o.resume + ": no journal " + journal_path +
                               " (tune writes it as it runs; start one without --resume)"});
    reports::PrepareOutputFolder(out, "--resume");
    const reports::Journal j = reports::ReadJournalLines(journal_path, "apverify tune");
    std::vector<std::string> diff = reports::TuneJournalMismatches(j.header, header);
    if (!diff.empty()) {
      for (std::string& d : diff)
        d = "--resume " + o.resume + ": " + journal_path + ": " + d +
            "; a tune resumes only with the config, inputs and options it started with";
      throw model::InputError(diff);
    }
    for (size_t k = 0; k < j.records.size(); ++k) {
      const json& r = j.records[k];
      const std::string where = journal_path + ":" + std::to_string(j.record_lines[k]);
      if (!r.contains("unit") || !r["unit"].is_string() || !r.contains("stage"))
        throw model::InputError({where + ": key unit: a record needs a unit and a stage"});
      recorded[r["unit"].get<std::string>()] = {r["stage"], where};
      done.insert(r["unit"].get<std::string>());
    }
    for (const char* f : {"report.html", "tune.json"}) fs::remove(out + "/" + std::string(f), ec);
    writer = std::make_unique<reports::JournalWriter>(journal_path, nullptr, j.valid_bytes);
    Log(reports::Printf("tune: resuming %s: %zu stages from the journal%s", out.c_str(),
                        recorded.size(),
                        j.torn_tail ? " (a record cut short by the kill dropped)" : ""));
  }
  reports::WriteFileAtomically(note_path, IncompleteNote(o, c, done, out));
  const auto record = [&](const std::string& unit, const json& stage) {
    writer->Append({{"unit", unit}, {"stage", stage}});
    done.insert(unit);
    reports::WriteFileAtomically(note_path, IncompleteNote(o, c, done, out));
  };

  std::string picked;
  for (const auto& f : c.problem.free)
    picked += std::string(picked.empty() ? "" : ", ") + analysis::ToString(f.param);
  Log("tune " + c.name + ": fitting " + picked + " on " + c.base_path + " (seed " +
      std::to_string(c.seed) + ")");
  analysis::TuneRunHooks hooks;
  hooks.on_stage = Log;
  hooks.recall_main = [&](analysis::TuneRunResult* r) {
    const auto it = recorded.find("main");
    if (it == recorded.end()) return false;
    reports::TuneMainFromJson(it->second.first, it->second.second, r);
    return true;
  };
  hooks.record_main = [&](const analysis::TuneRunResult& r) {
    record("main", reports::TuneMainToJson(r));
  };
  hooks.recall_point = [&](size_t i, analysis::TradeoffPoint* p) {
    const auto it = recorded.find("tradeoff/" + std::to_string(i));
    if (it == recorded.end()) return false;
    *p = reports::TradeoffPointFromJson(it->second.first, it->second.second);
    return true;
  };
  hooks.record_point = [&](size_t i, const analysis::TradeoffPoint& p) {
    record("tradeoff/" + std::to_string(i), reports::TradeoffPointToJson(p));
  };
  const analysis::TuneRunResult r = analysis::RunTuning(c, hooks);
  reports::TuneOutputs w =
      reports::WriteTuneOutputs(c, o.config, r, out, certify_template, o.plots);
  if (w.fitted_certify && o.certify && r.fit.usable) {
    Log("tune: certifying the chosen point (" + out + "/fitted_certify.yaml) into " + out +
        "/certify");
    CertifyOptions co;
    co.config = out + "/fitted_certify.yaml";
    co.out = out + "/certify";
    co.plots = o.plots;
    co.print = false;
    // A resumed tune resumes the certification it had started.
    if (!o.resume.empty() &&
        fs::is_regular_file(co.out + "/" + std::string(reports::kCertifyJournalFile)))
      co.resume = co.out;
    w.certify_verdict = RunCertify(co) == kOk ? "pass" : "fail";
    w.certify_report = "certify/report.html";
  }
  const reports::Provenance provenance = reports::CurrentProvenance();
  reports::WriteFileAtomically(out + "/report.html",
                               reports::TuneReportHtml(c, o.config, r, w, out, provenance));
  const auto j = reports::TuneJson(c, o.config, r, w, out, provenance);
  reports::WriteJson(out + "/tune.json", j);
  fs::remove(note_path, ec);
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << reports::TuneSummaryText(c, r, w, out);
  return r.held && r.fit.usable && w.certify_verdict != "fail" ? kOk : kFailed;
}

}  // namespace apverify::verifier
