#pragma once
// What the commands share: the usage error, the search flags onto the
// options, and the progress lines on stderr.
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "analysis/falsification/options.h"
#include "model/robot_model.h"
#include "model/robot_source.h"
#include "verifier/commands.h"

namespace apverify::verifier {

/// A bad command-line value; main prints it and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The robot of `flags` (the built-in M545 when flags.robot is empty).
/// @throws UsageError for a --freeze that is not JOINT=NUMBER.
model::RobotSource SourceOf(const RobotFlags& flags);
/// Loads the robot of `flags` (model::LoadRobot) and builds its model.
/// @throws model::InputError listing every problem of its files.
std::unique_ptr<model::RobotModel> LoadModel(const RobotFlags& flags);

/// The search flags' names parsed into `options`, then every rule of
/// FalsifierOptions::Validate checked. @throws UsageError naming each flag
/// (--field-name), its value and the rule.
void ApplySearchFlags(const SearchFlags& flags, analysis::FalsifierOptions* options);

/// Rewrites one progress line on stderr when it is a terminal ("label 3/10").
void ProgressLine(const std::string& label, long done, long total, const std::string& extra = "");

/// The progress of a budgeted search (falsify, campaign, certify) on stderr:
/// "LABEL done/total simulations[ of CONTEXT], best rho = R, T s, at most L s
/// left". On a terminal one line rewritten in place; otherwise a new line
/// whenever `every_sims` simulations or `every_s` seconds have passed since
/// the last one, and (if `line_at_end`) when the budget is spent.
class SearchProgress {
 public:
  SearchProgress(std::string label, long total, std::string context = "",
                 long every_sims = 25, double every_s = 5, bool line_at_end = true);
  void Update(long done, double best_rho);
  bool tty() const { return tty_; }

 private:
  std::string label_, context_;
  long total_, every_sims_;
  double every_s_;
  bool line_at_end_, tty_;
  std::chrono::steady_clock::time_point start_;
  long last_done_{0};
  double last_elapsed_{0};
};

/// A line on stderr, flushed.
void Log(const std::string& line);

}  // namespace apverify::verifier
