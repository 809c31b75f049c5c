#include "model/file_hash.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace apverify::model {

uint64_t Fnv1a64(const std::string& bytes, uint64_t h) {
  for (unsigned char ch : bytes) h = (h ^ ch) * 1099511628211ull;
  return h;
}

std::string HashFiles(const std::vector<std::string>& files) {
  uint64_t h = kFnvOffset;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    h = Fnv1a64(text.str(), h);
    h = Fnv1a64(std::string(1, '\xff'), h);  // separates the files
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace apverify::model
