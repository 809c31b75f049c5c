// libFuzzer target: the URDF importer (urdfdom, tinyxml2, the mesh readers).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "model/description_export.h"
#include "model/robot_source.h"
#include "model/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apverify;
  model::RobotSource source;
  source.path = fuzz::WriteInput("robot.urdf", data, size);
  source.use_ros_package_path = false;
  try {
    const model::RobotDescription d = model::LoadRobot(source);
    fuzz::CheckNoNonFinite(model::DescriptionToYaml(d));
  } catch (const model::InputError&) {
  }
  return 0;
}
