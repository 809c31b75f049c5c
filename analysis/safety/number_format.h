#pragma once
/// @file
/// Numbers in the tool's messages and text outputs, written once: the
/// shortest text that reads back as the same double (so a message shows the
/// value as the file had it), a fixed number of decimals for tables, or a
/// few significant digits for summaries.

#include <string>

namespace apverify::analysis {

/// The shortest decimal text that parses back to exactly `x` ("0.1",
/// "6800", "1e-320"); "nan", "inf", "-inf" for non-finite values.
std::string FormatNumber(double x);

/// `x` with `digits` decimals ("3.14"). Non-finite values: `nonfinite` if
/// given, else "–" (NaN), "∞" or "−∞".
std::string FormatFixed(double x, int digits, const char* nonfinite = nullptr);

/// `x` with `digits` significant digits (printf's %g: "0.1561", "1e-09");
/// non-finite values as FormatFixed writes them.
std::string FormatSignificant(double x, int digits = 4);

}  // namespace apverify::analysis
