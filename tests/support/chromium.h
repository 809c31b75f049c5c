#pragma once
// A report rendered in headless Chromium (Debian package chromium), as the
// end-to-end tests check it: the DOM after the page's load handler ran (its
// data-images-loaded and data-wide-tables attributes, reports/html_page.h)
// in a window 1400 px wide, and a screenshot.
#include <cstdlib>
#include <regex>
#include <string>

#include "tests/support/run_command.h"

namespace apverify::test {

inline bool ChromiumAvailable() {
  return std::system("command -v chromium >/dev/null 2>&1") == 0;
}

inline std::string ChromiumCommand(int width, int height) {
  return "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
         "--disable-background-networking --no-first-run --enable-logging=stderr --v=0 "
         "--virtual-time-budget=10000 --window-size=" +
         std::to_string(width) + "," + std::to_string(height) + " ";
}

/// The page `file` (absolute) as Chromium's DOM; stderr into `err_file`.
inline CommandResult ChromiumDom(const std::string& file, const std::string& err_file,
                                 int width = 1400) {
  return RunCommand(ChromiumCommand(width, 4000) + "--dump-dom 'file://" + file + "'", err_file);
}

/// A screenshot of the page's top `height` px into `png`.
inline CommandResult ChromiumScreenshot(const std::string& file, const std::string& png,
                                        const std::string& err_file, int height = 4000) {
  return RunCommand(ChromiumCommand(1400, height) + "--screenshot='" + png + "' 'file://" + file +
                        "'",
                    err_file);
}

/// The "a/b" counts of a body attribute the page's script set (false if absent).
inline bool PageCounts(const std::string& dom, const std::string& attribute, int* a, int* b) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex(attribute + "=\"(\\d+)/(\\d+)\""))) return false;
  *a = std::stoi(m[1]);
  *b = std::stoi(m[2]);
  return true;
}

}  // namespace apverify::test
