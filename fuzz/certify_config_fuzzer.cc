// libFuzzer target: the certification config loader (and the scenarios it
// names, resolved as beside the shipped configs).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "analysis/certification/certify_config.h"
#include "fuzz/fuzz_util.h"
#include "model/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apverify;
  static const std::string path = fuzz::InputBesideScenarios("certify", "config.yaml");
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    analysis::LoadCertifyConfig(path);
  } catch (const model::InputError&) {
  }
  return 0;
}
