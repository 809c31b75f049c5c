#pragma once
/// @file
/// What `certify` and `check` share around the engine: the output folder
/// (cleared for a new run; for --resume its journal read back and compared
/// with this run), the journal written unit by unit, the note an unfinished
/// run leaves (OUT/INCOMPLETE.txt), and, under mpirun, the falsification
/// runs spread over the ranks (rank 0 writes every file).

#include <optional>
#include <string>

#include "analysis/certification/engine.h"
#include "verifier/task_pool.h"

namespace apverify::verifier {

struct CertifySession {
  std::string command;     ///< "certify" or "check"
  std::string config;      ///< the config's path (already defaulted)
  std::string out;         ///< the output folder
  bool out_given{false};   ///< --out was on the command line
  std::string resume;      ///< --resume DIR, or ""
  std::string junit;       ///< check's JUnit file (removed with the old outputs)
  bool plots{true};
  bool experiments{true}, rate_sweep{true};
  int threads{0};          ///< of the rate search (0: every core)
};

/// Runs the certification in `s.out` (s.resume's folder when resuming) on
/// every rank of `pool`. Rank 0 gets the evidence (the hooks' output folder
/// is `*out`), the other ranks std::nullopt once their part is done.
/// @throws model::InputError / UsageError for a bad config, folder or
/// journal (before anything is computed).
std::optional<analysis::Evidence> RunCertifySession(
    TaskPool& pool, const CertifySession& s, std::string* out,
    const std::function<analysis::CertificationHooks(const std::string& out)>& make_hooks);

/// Called once the outputs are written: the unfinished-run note goes.
void FinishCertifySession(const std::string& out);

}  // namespace apverify::verifier
