#pragma once
// What the fuzz targets share: the input written to a file of a chosen name
// (for the loaders that read files: they are bounded, and relative paths in
// the input resolve beside it), and the check that an output holds no NaN
// or infinity as a number.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace apverify::fuzz {

/// A folder of this process's own, made once (removed at exit).
inline const std::string& WorkDir() {
  static const std::string dir = [] {
    char pattern[] = "/tmp/apverify_fuzz_XXXXXX";
    if (::mkdtemp(pattern) == nullptr) std::abort();
    const std::string d = pattern;
    static const std::string keep = d;
    std::atexit([] { std::system(("rm -rf '" + keep + "'").c_str()); });
    return d;
  }();
  return dir;
}

/// Writes `data` to WorkDir()/name and returns the path.
inline std::string WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = WorkDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

/// WorkDir()/SUB/NAME, with every entry of the shipped scenarios' folder
/// linked beside SUB (made once), so that a config's relative paths
/// (../m545_task_pd.yaml, ../mutants/...) resolve as they do for the shipped
/// configs, while the input itself is written outside the source tree.
inline std::string InputBesideScenarios(const std::string& sub, const std::string& name) {
  namespace fs = std::filesystem;
  static const bool linked = [] {
    for (const fs::directory_entry& e : fs::directory_iterator(APVERIFY_SCENARIO_DIR))
      fs::create_symlink(e.path(), fs::path(WorkDir()) / e.path().filename());
    return true;
  }();
  (void)linked;
  const fs::path dir = fs::path(WorkDir()) / ("input_" + sub);
  fs::create_directories(dir);
  return (dir / name).string();
}

/// Stops the run (a finding) if `text`, an output of the tool, spells a
/// non-finite number where a number stands: "nan", "inf", ".nan", ".inf".
inline void CheckNoNonFinite(const std::string& text) {
  for (const char* word : {"nan", "inf", "NaN", "Inf", "NAN", "INF"}) {
    for (size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
      const auto alnum = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_';
      };
      const bool starts = at == 0 || !alnum(text[at - 1]) || text[at - 1] == '.';
      const size_t end = at + 3;
      const bool ends = end >= text.size() || !alnum(text[end]);
      // A word such as "info" or "planning" is not a number.
      if (starts && ends) {
        std::fprintf(stderr, "non-finite number in an output at %zu: ...%s...\n", at,
                     text.substr(at < 20 ? 0 : at - 20, 40).c_str());
        std::abort();
      }
    }
  }
}

}  // namespace apverify::fuzz
