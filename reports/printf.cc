#include "reports/printf.h"

#include <cstdarg>
#include <cstdio>

namespace apverify::reports {

std::string Printf(const char* fmt, ...) {
  char buf[4096];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

}  // namespace apverify::reports
