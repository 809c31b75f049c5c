// apverify history: the nights' trend of campaign --history.
#include <cstdio>

#include "reports/atomic_file.h"
#include "reports/history.h"
#include "reports/plots.h"
#include "verifier/commands.h"
#include "verifier/common.h"

namespace apverify::verifier {

int RunHistory(HistoryOptions o) {
  reports::CheckOutputFolder(o.out);
  const std::vector<reports::Night> nights = reports::ReadHistory(o.file);
  if (o.plots && !reports::GnuplotAvailable())
    throw UsageError("gnuplot is missing (Debian package gnuplot-nox); install it or give "
                     "--no-plots");
  reports::PrepareOutputFolder(o.out);
  for (const std::string& f : reports::WriteHistoryReport(nights, o.file, o.out, o.plots))
    std::printf("wrote %s\n", f.c_str());
  return kOk;
}

}  // namespace apverify::verifier
