#pragma once
#include <string>

namespace apverify::reports {

/// Where a result came from: recorded in every output file.
struct Provenance {
  std::string tool{"apverify"};
  std::string version;     ///< the project's version
  std::string git_commit;  ///< the commit it was built from ("unknown" outside git)
  std::string date_utc;    ///< ISO 8601 time of the run
  std::string machine;     ///< host name and core count
};

/// The provenance of a run starting now.
Provenance CurrentProvenance();
/// "apverify 0.1.0 (commit abc123)".
std::string VersionString();

}  // namespace apverify::reports
