#include "reports/provenance.h"

#include <ctime>
#include <thread>

#include <unistd.h>

#ifndef APVERIFY_VERSION
#define APVERIFY_VERSION "0.0.0"
#endif
#include "git_commit.h"  // APVERIFY_GIT_COMMIT, written at build time

namespace apverify::reports {

Provenance CurrentProvenance() {
  Provenance p;
  p.version = APVERIFY_VERSION;
  p.git_commit = APVERIFY_GIT_COMMIT;
  char buf[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  p.date_utc = buf;
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  p.machine = std::string(host) + ", " + std::to_string(std::thread::hardware_concurrency()) +
              " cores";
  return p;
}

std::string VersionString() {
  return std::string("apverify ") + APVERIFY_VERSION + " (commit " + APVERIFY_GIT_COMMIT + ")";
}

}  // namespace apverify::reports
