#pragma once
// apverify tune: fits AP+ parameters to reachability targets (Ceres) and
// checks the fitted parameters with a falsification run.
#include <string>

namespace apverify::verifier {

struct TuneOptions {
  std::string config;            ///< tune config (YAML)
  std::string out{"out/tune"};   ///< folder of every output
  bool plots{true};              ///< render the sweep figure with gnuplot
  bool json{false};              ///< print tune.json
};
/// Exit 0: fitted and no violation found with the fitted parameters; 1: the
/// falsifier found one (or Ceres gave no usable solution); 2: bad input.
int RunTune(const TuneOptions& o);

}  // namespace apverify::verifier
