// libFuzzer target: the robot description loader (YAML), then its export.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "model/description.h"
#include "model/description_export.h"
#include "model/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apverify;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Mesh paths resolve beside the work folder's robot.yaml.
    const model::RobotDescription d =
        model::ParseRobotDescription(fuzz::WorkDir() + "/robot.yaml", text);
    fuzz::CheckNoNonFinite(model::DescriptionToYaml(d));
  } catch (const model::InputError&) {
  }
  return 0;
}
