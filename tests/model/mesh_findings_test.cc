// Mesh inputs the fuzzer found after the campaign of 2026-12-18 (issue 15):
// each reproduced from its artifact, refused with the file and the element
// named, never an abort inside assimp.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/mesh_io.h"
#include "tests/model/temp_dir.h"

namespace apverify::model {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string ErrorOf(const std::string& path) {
  try {
    ReadMesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "(read)";
}

// A tetrahedron whose one primitive element is `primitive` (its inputs and
// index lists included).
std::string Dae(const std::string& primitive) {
  return "<?xml version='1.0'?><COLLADA xmlns='http://www.collada.org/2005/11/COLLADASchema' "
         "version='1.4.1'><library_geometries><geometry id='g'><mesh><source id='s'>"
         "<float_array id='a' count='12'>0 0 0 1 0 0 0 1 0 0 0 1</float_array>"
         "<technique_common><accessor source='#a' count='4' stride='3'><param name='X' "
         "type='float'/><param name='Y' type='float'/><param name='Z' type='float'/></accessor>"
         "</technique_common></source><vertices id='v'><input semantic='POSITION' "
         "source='#s'/></vertices>\n" + primitive + "</mesh></geometry>"
         "</library_geometries><library_visual_scenes><visual_scene id='vs'><node id='n'>"
         "<instance_geometry url='#g'/></node></visual_scene></library_visual_scenes><scene>"
         "<instance_visual_scene url='#vs'/></scene></COLLADA>";
}

const char kInput[] = "<input semantic='VERTEX' source='#v' offset='0'/>";

// Found by the mesh fuzzer at 4fb9415 after 478,182 inputs: a <triangles
// count="12"> whose <p> was erased made Debian's assimp abort
// (ColladaParser.cpp: ai_assert(actualPrimitives == numPrimitives)), as does
// a second <p> (assimp counts count primitives per <p>) or a <polygons>
// whose count is not its number of <p>.
TEST(MeshFindings, ColladaPrimitiveCountIsWhatAssimpReads) {
  testing::TempDir dir;
  const std::string p = "<p>0 2 1 0 1 3 0 3 2 1 2 3</p>";
  const std::string tris = std::string("<triangles count='4'>") + kInput;
  EXPECT_EQ(ReadMesh(dir.Write("ok.dae", Dae(tris + p + "</triangles>"))).triangles.size(), 4u);
  EXPECT_THAT(ErrorOf(dir.Write("none.dae", Dae(tris + "</triangles>"))),
              AllOf(HasSubstr("none.dae"), HasSubstr("the <triangles> at line 2 has count=\"4\" "
                                                      "and 0 <p> index lists")));
  EXPECT_THAT(ErrorOf(dir.Write("two.dae", Dae(tris + p + p + "</triangles>"))),
              HasSubstr("count=\"4\" and 2 <p> index lists; it must hold exactly one"));
  const std::string poly = std::string("<polylist count='4'>") + kInput +
                           "<vcount>3 3 3 3</vcount>";
  EXPECT_EQ(ReadMesh(dir.Write("pl.dae", Dae(poly + p + "</polylist>"))).triangles.size(), 4u);
  EXPECT_THAT(ErrorOf(dir.Write("pl0.dae", Dae(poly + "</polylist>"))),
              HasSubstr("the <polylist> at line 2 has count=\"4\" and 0 <p>"));
  const std::string polygons = std::string("<polygons count='4'>") + kInput +
                               "<p>0 2 1</p><p>0 1 3</p><p>0 3 2</p><p>1 2 3</p>";
  EXPECT_EQ(ReadMesh(dir.Write("pg.dae", Dae(polygons + "</polygons>"))).triangles.size(), 4u);
  EXPECT_THAT(ErrorOf(dir.Write("pg3.dae", Dae(polygons + "<p>1 2 3</p></polygons>"))),
              HasSubstr("the <polygons> at line 2 has count=\"4\" but 5 <p> polygons"));
  // The fuzzer's artifact itself (the project's cube, its <p> erased).
  EXPECT_THAT(ErrorOf(dir.Write("artifact.dae",
                                Dae(std::string("<triangles count='12'>") + kInput +
                                    "\n          </triangles>"))),
              HasSubstr("count=\"12\" and 0 <p> index lists"));
}

}  // namespace
}  // namespace apverify::model
