#include "verifier/certify_session.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <utility>

#include "analysis/certification/certify_config.h"
#include "reports/atomic_file.h"
#include "reports/campaign_journal.h"
#include "reports/certify_journal.h"
#include "reports/counterexample_io.h"
#include "reports/printf.h"
#include "reports/provenance.h"
#include "reports/tune_journal.h"
#include "verifier/common.h"

namespace apverify::verifier {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Removes what an earlier certify or check left in OUT (both write into the
// same kind of folder), so that a run that fails midway, or a check after a
// certify, cannot leave an old verdict, report or counterexample behind.
// A resumed run keeps what its journal's units wrote.
void ClearOutputs(const std::string& out, const std::string& junit, bool resuming) {
  std::error_code ec;
  for (const char* f : {"evidence.json", "junit.xml", "report.html"})
    fs::remove(out + "/" + f, ec);
  if (!junit.empty()) fs::remove(junit, ec);
  if (resuming) return;
  fs::remove(out + "/" + reports::kCertifyJournalFile, ec);
  fs::remove(out + "/" + reports::kIncompleteFile, ec);
  for (const char* d : {"counterexamples", "figures", "experiments"})
    fs::remove_all(out + "/" + d, ec);
}

// The units a config has, by stage, for the unfinished-run note.
std::string IncompleteNote(const CertifySession& s, const analysis::CertifyConfig& c,
                           const std::set<std::string>& done, const std::string& out) {
  long suite = 0, fal = 0, rates = 0, probes = 0;
  bool experiments = false;
  for (const std::string& k : done) {
    if (k.rfind("suite/", 0) == 0) ++suite;
    if (k.rfind("falsification/", 0) == 0) ++fal;
    if (k.rfind("rate/", 0) == 0) (k.find("/bisection") != std::string::npos ? probes : rates)++;
    if (k == "experiments") experiments = true;
  }
  const long fal_total = static_cast<long>(c.falsification.scenarios.size() *
                                           c.falsification.optimizers.size()) *
                         c.falsification.runs;
  std::string t =
      "This folder holds a " + s.command + " run that has not finished: there is no verdict.\n"
      "report.html, evidence.json and junit.xml are written only when every stage is done.\n\n"
      "Done (in " + std::string(reports::kCertifyJournalFile) + "):\n";
  t += reports::Printf("  scenario suite: %ld of %zu runs\n", suite, c.scenarios.size());
  if (s.experiments && c.experiments)
    t += std::string("  comparison experiments: ") + (experiments ? "done" : "not done") + "\n";
  t += reports::Printf("  falsification: %ld of %ld runs\n", fal, fal_total);
  if (s.rate_sweep && !c.rate_sweep.rates.empty())
    t += reports::Printf(
        "  control-rate search: %ld of %zu rates of the sweep, %ld of at most %d bisection "
        "probes\n",
        rates, c.rate_sweep.rates.size(), probes, c.rate_sweep.max_probes);
  t += "\nMissing: everything not listed as done above, and the verdict.\n"
       "To finish it (the units done are not run again):\n  apverify " + s.command + " " +
       analysis::ShellQuote(s.config) + " --resume " + analysis::ShellQuote(out) + "\n";
  return t;
}

// The rate search's runs over the ranks of an MPI job, after the
// falsification stage: rank 0 announces each rate's search (the rate exactly,
// the kind), every rank takes runs of it, and "done" ends the stage. A run
// travels as its falsifier result (exact), its replay verdict and why.
constexpr char kRatesDone[] = "done";

std::string RateRunPayload(const analysis::RateRun& r) {
  return json{{"result", reports::FalsifierResultToJson(r.result)},
              {"reproduced", r.reproduced},
              {"disagreement", r.disagreement}}
      .dump();
}

analysis::RateRun RateRunFromPayload(const std::string& payload, const std::string& where) {
  const json j = json::parse(payload);
  analysis::RateRun r;
  r.result = reports::FalsifierResultFromJson(j.at("result"), where);
  r.reproduced = j.at("reproduced").get<bool>();
  r.disagreement = j.at("disagreement").get<std::string>();
  return r;
}

// Another rank's share of the rate search, until rank 0 says done.
void ServeRateRuns(TaskPool& pool, const analysis::Certification& cert) {
  for (;;) {
    const std::vector<std::string> m = pool.Broadcast({});
    if (m.size() != 3 || m[0] != "rate") return;
    const double rate = std::strtod(m[1].c_str(), nullptr);  // hexadecimal: exact
    const auto kind = static_cast<analysis::RateProbe>(std::stoi(m[2]));
    pool.Run(
        {}, [&](int run) { return RateRunPayload(cert.RunRateSearchRun(rate, kind, run)); }, {},
        [] { return false; });
  }
}

}  // namespace

std::optional<analysis::Evidence> RunCertifySession(
    TaskPool& pool, const CertifySession& s, std::string* out_ptr,
    const std::function<analysis::CertificationHooks(const std::string&)>& make_hooks) {
  const bool root = pool.rank() == 0;
  std::string& out = *out_ptr;
  out = s.out;
  analysis::CertifyConfig config;
  if (!Collective(pool, true, "the certification config", [&] {
        if (!s.resume.empty()) {
          if (s.out_given &&
              fs::path(s.out).lexically_normal() != fs::path(s.resume).lexically_normal())
            throw UsageError("--out = " + s.out + " and --resume = " + s.resume + "; a resumed " +
                             s.command + " writes into the folder it resumes (give one)");
          out = s.resume;
        }
        // Before anything is computed; created once loaded.
        if (root && s.resume.empty()) reports::CheckOutputFolder(out);
        config = analysis::LoadCertifyConfig(s.config);
      }))
    return std::nullopt;

  analysis::CertificationOptions co;
  co.command = s.command;
  co.out = out;
  co.experiments = s.experiments;
  co.rate_sweep = s.rate_sweep;
  co.threads = s.threads;
  const std::string journal_path = out + "/" + reports::kCertifyJournalFile;
  const std::string note_path = out + "/" + reports::kIncompleteFile;
  std::unique_ptr<reports::JournalWriter> writer;
  std::map<std::string, std::pair<json, std::string>> recorded;  // key -> (part, where)
  std::set<std::string> done;
  if (!Collective(pool, false, "the certification config", [&] {
        const json header = reports::CertifyJournalHeader(
            config, {s.command, s.experiments, s.rate_sweep, s.plots});
        if (s.resume.empty()) {
          reports::PrepareOutputFolder(out);
          ClearOutputs(out, s.junit, false);
          writer = std::make_unique<reports::JournalWriter>(journal_path, &header);
        } else {
          if (!fs::is_regular_file(journal_path))
            throw model::InputError({"--resume " + s.resume + ": no journal " + journal_path +
                                     " (" + s.command + " writes it as it runs; start one "
                                     "without --resume)"});
          reports::PrepareOutputFolder(out, "--resume");
          const reports::Journal j = reports::ReadJournalLines(journal_path, "apverify certify");
          std::vector<std::string> diff = reports::CertifyJournalMismatches(j.header, header);
          if (!diff.empty()) {
            for (std::string& d : diff)
              d = "--resume " + s.resume + ": " + journal_path + ": " + d + "; a " + s.command +
                  " resumes only with the config, inputs and options it started with";
            throw model::InputError(diff);
          }
          for (size_t k = 0; k < j.records.size(); ++k) {
            const json& r = j.records[k];
            const std::string where = journal_path + ":" + std::to_string(j.record_lines[k]);
            if (!r.contains("unit") || !r["unit"].is_string() || !r.contains("part"))
              throw model::InputError({where + ": key unit: a record needs a unit and a part"});
            recorded[r["unit"].get<std::string>()] = {r["part"], where};
            done.insert(r["unit"].get<std::string>());
          }
          ClearOutputs(out, s.junit, true);
          writer = std::make_unique<reports::JournalWriter>(journal_path, nullptr, j.valid_bytes);
          Log(reports::Printf("%s: resuming %s: %zu units from the journal%s", s.command.c_str(),
                              out.c_str(), recorded.size(),
                              j.torn_tail ? " (a record cut short by the kill dropped)" : ""));
        }
        reports::WriteFileAtomically(note_path, IncompleteNote(s, config, done, out));
      }))
    return std::nullopt;

  // Every file a unit's counterexamples make, written by rank 0.
  const auto payload = [&out](const analysis::EvidencePart& part) {
    json p = {{"part", reports::EvidencePartToJson(part)}, {"files", json::array()}};
    for (const auto& [file, c] : part.counterexamples) {
      analysis::Counterexample cx = c;
      cx.version = reports::VersionString();
      for (const auto& [path, text] : reports::CounterexampleFiles(out + "/" + file, cx))
        p["files"].push_back({path, text});
    }
    return p.dump();
  };

  if (!root) {  // this rank's share of the falsification stage and the rate search
    analysis::Certification cert(config, co, {});
    pool.Run(
        {}, [&](int u) { return payload(cert.RunFalsificationUnit(u, false)); }, {},
        [] { return false; });
    ServeRateRuns(pool, cert);
    return std::nullopt;
  }

  analysis::CertificationHooks hooks = make_hooks(out);
  hooks.recall = [&](const std::string& key, analysis::EvidencePart* part) {
    const auto it = recorded.find(key);
    if (it == recorded.end()) return false;
    *part = reports::EvidencePartFromJson(it->second.first, it->second.second);
    return true;
  };
  hooks.record = [&](const std::string& key, const analysis::EvidencePart& part) {
    writer->Append({{"unit", key}, {"part", reports::EvidencePartToJson(part)}});
    done.insert(key);
    reports::WriteFileAtomically(note_path, IncompleteNote(s, config, done, out));
  };
  if (pool.distributed())
    hooks.distribute = [&](const std::vector<int>& units,
                           const std::function<analysis::EvidencePart(int)>& run,
                           const std::function<void(int, analysis::EvidencePart)>& finished) {
      const auto start = std::chrono::steady_clock::now();
      size_t n = 0;
      long violations = 0;
      pool.Run(
          units, [&](int u) { return payload(run(u)); },
          [&](const TaskPool::Result& res) {
            if (res.failed)
              throw std::runtime_error("falsification run " + std::to_string(res.task + 1) +
                                       " on rank " + std::to_string(res.rank) + ": " +
                                       res.payload);
            const json p = json::parse(res.payload);
            if (!p["files"].empty()) reports::MakeDirectories(out + "/counterexamples");
            // The counterexamples before the journal's record: a record has its files.
            for (const json& f : p["files"])
              reports::WriteFileAtomically(f[0].get<std::string>(), f[1].get<std::string>());
            analysis::EvidencePart part = reports::EvidencePartFromJson(
                p["part"], "the result of rank " + std::to_string(res.rank));
            for (const std::string& line : part.log) Log(s.command + ": " + line);
            for (const auto& f : part.falsification) violations += f.falsified ? 1 : 0;
            finished(res.task, std::move(part));
            ++n;
            const double t =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            Log(reports::Printf("%s: [%zu/%zu falsification runs, %ld falsified, ~%.0f s left, "
                                "rank %d of %d]",
                                s.command.c_str(), n, units.size(), violations,
                                t / static_cast<double>(n) * static_cast<double>(units.size() - n),
                                res.rank, pool.size()));
          },
          [] { return false; });
    };
  if (pool.distributed())
    hooks.distribute_rate_runs = [&](double rate, analysis::RateProbe kind, int n,
                                     const std::function<analysis::RateRun(int)>& one) {
      char exact[40];
      std::snprintf(exact, sizeof exact, "%a", rate);
      pool.Broadcast({"rate", exact, std::to_string(static_cast<int>(kind))});
      std::vector<int> tasks(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) tasks[static_cast<size_t>(i)] = i;
      std::vector<analysis::RateRun> runs(static_cast<size_t>(n));
      pool.Run(
          tasks, [&](int run) { return RateRunPayload(one(run)); },
          [&](const TaskPool::Result& res) {
            const std::string where = "rate search run " + std::to_string(res.task) +
                                      " at " + exact + " Hz on rank " + std::to_string(res.rank);
            if (res.failed) throw std::runtime_error(where + ": " + res.payload);
            runs[static_cast<size_t>(res.task)] = RateRunFromPayload(res.payload, where);
          },
          [] { return false; });
      return runs;
    };
  analysis::Evidence e = analysis::RunCertification(config, co, hooks);
  if (pool.distributed()) pool.Broadcast({kRatesDone});  // the other ranks' rate stage ends
  return e;
}

void FinishCertifySession(const std::string& out) {
  std::error_code ec;
  fs::remove(out + "/" + reports::kIncompleteFile, ec);
}

}  // namespace apverify::verifier
