#pragma once
/// @file
/// printf into a std::string, for the reports' console summaries.

#include <string>

namespace apverify::reports {

/// The text printf would write (at most 4 KiB per call).
std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace apverify::reports
