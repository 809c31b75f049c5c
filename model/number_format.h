#pragma once
/// @file
/// Numbers in the tool's messages and text outputs, written once: the
/// shortest text that reads back as the same double (so a message shows the
/// value as the file had it), a fixed number of decimals for tables, or a
/// few significant digits for summaries. Header only: the safety laws use it
/// without linking the model.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

namespace apverify::model {

/// The shortest decimal text that parses back to exactly `x` ("0.1",
/// "6800", "1e-320"; "0" for -0 too); "nan", "inf", "-inf" for non-finite
/// values.
inline std::string FormatNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == 0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

namespace internal {
inline std::string NonFinite(double x) { return std::isnan(x) ? "–" : (x > 0 ? "∞" : "−∞"); }
}  // namespace internal

/// `x` with `digits` decimals ("3.14"). Non-finite values: `nonfinite` if
/// given, else "–" (NaN), "∞" or "−∞".
inline std::string FormatFixed(double x, int digits, const char* nonfinite = nullptr) {
  if (!std::isfinite(x)) return nonfinite ? nonfinite : internal::NonFinite(x);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

/// `x` with `digits` significant digits (printf's %g: "0.1561", "1e-09");
/// non-finite values as FormatFixed writes them.
inline std::string FormatSignificant(double x, int digits = 4) {
  if (!std::isfinite(x)) return internal::NonFinite(x);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// A number for a CSV field: `out << CsvNumber{x}` writes x with the
/// stream's formatting, or nothing (an empty field) when x is NaN or
/// infinite, so that no CSV the tool writes holds a non-finite number
/// (docs/formats.md).
struct CsvNumber {
  double x;
};
inline std::ostream& operator<<(std::ostream& out, CsvNumber n) {
  if (std::isfinite(n.x)) out << n.x;
  return out;
}

}  // namespace apverify::model
