// Hostile inputs to the model's loaders (issue 15), each rebuilt from the
// report: a located InputError naming the file and the key or the limit,
// within a second, never a crash, a hang or a blow-up.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/description.h"
#include "model/mesh_io.h"
#include "model/robot_model.h"
#include "model/robot_source.h"
#include "model/yaml_reader.h"
#include "tests/model/temp_dir.h"
#include "tests/support/input_error.h"

#if defined(__SANITIZE_ADDRESS__)
#define APVERIFY_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define APVERIFY_LSAN 1
#endif
#endif
#ifdef APVERIFY_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace apverify::model {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using test::InputErrorOf;

// One body with a box, one revolute joint to a second body: the smallest
// valid description, with markers the cases replace.
const char* kRobot = R"(name: tiny
bodies:
  - name: base
    mass: 10
    com: [0, 0, 0]
    inertia: {ixx: 1, iyy: 1, izz: 1}
    collision:
      - box: {size: [1, 1, 0.2]}
  - name: arm
    mass: MASS
    com: [COM, 0, 0]
    inertia: {ixx: IXX, iyy: 0.2, izz: 0.2}
    collision:
      - box: {size: [BOX, 0.1, 0.1]}
        xyz: [0.5, 0, 0]
joints:
  - name: j1
    type: revolute
    parent: base
    child: arm
    xyz: [XYZ, 0, 0.1]
    axis: [0, 0, 1]
    lower: -1
    upper: 1
    effort: EFFORT
)";

std::string Robot(const std::string& mass = "2", const std::string& com = "0.5",
                  const std::string& ixx = "0.1", const std::string& box = "1",
                  const std::string& xyz = "0", const std::string& effort = "100") {
  std::string t = kRobot;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"MASS", mass},
                                 {"COM", com}, {"IXX", ixx}, {"BOX", box}, {"XYZ", xyz},
                                 {"EFFORT", effort}})
    t.replace(t.find(from), from.size(), to);
  return t;
}

std::string ErrorOf(const std::string& text) {
  return InputErrorOf([&] { ParseRobotDescription("robot.yaml", text); });
}

// The template itself loads (the cases below change one number each).
TEST(DescriptionBounds, TemplateLoads) {
  EXPECT_NO_THROW(ParseRobotDescription("robot.yaml", Robot()));
  // The bounds themselves are inside.
  EXPECT_NO_THROW(ParseRobotDescription("robot.yaml", Robot("1e7", "1e4", "0.1", "1e4")));
}

// A collision box of 1e154 m passed `model check` and crashed the exact
// tier (CGAL's Polytope_distance_d); 1e140 m passed too. Both are refused
// at the key, with the limit.
TEST(DescriptionBounds, HugeBoxIsRefusedAtItsKey) {
  for (const char* size : {"1e154", "1e140", "3e4"}) {
    const std::string m = ErrorOf(Robot("2", "0.5", "0.1", size));
    EXPECT_THAT(m, AllOf(HasSubstr("robot.yaml:14:"), HasSubstr("bodies[1].collision[0].box.size[0]"),
                         HasSubstr(size), HasSubstr("must be at most 20000 m")))
        << size;
  }
}

// A vertex list or a piece offset beyond 1e4 m: the piece's own error.
TEST(DescriptionBounds, FarVerticesAndOffsetsAreRefused) {
  std::string t = Robot();
  t.replace(t.find("box: {size: [1, 0.1, 0.1]}"), 26,
            "vertices: [[0,0,0],[1,0,0],[0,1,0],[0,0,1e154]]");
  EXPECT_THAT(ErrorOf(t), AllOf(HasSubstr("bodies[1].collision[0]"), HasSubstr("1e+154"),
                                HasSubstr("10000 m")));
  t = Robot();
  t.replace(t.find("xyz: [0.5, 0, 0]"), 16, "xyz: [0.5, 0, -2e4]");
  EXPECT_THAT(ErrorOf(t), AllOf(HasSubstr("bodies[1].collision[0].xyz[2] = -2e4"),
                                HasSubstr("must be at most 10000 m")));
}

// Masses in (0, 1e7] kg, |com| and |joint xyz| <= 1e4 m, |inertia| <= 1e12
// kg m^2, effort <= 1e9: each breach names its key and the bound.
TEST(DescriptionBounds, MassComInertiaXyzEffort) {
  EXPECT_THAT(ErrorOf(Robot("1e8")),
              AllOf(HasSubstr("bodies[1].mass = 1e8"), HasSubstr("must be > 0 and at most 1e+07 kg")));
  EXPECT_THAT(ErrorOf(Robot("2", "1e154")),
              AllOf(HasSubstr("bodies[1].com[0] = 1e154"), HasSubstr("10000 m")));
  EXPECT_THAT(ErrorOf(Robot("2", "0.5", "1e300")),
              AllOf(HasSubstr("bodies[1].inertia.ixx = 1e300"), HasSubstr("1e+12 kg m^2")));
  EXPECT_THAT(ErrorOf(Robot("2", "0.5", "0.1", "1", "-1e5")),
              AllOf(HasSubstr("joints[0].xyz[0] = -1e5"), HasSubstr("10000 m")));
  EXPECT_THAT(ErrorOf(Robot("2", "0.5", "0.1", "1", "0", "1e300")),
              AllOf(HasSubstr("joints[0].effort = 1e300"), HasSubstr("1e+09")));
}

// A denormal is a number: 1e-320 used to read as "must be a number".
TEST(YamlNumbers, DenormalsAreNumbers) {
  double v = 0;
  ASSERT_TRUE(ParseNumber("1e-320", &v));
  EXPECT_EQ(v, 1e-320);
  ASSERT_TRUE(ParseNumber("-4.9e-324", &v));
  EXPECT_LT(v, 0);
  ASSERT_TRUE(ParseNumber("1e400", &v));  // an overflow reads as inf: "must be finite"
  EXPECT_TRUE(std::isinf(v));
  EXPECT_FALSE(ParseNumber("1e-320x", &v));
  EXPECT_FALSE(ParseNumber(" 1", &v));
  const std::string m = ErrorOf(Robot("-1e-320"));
  EXPECT_THAT(m, AllOf(HasSubstr("bodies[1].mass = -1e-320"), HasSubstr("must be > 0 and at most"),
                       Not(HasSubstr("must be a number"))));
  EXPECT_THAT(ErrorOf(Robot("1e400")), HasSubstr("bodies[1].mass = 1e400; must be a finite number"));
}

// yaml-cpp keeps the first of two equal keys silently: both names reported.
TEST(YamlLimits, DuplicateKeysAreRefused) {
  std::string t = Robot();
  t.replace(t.find("    mass: 2\n"), 12, "    mass: 2\n    mass: 3\n");
  const std::string m = ErrorOf(t);
  EXPECT_THAT(m, AllOf(HasSubstr("robot.yaml:11:5: mass"), HasSubstr("duplicate key")));
  EXPECT_THAT(ErrorOf("name: a\nname: b\nbodies: []\n"), HasSubstr("robot.yaml:2:1: name"));
}

// 100,000 nested lists, and nested mappings past the limit: refused before
// any node is built, naming the limit.
TEST(YamlLimits, DeepNestingIsRefused) {
  const std::string deep = "bodies: " + std::string(100000, '[') + std::string(100000, ']');
  EXPECT_THAT(ErrorOf(deep), AllOf(HasSubstr("robot.yaml:"), HasSubstr("deeper than 64 levels")));
  std::string maps = "a:\n";
  for (int i = 1; i < 80; ++i) maps += std::string(2 * i, ' ') + "a:\n";
  EXPECT_THAT(ErrorOf(maps), HasSubstr("deeper than 64 levels"));
}

// A "billion laughs": nine levels of nine aliases is 9^9 nodes expanded.
TEST(YamlLimits, AliasExpansionIsBounded) {
  std::string t = "l0: &l0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string p = "*l" + std::to_string(i - 1);
    t += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + p;
    for (int k = 1; k < 9; ++k) t += ", " + p;
    t += "]\n";
  }
  EXPECT_THAT(ErrorOf(t), AllOf(HasSubstr("robot.yaml:"), HasSubstr("aliases expanded"),
                                HasSubstr("2000000")));
  // A few aliases are fine (the limit is on the expansion, not on aliases).
  EXPECT_THAT(ErrorOf("a: &a [1, 2]\nb: *a\n"), Not(HasSubstr("aliases")));
}

// An alias inside the node it names would make a cyclic node graph.
TEST(YamlLimits, CyclicAliasIsRefused) {
  EXPECT_THAT(ErrorOf("bodies: &b [*b]\n"), HasSubstr("cycle"));
}

// /dev/zero, a FIFO, a directory and a 10 GB (sparse) file as the robot:
// refused without reading them, naming the file.
TEST(YamlLimits, SpecialAndHugeFilesAreRefused) {
  EXPECT_THAT(InputErrorOf([] { LoadRobotDescription("/dev/zero"); }),
              AllOf(HasSubstr("/dev/zero"), HasSubstr("character device")));
  testing::TempDir dir;
  const std::string fifo = dir.path() + "/robot.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(InputErrorOf([&] { LoadRobotDescription(fifo); }),
              AllOf(HasSubstr(fifo), HasSubstr("FIFO")));
  EXPECT_THAT(InputErrorOf([&] { LoadRobotDescription(dir.path()); }),
              AllOf(HasSubstr(dir.path()), HasSubstr("directory")));
  const std::string big = dir.path() + "/big.yaml";
  const int fd = ::open(big.c_str(), O_WRONLY | O_CREAT, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, off_t{10} << 30), 0);  // 10 GiB, no block written
  ::close(fd);
  EXPECT_THAT(InputErrorOf([&] { LoadRobotDescription(big); }),
              AllOf(HasSubstr(big), HasSubstr("over the limit of 16777216 bytes")));
  // The same through LoadRobot (the CLI's --robot) and for a URDF.
  RobotSource source;
  source.path = "/dev/zero";
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }), HasSubstr("/dev/zero"));
  std::filesystem::create_symlink("/dev/zero", dir.path() + "/zero.urdf");
  source.path = dir.path() + "/zero.urdf";
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("zero.urdf"), HasSubstr("character device")));
}

// A URDF whose link mass, inertia or joint origin is beyond the bounds.
TEST(UrdfBounds, MassInertiaAndOriginAreBounded) {
  const auto urdf = [](const std::string& mass, const std::string& ixx, const std::string& x) {
    return "<robot name='r'>"
           "<link name='base'><inertial><mass value='1'/><inertia ixx='1' iyy='1' izz='1' "
           "ixy='0' ixz='0' iyz='0'/></inertial><collision><geometry><box size='1 1 1'/>"
           "</geometry></collision></link>"
           "<link name='arm'><inertial><mass value='" + mass + "'/><inertia ixx='" + ixx +
           "' iyy='" + ixx + "' izz='" + ixx + "' ixy='0' ixz='0' iyz='0'/></inertial></link>"
           "<joint name='j' type='revolute'><parent link='base'/><child link='arm'/>"
           "<origin xyz='" + x + " 0 0'/><axis xyz='0 0 1'/>"
           "<limit lower='-1' upper='1' effort='10' velocity='1'/></joint></robot>";
  };
  testing::TempDir dir;
  RobotSource source;
  source.path = dir.Write("r.urdf", urdf("1", "1", "0"));
  EXPECT_NO_THROW(LoadRobot(source));
  source.path = dir.Write("r.urdf", urdf("1e9", "1", "0"));
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("r.urdf"), HasSubstr("body 'arm': mass = 1e+09"),
                    HasSubstr("1e+07")));
  source.path = dir.Write("r.urdf", urdf("1", "1e13", "0"));
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("body 'arm': inertia[0][0]"), HasSubstr("1e+12")));
  source.path = dir.Write("r.urdf", urdf("1", "1", "1e154"));
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("joint 'j': xyz[0] = 1e+154"), HasSubstr("10000 m")));
}

// Found by the URDF fuzzer: joints that close a cycle (j3 makes link1 the
// child of link2, itself link1's child) left a shared_ptr cycle inside
// urdfdom (a leak); they are refused before urdfdom sees them, naming the
// joint. A link with two parents and a joint to itself too.
TEST(FuzzFindings, UrdfJointCycleIsRefused) {
  const auto urdf = [](const std::string& joints) {
    std::string t = "<robot name='r'>";
    for (const char* l : {"a", "b", "c"})
      t += std::string("<link name='") + l + "'><inertial><mass value='1'/><inertia ixx='1' "
           "iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link>";
    return t + joints + "</robot>";
  };
  const auto joint = [](const char* name, const char* parent, const char* child) {
    return std::string("<joint name='") + name + "' type='revolute'><parent link='" + parent +
           "'/><child link='" + child + "'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' "
           "effort='1' velocity='1'/></joint>";
  };
  testing::TempDir dir;
  RobotSource source;
  source.path = dir.Write("r.urdf", urdf(joint("j1", "a", "b") + joint("j2", "b", "c") +
                                         joint("j3", "c", "b")));
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("r.urdf:1: joint 'j3'"), HasSubstr("already has a parent joint")));
  source.path = dir.Write("r.urdf", urdf(joint("j1", "b", "c") + joint("j2", "c", "b")));
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("r.urdf"), HasSubstr("closes a cycle of joints")));
  source.path = dir.Write("r.urdf", urdf(joint("j1", "a", "a")));
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("joint 'j1'"), HasSubstr("to itself")));
}

// Found by the URDF fuzzer: <link name\xff\xff="base"> (the attribute's
// name mutated) is a link without a name; urdfdom took it as a link named ""
// and the root, which no <link> of the document's order held (an uncaught
// std::out_of_range). A link or joint without a name, or with an empty one,
// is refused before urdfdom.
TEST(FuzzFindings, UrdfLinkOrJointWithoutANameIsRefused) {
  const std::string inertial =
      "<inertial><mass value='1'/><inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' "
      "iyz='0'/></inertial>";
  testing::TempDir dir;
  RobotSource source;
  source.path = dir.Write("r.urdf", "<robot name='r'>\n<link name\xff\xff='base'>" + inertial +
                                        "</link>\n</robot>");
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("r.urdf:2: <link> has no name attribute"),
                    HasSubstr("non-empty name")));
  source.path = dir.Write("r.urdf", "<robot name='r'><link name=''>" + inertial + "</link></robot>");
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              HasSubstr("r.urdf:1: <link> has an empty name"));
  source.path = dir.Write("r.urdf", "<robot name='r'><link name='a'>" + inertial +
                                        "</link><link name='b'>" + inertial +
                                        "</link><joint type='fixed'><parent link='a'/><child "
                                        "link='b'/></joint></robot>");
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              HasSubstr("r.urdf:1: <joint> has no name attribute"));
}

// Found by the robot description fuzzer: a disable_collisions entry that is
// not a map was skipped, and the check of the later entries' body names then
// looked them up by their position among the pairs kept, indexing the skipped
// scalar (yaml-cpp threw BadSubscript: terminate). Each entry is now checked at
// its own index in the file.
TEST(FuzzFindings, DisabledCollisionsAfterABadEntryAreCheckedAtTheirOwnIndex) {
  const std::string text =
      Robot() + "disable_collisions:\n  - not a pair\n  - {a: base, b: ghost, reason: x}\n";
  const std::string m = InputErrorOf([&] { ParseRobotDescription("robot.yaml", text); });
  EXPECT_THAT(m, HasSubstr("disable_collisions[0]"));
  EXPECT_THAT(m, HasSubstr("disable_collisions[1].b"));
  EXPECT_THAT(m, HasSubstr("names no body"));
  EXPECT_THAT(m, Not(HasSubstr("disable_collisions[0].b")));
}

// Found by the URDF fuzzer: a joint named "&1" (an unescaped '&') is read
// under one name by tinyxml2 and under another by urdfdom's parser; the joint
// was skipped, its child link was left without a body, and the assembly
// indexed the bodies with -1 (UBSan: pointer overflow; std::bad_alloc in a
// Release build). Refused, naming the joint and the line.
TEST(FuzzFindings, UrdfJointUrdfdomReadsUnderAnotherNameIsRefused) {
  const std::string inertial =
      "<inertial><mass value='1'/><inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' "
      "iyz='0'/></inertial>";
  testing::TempDir dir;
  RobotSource source;
  const std::string robot =
      "<robot name='r'>\n<link name='a'>" + inertial + "</link>\n<link name='b'>" + inertial +
      "</link>\n<link name='c'/>\n<joint name='NAME' type='revolute'><parent link='a'/><child "
      "link='b'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/>"
      "</joint>\n<joint name='f' type='fixed'><parent link='b'/><child link='c'/></joint>\n"
      "</robot>\n";
  std::string bad = robot;
  bad.replace(bad.find("NAME"), 4, "&1");
  source.path = dir.Write("r.urdf", bad);
  EXPECT_THAT(InputErrorOf([&] { LoadRobot(source); }),
              AllOf(HasSubstr("r.urdf:5: joint '&1': urdfdom reads this joint under another name"),
                    HasSubstr("XML escapes")));
  // Escaped, the same name is a joint like any other.
  std::string good = robot;
  good.replace(good.find("NAME"), 4, "&amp;1");
  source.path = dir.Write("r.urdf", good);
  const RobotDescription d = LoadRobot(source);
  ASSERT_EQ(d.joints.size(), 1u);  // the fixed joint folds c into b
  EXPECT_EQ(d.joints[0].name, "&1");
}

// Found by the mesh fuzzer: a COLLADA index list holding a word (<p>0 2 n
// 1</p>) made assimp loop with memory growing (over 2 minutes, unbounded);
// index, count and number lists are checked before assimp reads the file.
TEST(FuzzFindings, ColladaListsMustHoldNumbers) {
  testing::TempDir dir;
  const std::string base =
      "<?xml version='1.0'?><COLLADA xmlns='http://www.collada.org/2005/11/COLLADASchema' "
      "version='1.4.1'><library_geometries><geometry id='g'><mesh><source id='s'>"
      "<float_array id='a' count='12'>FLOATS</float_array><technique_common><accessor "
      "source='#a' count='4' stride='3'><param name='X' type='float'/><param name='Y' "
      "type='float'/><param name='Z' type='float'/></accessor></technique_common></source>"
      "<vertices id='v'><input semantic='POSITION' source='#s'/></vertices><triangles "
      "count='4'><input semantic='VERTEX' source='#v' offset='0'/><p>INDICES</p></triangles>"
      "</mesh></geometry></library_geometries><library_visual_scenes><visual_scene id='vs'>"
      "<node id='n'><instance_geometry url='#g'/></node></visual_scene>"
      "</library_visual_scenes><scene><instance_visual_scene url='#vs'/></scene></COLLADA>";
  const auto mesh = [&](const std::string& floats, const std::string& indices) {
    std::string t = base;
    t.replace(t.find("FLOATS"), 6, floats);
    t.replace(t.find("INDICES"), 7, indices);
    return dir.Write("m.dae", t);
  };
  const std::string floats = "0 0 0 1 0 0 0 1 0 0 0 1";
  EXPECT_EQ(ReadMesh(mesh(floats, "0 2 1 0 1 3 0 3 2 1 2 3")).triangles.size(), 4u);
  const auto error_of = [](const std::string& path) {
    try {
      ReadMesh(path);
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  EXPECT_THAT(error_of(mesh(floats, "0 2 1 0 1 n 0 3 2 1 2 3")),
              AllOf(HasSubstr("m.dae"), HasSubstr("<p> element"), HasSubstr("'n'")));
  EXPECT_THAT(error_of(mesh("0 0 0 1 0 0 0 1 0 0 0 x", "0 2 1 0 1 3 0 3 2 1 2 3")),
              AllOf(HasSubstr("<float_array> element"), HasSubstr("'x'")));
}

// Found by the mesh fuzzer: a <float_array> whose count attribute was
// mutated away (kount="24") is read as empty, and assimp, reading it through
// an accessor of count 8, dereferenced a null pointer (SEGV inside assimp,
// which the sanitizers do not instrument). Every array must declare its
// count and hold that many values, and every accessor must read inside its
// array.
TEST(FuzzFindings, ColladaArraysAndAccessorsMustAgree) {
  testing::TempDir dir;
  const auto mesh = [&](const std::string& array, const std::string& accessor) {
    return dir.Write(
        "m.dae",
        "<?xml version='1.0'?><COLLADA xmlns='http://www.collada.org/2005/11/COLLADASchema' "
        "version='1.4.1'><library_geometries><geometry id='g'><mesh><source id='s'>"
        "<float_array id='a' " + array + ">0 0 0 1 0 0 0 1 0 0 0 1</float_array>"
        "<technique_common><accessor source='#a' " + accessor + "><param name='X' "
        "type='float'/><param name='Y' type='float'/><param name='Z' type='float'/></accessor>"
        "</technique_common></source><vertices id='v'><input semantic='POSITION' "
        "source='#s'/></vertices><triangles count='4'><input semantic='VERTEX' source='#v' "
        "offset='0'/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles></mesh></geometry>"
        "</library_geometries><library_visual_scenes><visual_scene id='vs'><node id='n'>"
        "<instance_geometry url='#g'/></node></visual_scene></library_visual_scenes><scene>"
        "<instance_visual_scene url='#vs'/></scene></COLLADA>");
  };
  const auto error_of = [](const std::string& path) {
    try {
      ReadMesh(path);
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  const std::string fits = "count='4' stride='3'";
  EXPECT_EQ(ReadMesh(mesh("count='12'", fits)).triangles.size(), 4u);
  EXPECT_THAT(error_of(mesh("kount='12'", fits)),
              AllOf(HasSubstr("m.dae"), HasSubstr("<float_array> at line 1 has no count")));
  EXPECT_THAT(error_of(mesh("count='0'", fits)),
              HasSubstr("declares count=\"0\" but holds 12 values"));
  EXPECT_THAT(error_of(mesh("count='x'", fits)), HasSubstr("count=\"x\"; it must be a whole"));
  EXPECT_THAT(error_of(mesh("count='12'", "count='5' stride='3'")),
              HasSubstr("<accessor> at line 1 reads 5 x stride 3 values from offset 0 of array "
                        "'a', which holds 12"));
  EXPECT_THAT(error_of(mesh("count='12'", "count='4' stride='3' offset='1'")),
              HasSubstr("from offset 1"));
  EXPECT_THAT(error_of(mesh("count='12'", "count='4' stride='2'")),
              HasSubstr("stride=\"2\" for 3 <param>"));
  EXPECT_THAT(error_of(mesh("count='12'", "stride='3'")),
              HasSubstr("<accessor> at line 1 has no count attribute"));
}

// Found by the mesh fuzzer: a <vertices> input whose semantic was mutated
// ("&POSITION"; likewise VERTEX or UV there) made assimp's COLLADA loader
// write past a buffer (ASan: heap-buffer-overflow in a memmove). The inputs of
// <vertices> and of the primitives must name a semantic assimp reads there.
TEST(FuzzFindings, ColladaInputSemanticsAreOnesAssimpReads) {
  testing::TempDir dir;
  const auto mesh = [&](const std::string& vertex_semantic, const std::string& prim_semantic) {
    return dir.Write(
        "m.dae",
        "<?xml version='1.0'?><COLLADA xmlns='http://www.collada.org/2005/11/COLLADASchema' "
        "version='1.4.1'><library_geometries><geometry id='g'><mesh><source id='s'>"
        "<float_array id='a' count='12'>0 0 0 1 0 0 0 1 0 0 0 1</float_array>"
        "<technique_common><accessor source='#a' count='4' stride='3'><param name='X' "
        "type='float'/><param name='Y' type='float'/><param name='Z' type='float'/></accessor>"
        "</technique_common></source><vertices id='v'>\n<input semantic='" + vertex_semantic +
        "' source='#s'/></vertices><triangles count='4'>\n\n<input semantic='" + prim_semantic +
        "' source='#v' offset='0'/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles></mesh></geometry>"
        "</library_geometries><library_visual_scenes><visual_scene id='vs'><node id='n'>"
        "<instance_geometry url='#g'/></node></visual_scene></library_visual_scenes><scene>"
        "<instance_visual_scene url='#vs'/></scene></COLLADA>");
  };
  const auto error_of = [](const std::string& path) {
    try {
      ReadMesh(path);
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  EXPECT_EQ(ReadMesh(mesh("POSITION", "VERTEX")).triangles.size(), 4u);
  EXPECT_THAT(error_of(mesh("&amp;POSITION", "VERTEX")),
              AllOf(HasSubstr("m.dae"), HasSubstr("the <input> at line 2 of a <vertices> has "
                                                  "semantic=\"&POSITION\"")));
  EXPECT_THAT(error_of(mesh("VERTEX", "VERTEX")), HasSubstr("semantic=\"VERTEX\""));
  EXPECT_THAT(error_of(mesh("UV", "VERTEX")), HasSubstr("semantic=\"UV\""));
  EXPECT_THAT(error_of(mesh("POSITION", "VERTEXX")),
              AllOf(HasSubstr("line 4 of a <triangles>"), HasSubstr("semantic=\"VERTEXX\"")));
}

// Found by the mesh fuzzer: a PLY element with no properties and a count of
// 57763577637 passed the header's size check (its items take no bytes) and
// was read from nothing that many times (a hang). Refused, naming it.
TEST(FuzzFindings, PlyElementWithoutPropertiesHoldsNoItems) {
  testing::TempDir dir;
  const std::string path =
      dir.Write("m.ply", "ply\nformat ascii 1.0\nelement nothing 57763577637\nend_header\n0 0 0\n");
  EXPECT_THAT(InputErrorOf([&] {
                try {
                  ReadMesh(path);
                } catch (const MeshError& e) {
                  throw InputError({e.what()});
                }
              }),
              AllOf(HasSubstr("m.ply"), HasSubstr("element 'nothing' declares 57763577637 items "
                                                  "but no properties")));
}

// Found by the mesh fuzzer: a list property of a PLY element other than the
// faces' vertex_indices (here of an element "fqce") went through a
// float-to-int cast whatever its value (1e154: undefined behaviour, caught
// by UBSan in the sanitizer build). Such lists are read past.
TEST(FuzzFindings, PlyListOfAnotherElementIsNotCast) {
  testing::TempDir dir;
  const std::string path = dir.Write(
      "m.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement fqce 2\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 1e154 -7 0.5\n3 0 1 3\n");
  try {
    ReadMesh(path);
    ADD_FAILURE() << "read a mesh without faces";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("m.ply"), HasSubstr("no triangles")));
  }
}

// The 64-byte leak of every model (Simbody's DiscreteForces made with new
// and never deleted) made every command exit 1 under LeakSanitizer: a model
// built and destroyed leaves nothing (checked by LSan in the sanitizer
// build; the CLI tests there run every command with detect_leaks=1).
TEST(Leaks, ModelBuiltAndDestroyedLeavesNothing) {
#ifdef APVERIFY_LSAN
  { const RobotModel model(LoadRobotDescription(BuiltinRobotPath())); }
  EXPECT_EQ(__lsan_do_recoverable_leak_check(), 0);
#else
  GTEST_SKIP() << "needs LeakSanitizer (the APVERIFY_SANITIZE build)";
#endif
}

}  // namespace
}  // namespace apverify::model
