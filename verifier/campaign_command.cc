// apverify campaign: the falsification benchmark protocol (ARCH-COMP) over a
// suite of scenarios; its runs spread over the ranks of an MPI job, a
// journal to resume it from, a counterexample corpus and the nights'
// history (docs/nightly.md).
#include <csignal>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "analysis/falsification/campaign.h"
#include "model/yaml_reader.h"
#include "reports/atomic_file.h"
#include "reports/campaign_journal.h"
#include "reports/campaign_outputs.h"
#include "reports/counterexample_io.h"
#include "reports/json_report.h"
#include "reports/printf.h"
#include "verifier/common.h"
#include "verifier/nightly.h"
#include "verifier/task_pool.h"

namespace apverify::verifier {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void OnStopSignal(int sig) { g_signal = sig; }

// SIGINT and SIGTERM set g_signal while it lives (the campaign then stops
// handing out runs and writes what is done); the old handlers come back.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// Removes what an earlier campaign wrote into OUT (its table, its summary,
// its journal and the counterexamples of its runs,
// OUT/SCENARIO/runN_counterexample.json), so that no old run's
// counterexample survives beside this run's results.
void ClearCampaignOutputs(const std::string& out) {
  std::error_code ec;
  fs::remove(out + "/campaign.csv", ec);
  fs::remove(out + "/summary.json", ec);
  fs::remove(out + "/" + reports::kJournalFile, ec);
  const std::string suffix = "_counterexample.json";
  std::vector<fs::path> files, dirs;
  for (const fs::directory_entry& dir : fs::directory_iterator(out, ec)) {
    if (!dir.is_directory(ec) || dir.is_symlink(ec)) continue;
    const size_t before = files.size();
    for (const fs::directory_entry& f : fs::directory_iterator(dir.path(), ec)) {
      const std::string name = f.path().filename().string();
      if (name.rfind("run", 0) == 0 && name.size() > suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
          f.is_regular_file(ec))
        files.push_back(f.path());
    }
    if (files.size() > before) dirs.push_back(dir.path());  // emptied below: removed then
  }
  for (const fs::path& f : files) fs::remove(f, ec);
  for (const fs::path& d : dirs)
    if (fs::is_empty(d, ec)) fs::remove(d, ec);
}

// What rank 0 sets up before any run: the output folder, the journal (new,
// or read back for --resume) and the runs it already holds.
struct Setup {
  std::unique_ptr<reports::JournalWriter> journal;
  std::map<std::pair<int, int>, analysis::CampaignRun> done;  // (scenario, run)
};

Setup Prepare(const CampaignOptions& o, const std::vector<analysis::Scenario>& scenarios) {
  Setup s;
  const json header = reports::JournalHeader(scenarios, o.campaign);
  const std::string path = o.out + "/" + reports::kJournalFile;
  if (o.resume.empty()) {
    reports::PrepareOutputFolder(o.out);
    ClearCampaignOutputs(o.out);
    s.journal = std::make_unique<reports::JournalWriter>(path, &header);
    for (const auto& sc : scenarios) reports::MakeDirectories(o.out + "/" + sc.name);
    return s;
  }
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw model::InputError({"--resume " + o.resume + ": no journal " + path +
                             " (a campaign writes it as it runs; start one without --resume)"});
  reports::PrepareOutputFolder(o.out, "--resume");
  const reports::Journal j = reports::ReadJournal(path);
  std::vector<std::string> diff = reports::JournalMismatches(j.header, header);
  if (!diff.empty()) {
    for (std::string& d : diff)
      d = "--resume " + o.resume + ": " + path + ": " + d +
          "; a campaign resumes only with the options and inputs it started with";
    throw model::InputError(diff);
  }
  const std::string version = j.header.value("version", "(not recorded)");
  if (version != reports::VersionString())
    Log("campaign: warning: " + path + " was written by " + version + ", this is " +
        reports::VersionString() + "; its runs are kept as they are");
  int line = 2;
  for (const json& rec : j.records) {
    analysis::CampaignRun run =
        reports::CampaignRunFromJson(rec, path + ":" + std::to_string(line++), o.campaign);
    if (run.run >= o.campaign.runs)
      throw model::InputError({path + ": key run = " + std::to_string(run.run) +
                               "; must be below --runs = " + std::to_string(o.campaign.runs)});
    s.done.emplace(std::make_pair(run.scenario, run.run), std::move(run));
  }
  if (j.torn_tail)
    Log("campaign: " + path + ": its last record was cut short (killed mid-write): dropped, "
        "that run is run again");
  Log(reports::Printf("campaign: resuming %s: %zu of %d runs done", o.out.c_str(),
                      s.done.size(), o.campaign.runs * static_cast<int>(scenarios.size())));
  s.journal = std::make_unique<reports::JournalWriter>(path, nullptr, j.valid_bytes);
  return s;
}

}  // namespace

int RunCampaign(CampaignOptions o) {
  TaskPool pool;
  const bool root = pool.rank() == 0;
  // From the start, on every rank: a signal before the runs stops before them;
  // under mpirun every rank gets mpirun's SIGTERM, and a rank that died of it
  // would make mpirun kill rank 0 before it wrote what is done (rank 0 ends
  // the job with MPI_Abort once written).
  const StopSignals signals;
  std::vector<analysis::Scenario> scenarios;
  const bool loaded = Collective(pool, true, "the suite", [&] {
    if (o.campaign.runs < 1)
      throw UsageError("--runs = " + std::to_string(o.campaign.runs) + "; must be >= 1");
    if (!o.resume.empty()) {
      if (o.out_given && fs::path(o.out).lexically_normal() != fs::path(o.resume).lexically_normal())
        throw UsageError("--out = " + o.out + " and --resume = " + o.resume +
                         "; a resumed campaign writes into the folder it resumes (give one)");
      o.out = o.resume;
    }
    ApplySearchFlags(o.flags, &o.campaign.search);
    scenarios = analysis::LoadSuite(analysis::SuiteFiles(o.suite), o.campaign.search);
  });
  if (!loaded) return kBadInput;
  Setup setup;
  NightlyState nightly;
  if (!Collective(pool, false, "the suite", [&] {
        nightly = PrepareNightly(o, scenarios);  // checks only: a bad one leaves OUT alone
        setup = Prepare(o, scenarios);
      }))
    return kBadInput;

  const int total = o.campaign.runs * static_cast<int>(scenarios.size());
  std::vector<int> tasks;  // id = scenario * runs + run, scenario major
  for (int id = 0; id < total; ++id)
    if (!setup.done.count({id / o.campaign.runs, id % o.campaign.runs})) tasks.push_back(id);
  // The corpus first, its entries spread over the ranks like the runs.
  bool complete = true;
  if (!o.corpus.empty()) {
    std::vector<std::string> files;
    if (root) files = CorpusReplayFiles(o.corpus);
    files = pool.Broadcast(files);
    std::vector<int> entries(files.size());
    for (size_t k = 0; k < files.size(); ++k) entries[k] = static_cast<int>(k);
    complete = pool.Run(
        entries, [&](int k) { return ReplayCorpusFile(files[k], o, scenarios).dump(); },
        [&](const TaskPool::Result& res) {
          if (res.failed) throw std::runtime_error("corpus " + files[res.task] + ": " + res.payload);
          RecordCorpusReplay(json::parse(res.payload), &nightly);
        },
        [] { return g_signal != 0; });
  }

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::mutex err_mutex;  // stderr: the local worker's progress and rank 0's lines
  std::unique_ptr<SearchProgress> progress;
  // One run, on whichever rank: its record and the files rank 0 writes.
  const TaskPool::Work work = [&](int id) {
    const int s = id / o.campaign.runs, r = id % o.campaign.runs;
    const analysis::Scenario& sc = scenarios[s];
    std::function<void(long, double)> on_progress;
    if (!pool.distributed())  // within a run: rewritten on a terminal, else every 10 s
      on_progress = [&, r](long done, double best) {
        std::lock_guard<std::mutex> lock(err_mutex);
        if (done == 1 || !progress)
          progress = std::make_unique<SearchProgress>(
              "campaign", o.campaign.search.budget,
              sc.name + " run " + std::to_string(r + 1) + "/" + std::to_string(o.campaign.runs),
              std::numeric_limits<long>::max(), 10, false);
        progress->Update(done, best);
      };
    const analysis::CampaignRun run = analysis::RunCampaignTask(sc, s, r, o.campaign, on_progress);
    json payload = {{"record", reports::CampaignRunToJson(sc.name, run)},
                    {"files", json::array()}};
    if (run.result.falsified) {
      analysis::Counterexample c = analysis::MakeCounterexample(sc, run.options, run.result);
      c.version = reports::VersionString();
      c.scenario_path = fs::absolute(sc.source).string();
      for (const auto& [path, text] : reports::CounterexampleFiles(
               o.out + "/" + sc.name + "/run" + std::to_string(r) + "_counterexample.json", c))
        payload["files"].push_back({path, text});
      if (!o.corpus.empty()) payload["corpus"] = CorpusEntry(o.corpus, sc, c);
    }
    return payload.dump();
  };
  long violations = 0, done_now = 0;
  for (const auto& [key, run] : setup.done) violations += run.result.falsified ? 1 : 0;
  std::vector<analysis::CampaignRun> runs;
  for (auto& [key, run] : setup.done) runs.push_back(std::move(run));
  const size_t resumed = runs.size();
  const auto on_result = [&](const TaskPool::Result& res) {
    if (res.failed)
      throw std::runtime_error("run " + std::to_string(res.task % o.campaign.runs) + " of " +
                               scenarios[res.task / o.campaign.runs].name + " on rank " +
                               std::to_string(res.rank) + ": " + res.payload);
    const json payload = json::parse(res.payload);
    analysis::CampaignRun run =
        reports::CampaignRunFromJson(payload["record"], "the result of rank " +
                                                            std::to_string(res.rank),
                                     o.campaign);
    const analysis::Scenario& sc = scenarios[run.scenario];
    // The counterexample before the journal's record: a record always has its file.
    if (!payload["files"].empty()) reports::MakeDirectories(o.out + "/" + sc.name);
    for (const json& f : payload["files"])
      reports::WriteFileAtomically(f[0].get<std::string>(), f[1].get<std::string>());
    if (payload.contains("corpus")) AddToCorpus(payload["corpus"], &nightly);
    setup.journal->Append(payload["record"]);
    ++done_now;
    violations += run.result.falsified ? 1 : 0;
    const size_t have = resumed + done_now;
    const double t = elapsed();
    const double left = t / done_now * static_cast<double>(tasks.size() - done_now);
    std::lock_guard<std::mutex> lock(err_mutex);
    progress.reset();
    if (tty) std::fprintf(stderr, "\r\033[K");
    Log(reports::CampaignRunLine(sc, run, o.campaign.runs, t) +
        reports::Printf(" [%zu/%d runs, %ld falsified, ~%.0f s left%s]", have, total, violations,
                        left,
                        pool.distributed()
                            ? reports::Printf(", rank %d of %d", res.rank, pool.size()).c_str()
                            : ""));
    runs.push_back(std::move(run));
  };
  if (complete) complete = pool.Run(tasks, work, on_result, [] { return g_signal != 0; });
  if (!root) return kOk;

  const analysis::CampaignResult r =
      analysis::SummarizeCampaign(scenarios.size(), o.campaign, std::move(runs));
  std::ostringstream csv;
  csv << reports::CampaignCsvHeader();
  for (const analysis::CampaignRun& run : r.runs) csv << reports::CampaignCsvRow(scenarios[run.scenario], run);
  std::cout << reports::CampaignSummaryText(scenarios, r, o.campaign.runs);
  json summary =
      reports::CampaignSummaryJson(scenarios, o.campaign, r, reports::CurrentProvenance());
  if (pool.distributed()) summary["ranks"] = pool.size();
  if (!o.resume.empty()) summary["resumed_runs"] = resumed;
  if (!complete)
    summary["interrupted"] = {{"signal", g_signal == SIGINT ? "SIGINT" : "SIGTERM"},
                              {"runs_done", r.runs.size()},
                              {"runs_total", total}};
  FinishNightly(o, scenarios, r, complete, &nightly, &summary);
  reports::WriteFileAtomically(o.out + "/campaign.csv", csv.str());
  reports::WriteJson(o.out + "/summary.json", summary);
  std::printf("wrote %s/campaign.csv and %s/summary.json\n", o.out.c_str(), o.out.c_str());
  if (!complete) {
    Log(reports::Printf("campaign: interrupted by %s: %zu of %d runs done, written; resume "
                        "with the same command and --resume %s (exit 3)",
                        g_signal == SIGINT ? "SIGINT" : "SIGTERM", r.runs.size(), total,
                        o.out.c_str()));
    setup.journal.reset();
    pool.Abandon(kIncomplete);  // a run in flight is abandoned with its thread
  }
  long incomplete = 0;
  for (const analysis::CampaignSummary& sm : r.summaries) incomplete += sm.numerical_failures;
  if (incomplete > 0) {
    Log("inconclusive: " + std::to_string(incomplete) +
        " simulations did not complete (exit 3)");
    return kIncomplete;
  }
  return kOk;
}

}  // namespace apverify::verifier
