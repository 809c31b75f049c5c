#include "analysis/falsification/campaign.h"
#include "analysis/falsification/sampled_data_gate.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/statistics.h"
#include "model/bounded_file.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

namespace fs = std::filesystem;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Folds one run into its scenario's summary.
void Add(const CampaignRun& run, CampaignSummary* s, std::vector<double>* sims) {
  const FalsifierResult& res = run.result;
  s->wall_time_s += run.wall_time_s;
  s->best_rho = std::min(s->best_rho, res.best.robustness.rho);
  s->uniform_samples += res.uniform_samples;
  s->uniform_violations += res.uniform_violations;
  s->uniform_incomplete += res.uniform_incomplete;
  s->rejected_starts += res.rejected_starts;
  s->saturated_runs += res.saturated_runs;
  s->invalid_runs += res.invalid_runs;
  s->numerical_failures += res.numerical_failures;
  if (!res.falsified) return;
  ++s->falsified_runs;
  sims->push_back(static_cast<double>(res.first_violation_simulations));
  ++s->classifications[res.classification];
  ++s->margins[res.best.robustness.broken];
}

}  // namespace

std::vector<std::string> SuiteFiles(const std::string& suite) {
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(suite, ec)) {
    for (const auto& e : fs::directory_iterator(suite))
      if (e.path().extension() == ".yaml") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  } else if (fs::path(suite).extension() == ".yaml") {
    if (!fs::exists(suite)) throw model::InputError({suite + ": no such scenario file"});
    files.push_back(suite);
  } else {
    std::string text;
    try {
      text = model::ReadBoundedFile(suite, model::kMaxTextFileBytes);
    } catch (const model::FileError& e) {
      throw model::InputError({std::string(e.what()) +
                               " (the suite: a folder, a .yaml file or a list of files)"});
    }
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      line.erase(0, line.find_first_not_of(" \t"));
      line.erase(line.find_last_not_of(" \t\r") + 1);
      if (line.empty() || line[0] == '#') continue;
      fs::path p(line);
      if (p.is_relative()) p = fs::path(suite).parent_path() / p;
      if (!fs::exists(p))
        throw model::InputError({suite + ":" + std::to_string(n) + ": " + line + "; no such file"});
      files.push_back(p.string());
    }
  }
  if (files.empty())
    throw model::InputError({suite + ": the suite holds no scenario (.yaml) files"});
  return files;
}

std::vector<Scenario> LoadSuite(const std::vector<std::string>& files,
                                const FalsifierOptions& search) {
  std::vector<Scenario> scenarios;
  std::vector<std::string> errors;
  for (const auto& f : files) {
    try {
      Scenario s = SearchScenario(LoadScenario(f), search);
      const InputMapping check(s, *s.model, search.space);
      AttachSampledData(&s);  // its runs classified against the bound at its rate
      scenarios.push_back(s);
    } catch (const model::InputError& e) {
      errors.insert(errors.end(), e.messages().begin(), e.messages().end());
    } catch (const std::invalid_argument& e) {
      errors.push_back(f + ": " + e.what());
    }
  }
  if (!errors.empty()) throw model::InputError(errors);
  return scenarios;
}

void CheckCampaignOptions(const CampaignOptions& o) {
  if (o.runs < 1)
    throw std::invalid_argument("runs = " + std::to_string(o.runs) + "; must be >= 1");
  const std::vector<OptionViolation> bad = o.search.Validate();
  if (!bad.empty())
    throw std::invalid_argument(bad.front().field + " = " + bad.front().value + "; " +
                                bad.front().rule);
}

CampaignRun RunCampaignTask(const Scenario& sc, int index, int r, const CampaignOptions& o,
                            const std::function<void(long, double)>& on_progress) {
  CampaignRun run;
  run.scenario = index;
  run.run = r;
  run.seed = DeriveSeed(o.search.seed, static_cast<uint64_t>(r));
  run.options = o.search;
  run.options.seed = run.seed;
  run.options.on_progress = on_progress;
  const auto start = std::chrono::steady_clock::now();
  run.result = Falsify(sc, run.options);
  run.wall_time_s = Seconds(start);
  run.options.on_progress = nullptr;
  return run;
}

CampaignResult SummarizeCampaign(size_t num_scenarios, const CampaignOptions& o,
                                 std::vector<CampaignRun> runs) {
  std::stable_sort(runs.begin(), runs.end(), [](const CampaignRun& a, const CampaignRun& b) {
    return a.scenario != b.scenario ? a.scenario < b.scenario : a.run < b.run;
  });
  CampaignResult out;
  out.runs = std::move(runs);
  out.summaries.resize(num_scenarios);
  size_t next = 0;
  for (size_t s = 0; s < num_scenarios; ++s) {
    CampaignSummary& summary = out.summaries[s];
    std::vector<double> sims;
    for (; next < out.runs.size() && out.runs[next].scenario == static_cast<int>(s); ++next) {
      ++summary.runs;
      Add(out.runs[next], &summary, &sims);
    }
    if (!sims.empty()) {
      summary.mean_simulations = 0;
      for (double x : sims) summary.mean_simulations += x / sims.size();
    }
    summary.median_simulations = Median(sims);
    // An unbiased sample only where runs did not stop at a violation among
    // the uniform samples; incomplete ones count as violations.
    if (summary.uniform_samples > 0 && (o.search.keep_going || summary.uniform_violations == 0))
      summary.clopper_pearson_upper_95 = ClopperPearsonUpper(
          summary.uniform_samples, summary.uniform_violations + summary.uniform_incomplete);
  }
  return out;
}

CampaignResult RunCampaign(const std::vector<Scenario>& scenarios, const CampaignOptions& o,
                           const CampaignHooks& hooks) {
  CheckCampaignOptions(o);
  std::vector<CampaignRun> runs;
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const Scenario& sc = scenarios[s];
    for (int r = 0; r < o.runs; ++r) {
      std::function<void(long, double)> progress;
      if (hooks.on_progress)
        progress = [&](long done, double best) { hooks.on_progress(sc, r, done, best); };
      CampaignRun run = RunCampaignTask(sc, static_cast<int>(s), r, o, progress);
      if (hooks.on_run) hooks.on_run(sc, run);
      runs.push_back(std::move(run));
    }
  }
  return SummarizeCampaign(scenarios.size(), o, std::move(runs));
}

}  // namespace apverify::analysis
