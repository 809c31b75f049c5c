// libFuzzer target: the counterexample reader, then the file written back.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "model/yaml_reader.h"
#include "reports/counterexample_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apverify;
  const std::string path = fuzz::WriteInput("counterexample.json", data, size);
  try {
    const analysis::Counterexample c = reports::ReadCounterexample(path);
    fuzz::CheckNoNonFinite(reports::CounterexampleToJson(c).dump());
  } catch (const model::InputError&) {
  }
  return 0;
}
