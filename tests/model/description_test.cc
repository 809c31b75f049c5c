// The strict loader of robot descriptions: every kind of bad input gives a
// message that names the file, line, key, value and rule, all at once.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/description.h"
#include "model/yaml_reader.h"

namespace apverify::model {
namespace {

using ::testing::HasSubstr;

// A small valid robot: a base and two links, one revolute, one prismatic.
const char* kValid = R"(name: tiny
gravity: [0, 0, -9.81]
bodies:
  - name: base
    mass: 10
    com: [0, 0, 0]
    inertia: {ixx: 1, iyy: 1, izz: 1}
    collision:
      - box: {size: [1, 1, 0.2]}
  - name: link1
    mass: 2
    com: [0.5, 0, 0]
    inertia: {ixx: 0.1, iyy: 0.2, izz: 0.2}
    collision:
      - vertices: [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]
        xyz: [0, 0, 0.5]
  - name: link2
    mass: 1
    com: [0, 0, 0]
    inertia: {ixx: 0.1, iyy: 0.1, izz: 0.1}
    collision:
      - cylinder: {radius: 0.1, length: 0.5, sides: 8}
joints:
  - name: j1
    type: revolute
    parent: base
    child: link1
    xyz: [0, 0, 0.1]
    axis: [0, 0, 1]
    lower: -1
    upper: 1
    effort: 100
    damping: 1
  - name: j2
    type: prismatic
    parent: link1
    child: link2
    xyz: [1, 0, 0]
    axis: [1, 0, 0]
    lower: 0
    upper: 0.5
    effort: 50
disable_collisions:
  - {a: base, b: link2, reason: test}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Parses `text` and returns the error message ("" if it loaded).
std::string ErrorOf(const std::string& text) {
  try {
    ParseRobotDescription("robot.yaml", text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The valid description loads with its bodies, joints and pieces.
TEST(Description, ValidLoads) {
  const RobotDescription d = ParseRobotDescription("robot.yaml", kValid);
  EXPECT_EQ(d.name, "tiny");
  ASSERT_EQ(d.bodies.size(), 3u);
  ASSERT_EQ(d.joints.size(), 2u);
  EXPECT_EQ(d.joints[1].type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(d.total_mass(), 13);
  ASSERT_EQ(d.bodies[1].collision.size(), 1u);
  // The piece's origin moved the tetrahedron up by 0.5.
  double zmin = 1e9;
  for (const auto& v : d.bodies[1].collision[0].vertices()) zmin = std::min(zmin, v.z());
  EXPECT_NEAR(zmin, 0.5, 1e-12);
  EXPECT_EQ(d.disabled_collisions.size(), 1u);
}

// The shipped M545 description loads.
TEST(Description, BuiltinLoads) {
  const RobotDescription d = LoadRobotDescription(BuiltinRobotPath());
  EXPECT_EQ(d.name, "m545");
  EXPECT_GE(d.bodies.size(), 14u);
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* key;   // the dotted key the message must name
  const char* rule;  // a part of the rule
};

class BadDescription : public ::testing::TestWithParam<BadCase> {};

// Each bad description names its key, value and rule, with file:line.
TEST_P(BadDescription, MessageNamesKeyAndRule) {
  const BadCase& c = GetParam();
  const std::string msg = ErrorOf(Replace(kValid, c.from, c.to));
  ASSERT_FALSE(msg.empty()) << c.name << " was accepted";
  EXPECT_THAT(msg, HasSubstr(c.key)) << c.name;
  EXPECT_THAT(msg, HasSubstr(c.rule)) << c.name;
  EXPECT_THAT(msg, HasSubstr("robot.yaml:")) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    AllRules, BadDescription,
    ::testing::Values(
        BadCase{"UnknownKey", "    mass: 2\n", "    mass: 2\n    colour: red\n",
                "bodies[1].colour", "unknown key"},
        BadCase{"UnknownTopKey", "name: tiny\n", "name: tiny\nrobots: 1\n", "robots",
                "unknown key"},
        BadCase{"MissingMass", "    mass: 2\n", "", "bodies[1].mass", "required key is missing"},
        BadCase{"MissingInertia", "    inertia: {ixx: 0.1, iyy: 0.2, izz: 0.2}\n", "",
                "bodies[1].inertia", "required key is missing"},
        BadCase{"MissingJointAxis", "    axis: [1, 0, 0]\n", "", "joints[1].axis",
                "required key is missing"},
        BadCase{"WrongTypeMass", "mass: 2\n", "mass: heavy\n", "bodies[1].mass = heavy",
                "must be a number"},
        BadCase{"WrongTypeVector", "com: [0.5, 0, 0]", "com: 3", "bodies[1].com = 3",
                "list of 3 numbers"},
        BadCase{"ZeroMass", "mass: 2\n", "mass: 0\n", "bodies[1].mass = 0", "must be > 0"},
        BadCase{"NegativeMass", "mass: 2\n", "mass: -2\n", "bodies[1].mass = -2", "must be > 0"},
        BadCase{"InertiaNotPositive", "{ixx: 0.1, iyy: 0.2, izz: 0.2}",
                "{ixx: 0.1, iyy: -0.2, izz: 0.2}", "bodies[1].inertia", "positive definite"},
        BadCase{"InertiaTriangle", "{ixx: 0.1, iyy: 0.2, izz: 0.2}",
                "{ixx: 0.1, iyy: 0.1, izz: 0.5}", "bodies[1].inertia", "triangle inequality"},
        BadCase{"LowerAboveUpper", "    lower: -1\n", "    lower: 2\n", "joints[0].lower = 2",
                "must not be above upper"},
        BadCase{"NaN", "mass: 2\n", "mass: .nan\n", "bodies[1].mass = .nan", "finite"},
        BadCase{"Infinite", "    upper: 0.5\n", "    upper: .inf\n", "joints[1].upper = .inf",
                "finite"},
        BadCase{"DuplicateBody", "  - name: link2\n", "  - name: link1\n", "bodies[2].name",
                "duplicate body name"},
        BadCase{"DuplicateJoint", "  - name: j2\n", "  - name: j1\n", "joints[1].name",
                "duplicate joint name"},
        BadCase{"UnknownParent", "    parent: link1\n", "    parent: link9\n",
                "joints[1].parent = link9", "names no body"},
        BadCase{"Cycle", "    parent: base\n", "    parent: link2\n", "joints[0].parent",
                "cycle"},
        BadCase{"BadJointType", "type: prismatic", "type: spherical", "joints[1].type",
                "revolute, prismatic or fixed"},
        BadCase{"NegativeEffort", "effort: 50", "effort: -5", "joints[1].effort", "must be > 0"},
        BadCase{"NegativeDamping", "damping: 1", "damping: -1", "joints[0].damping",
                "must be >= 0"},
        BadCase{"ZeroAxis", "axis: [0, 0, 1]", "axis: [0, 0, 0]", "joints[0].axis",
                "zero vector"},
        BadCase{"TooFewPoints", "[[0,0,0],[1,0,0],[0,1,0],[0,0,1]]", "[[0,0,0],[1,0,0],[0,1,0]]",
                "bodies[1].collision[0]", "link1"},
        BadCase{"CoplanarPoints", "[[0,0,0],[1,0,0],[0,1,0],[0,0,1]]",
                "[[0,0,0],[1,0,0],[0,1,0],[1,1,0]]", "bodies[1].collision[0]", "coplanar"},
        BadCase{"NaNVertex", "[[0,0,0],[1,0,0],[0,1,0],[0,0,1]]",
                "[[0,0,0],[1,0,0],[0,1,0],[0,0,.nan]]", "bodies[1].collision[0].vertices[3][2]",
                "finite"},
        BadCase{"EmptyPiece", "[[0,0,0],[1,0,0],[0,1,0],[0,0,1]]", "[]",
                "bodies[1].collision[0]", "link1"},
        BadCase{"TwoShapes", "      - cylinder: {radius: 0.1, length: 0.5, sides: 8}\n",
                "      - cylinder: {radius: 0.1, length: 0.5, sides: 8}\n        box: {size: [1, 1, 1]}\n",
                "bodies[2].collision[0]", "exactly one of"},
        BadCase{"BadBoxSize", "size: [1, 1, 0.2]", "size: [1, 0, 0.2]",
                "bodies[0].collision[0].box.size", "> 0"},
        BadCase{"MissingMesh", "      - cylinder: {radius: 0.1, length: 0.5, sides: 8}\n",
                "      - mesh: no_such_file.off\n", "bodies[2].collision[0]", "no_such_file.off"},
        BadCase{"DisabledUnknownBody", "{a: base, b: link2", "{a: base, b: link7",
                "disable_collisions[0].b = link7", "names no body"},
        BadCase{"TwoRoots", "    parent: link1\n    child: link2\n", "    parent: link1\n    child: link1\n",
                "joints", "root"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

// All problems are reported at once, each on its own line with its line number.
TEST(Description, ReportsEveryErrorAtOnce) {
  std::string text = Replace(kValid, "mass: 2\n", "mass: -2\n");
  text = Replace(text, "    lower: -1\n", "    lower: 3\n");
  text = Replace(text, "    parent: link1\n", "    parent: nobody\n");
  try {
    ParseRobotDescription("robot.yaml", text);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    ASSERT_GE(e.messages().size(), 3u) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("robot.yaml:11:"));  // the line of "mass: -2"
    EXPECT_THAT(e.what(), HasSubstr("joints[0].lower = 3"));
    EXPECT_THAT(e.what(), HasSubstr("joints[1].parent = nobody"));
  }
}

// A file that does not exist, or is not YAML, is reported with its path.
TEST(Description, UnreadableFileNamesPath) {
  try {
    LoadRobotDescription("/nonexistent/robot.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.yaml"));
  }
  EXPECT_THAT(ErrorOf("bodies: [\n"), HasSubstr("not valid YAML"));
}

// A mesh piece is read relative to the description's folder.
TEST(Description, MeshPieceRelativeToFile) {
  const auto dir = std::filesystem::temp_directory_path() / "apverify_mesh_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream off(dir / "tet.off");
    off << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  }
  const std::string text = Replace(kValid, "      - cylinder: {radius: 0.1, length: 0.5, sides: 8}\n",
                                   "      - mesh: tet.off\n");
  const RobotDescription d = ParseRobotDescription((dir / "robot.yaml").string(), text);
  EXPECT_EQ(d.bodies[2].collision[0].vertices().size(), 4u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apverify::model
