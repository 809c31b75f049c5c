#include "analysis/safety/number_format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace apverify::analysis {
namespace {

std::string NonFinite(double x) { return std::isnan(x) ? "–" : (x > 0 ? "∞" : "−∞"); }

}  // namespace

std::string FormatNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string FormatFixed(double x, int digits, const char* nonfinite) {
  if (!std::isfinite(x)) return nonfinite ? nonfinite : NonFinite(x);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string FormatSignificant(double x, int digits) {
  if (!std::isfinite(x)) return NonFinite(x);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace apverify::analysis
