#include "model/file_hash.h"

#include <cstdio>

#include "model/bounded_file.h"

namespace apverify::model {

uint64_t Fnv1a64(const std::string& bytes, uint64_t h) {
  for (unsigned char ch : bytes) h = (h ^ ch) * 1099511628211ull;
  return h;
}

std::string HashFiles(const std::vector<std::string>& files) {
  uint64_t h = kFnvOffset;
  for (const auto& f : files) {
    // Bounded like every read of an input (the loaders refused a file that is
    // not regular or over the cap; one that changed since hashes as empty).
    std::string text;
    try {
      text = ReadBoundedFile(f);
    } catch (const FileError&) {
    }
    h = Fnv1a64(text, h);
    h = Fnv1a64(std::string(1, '\xff'), h);  // separates the files
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace apverify::model
