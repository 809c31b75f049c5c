// libFuzzer target: the tune config loader (its base scenario and cases
// resolved as beside the shipped tune configs).
#include <cstddef>
#include <cstdint>
#include <string>

#include "analysis/tuning/tune_config.h"
#include "fuzz/fuzz_util.h"
#include "model/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apverify;
  static const std::string path = fuzz::InputBesideScenarios("tune", "config.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    analysis::ParseTuneConfig(path, text);
  } catch (const model::InputError&) {
  }
  return 0;
}
