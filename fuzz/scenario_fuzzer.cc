// libFuzzer target: the scenario loader (with its robot, built once per load).
#include <cstddef>
#include <cstdint>
#include <string>

#include "analysis/simulation/scenario.h"
#include "fuzz/fuzz_util.h"
#include "model/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apverify;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    analysis::ParseScenario(fuzz::WorkDir() + "/scenario.yaml", text);
  } catch (const model::InputError&) {
  }
  return 0;
}
