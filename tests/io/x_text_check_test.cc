#include "io/x_text_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/text_file.h"
#include "io/mesh_io.h"
#include "test_data.h"
#include "text_edit.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using testing::ErrorOf;

// A skinned, animated quad with every object the check reads, comments and a template.
constexpr char kQuad[] = R"(xof 0303txt 0032
template Vector {
 <3d82ab5e-62da-11cf-ab39-0020af71e433>
 FLOAT x;
 FLOAT y;
 FLOAT z;
}
// a comment
# another one, with { and }
Frame Root {
 FrameTransformMatrix {
  1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;;
 }
 Mesh quad {
  4;
  0.0;0.0;0.0;,
  1.0;0.0;0.0;,
  1.0;1.0;0.0;,
  0.0;1.0;0.0;;
  2;
  3;0,1,2;,
  3;0,2,3;;
  MeshNormals {
   1;
   0.0;0.0;1.0;;
   2;
   3;0,0,0;,
   3;0,0,0;;
  }
  MeshTextureCoords {
   4;
   0.0;0.0;,
   1.0;0.0;,
   1.0;1.0;,
   0.0;1.0;;
  }
  SkinWeights {
   "Root";
   3;
   0,
   1,
   2;
   1.0,
   0.5,
   0.25;
   1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;;
  }
 }
}
AnimTicksPerSecond {
 4800;
}
AnimationSet walk {
 Animation {
  { Root }
  AnimationKey rot {
   0;
   2;
   0;4;1.0,0.0,0.0,0.0;;,
   160;4;0.707107,0.707107,0.0,0.0;;;
  }
 }
}
)";

// The 1-based line of the first `needle` in `text`.
int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

std::string WriteText(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(XTextCheckTest, AcceptsValidTextFilesAndLeavesBinaryOnesToAssimp) {
  EXPECT_NO_THROW(CheckXText("quad.x", kQuad));
  // assimp reads the same quad as the check does: the grammar is assimp's.
  const std::string dir = testing::TempDir("x_text_valid");
  EXPECT_EQ(ReadMeshWithAssimp(WriteText(dir, "quad.x", kQuad)).NumFaces(), 2);
  // Every text .X file of assimp-testmodels.
  for (const char* name : {"BCN_Epileptic.X", "test.x", "anim_test.x", "Testwuson.X",
                           "kwxport_test_cubewithvcolors.x", "test_cube_text.x"}) {
    const std::string path = testing::AssimpModelPath(std::string("X/") + name);
    if (!fs::exists(path)) continue;
    SCOPED_TRACE(path);
    const std::string text = ReadFileToString(path);
    EXPECT_TRUE(IsTextXFile(text));
    EXPECT_NO_THROW(CheckXText(path, text));
    EXPECT_NO_THROW(CheckXFileBeforeImport(path));
  }
  for (const char* name : {"test_cube_binary.x", "test_cube_compressed.x"}) {
    const std::string path = testing::AssimpModelPath(std::string("X/") + name);
    if (!fs::exists(path)) continue;
    EXPECT_FALSE(IsTextXFile(ReadFileToString(path))) << path;
    EXPECT_NO_THROW(CheckXFileBeforeImport(path)) << path;
  }
  EXPECT_NO_THROW(CheckXFileBeforeImport(WriteText(dir, "other.obj", "v 0 0 0\n")));
  EXPECT_THAT(ErrorOf([] { CheckXText("a.x", "xof 0303bin 0032"); }),
              HasSubstr("a.x:1: expected a text .X header ('xof 0303txt 0032')"));
}

// Mutation check: assimp's X parser read a negative face index by dropping the corner, a count
// of 2^32 + n as n, and a SkinWeights count two short without a word. Each mutation of the quad
// is one error naming the file, the line of the token, and what was expected there.
TEST(XTextCheckTest, RefusesWrongCountsIndicesAndValuesWithTheLine) {
  const std::string text = kQuad;
  const std::string vertices = "  4;\n  0.0;0.0;0.0;,";
  const std::string weights = "   3;\n   0,";
  const std::string keys = "   0;\n   2;";
  struct Case {
    std::string from, to, line_of, error;
  };
  const std::vector<Case> cases = {
      {"3;0,2,3;;", "3;0,-2,3;;", "3;0,-2", "expected a vertex index in 0..3, found '-2'"},
      {"3;0,2,3;;", "3;0,2,4;;", "3;0,2,4", "expected a vertex index in 0..3, found '4'"},
      {"3;0,2,3;;", "3;0,2,4294967299;;", "3;0,2,4294967299",
       "expected a vertex index in 0..3, found '4294967299'"},
      {"3;0,1,2;,", "3;0,\x01\x02,2;,", "3;0,\x01",
       "expected a vertex index in 0..3, found '\\x01\\x02'"},
      {vertices, "  3;\n  0.0;0.0;0.0;,", "  1.0;1.0;0.0;,",
       "expected ';' after the last of the 3 vertices the vertex count gives, found ','"},
      {vertices, "  5;\n  0.0;0.0;0.0;,", "  0.0;1.0;0.0;;",
       "expected ',' and vertex 4 of the 5 vertices the vertex count gives, found ';'"},
      {vertices, "  4294967300;\n  0.0;0.0;0.0;,", "  4294967300;",
       "expected a Mesh vertex count (an integer in 0..4294967295), found '4294967300'"},
      {vertices, "  -4;\n  0.0;0.0;0.0;,", "  -4;",
       "expected a Mesh vertex count (an integer in 0..4294967295), found '-4'"},
      {"0.0;0.0;0.0;,", "0.0;zero;0.0;,", "0.0;zero",
       "expected a vertex value (a finite single-precision number), found 'zero'"},
      {"  2;\n  3;0,1,2;,", "  1;\n  3;0,1,2;,", "  3;0,1,2;,",
       "expected ';' after the last of the 1 face the face count gives, found ','"},
      {"3;0,1,2;,", "4;0,1,2;,", "4;0,1,2;,",
       "expected ',' and index 3 of the 4 indices the face's corner count gives, found ';'"},
      {"3;0,1,2;,", "2;0,1;,", "2;0,1;,", "expected a face with at least 3 corners, found '2'"},
      {weights, "   2;\n   0,", "   1,\n   2;",
       "expected ';' after the last of the 2 vertex indices the weight count gives, found ','"},
      {weights, "   1;\n   0,", "   0,\n   1,",
       "expected ';' after the last of the 1 vertex index the weight count gives, found ','"},
      {weights, "   4;\n   0,", "   2;\n   1.0,",
       "expected ',' and vertex index 3 of the 4 vertex indices the weight count gives, "
       "found ';'"},
      {"   1,\n   2;", "   1,\n   9;", "   9;",
       "expected a skinned vertex index in 0..3, found '9'"},
      {"   0.5,", "   nan,", "   nan,",
       "expected a skin weight (a finite single-precision number), found 'nan'"},
      {"   0.5,", "   1e39,", "   1e39,",
       "expected a skin weight (a finite single-precision number), found '1e39'"},
      {"\"Root\";", "\"Root;", "\"Root;",
       "expected a SkinWeights node name (a quoted string) (file ends early)"},
      {"0.0,0.0,0.0,1.0;;\n }", "0.0,0.0,1.0;;\n }", "0.0,0.0,1.0;;\n }",
       "expected ',' and matrix value 15 of the 16 matrix values a 4x4 matrix gives, found ';'"},
      {keys, "   5;\n   2;", "   5;",
       "expected a key type 0 (rotation), 1 (scale), 2 (position), 3 or 4 (matrix), found '5'"},
      {keys, "   0;\n   3;", "   160;",
       "expected ',' and key 2 of the 3 keys the key count gives, found ';'"},
      {"0;4;1.0", "0;3;1.0", "0;3;1.0", "expected 4 values per key for key type 0, found '3'"},
      {"0;4;1.0", "4294967296;4;1.0", "4294967296;",
       "expected a key time (an integer in 0..4294967295), found '4294967296'"},
      {" 4800;", " 0;", " 0;\n}", "expected AnimTicksPerSecond of at least 1, found '0'"},
      {" 4800;", " 4294967297;", " 4294967297;",
       "expected AnimTicksPerSecond (ticks per second) (an integer in 0..4294967295), found "
       "'4294967297'"},
  };
  const std::string dir = testing::TempDir("x_text_bad");
  int n = 0;
  for (const Case& c : cases) {
    const std::string mutated = testing::Replace(text, c.from, c.to);
    const std::string name = dir + "/case" + std::to_string(n++) + ".x";
    SCOPED_TRACE(c.to);
    EXPECT_THAT(
        ErrorOf([&] { CheckXText(name, mutated); }),
        HasSubstr(name + ":" + std::to_string(LineOf(mutated, c.line_of)) + ": " + c.error));
  }
}

TEST(XTextCheckTest, RefusesUnbalancedOrDeepNesting) {
  const std::string text = kQuad;
  const std::string deep =
      testing::Replace(text, "Frame Root {\n", "Frame Root {\n" + std::string(100000, '{'));
  EXPECT_THAT(ErrorOf([&] { CheckXText("deep.x", deep); }),
              HasSubstr("deep.x:11: expected data objects nested at most 1000 deep, found '{'"));
  const std::string cut = text.substr(0, text.find("  MeshNormals"));
  EXPECT_THAT(ErrorOf([&] { CheckXText("cut.x", cut); }),
              HasSubstr("cut.x:" + std::to_string(LineOf(text, "  MeshNormals")) +
                        ": expected '}' closing the Mesh opened on line 14 (file ends early)"));
  EXPECT_THAT(
      ErrorOf([&] { CheckXText("extra.x", text + "}\n"); }),
      HasSubstr("extra.x:" + std::to_string(std::count(text.begin(), text.end(), '\n') + 1) +
                ": expected a data object or the end of the file, found '}'"));
  const std::string open_template = "xof 0303txt 0032\ntemplate Vector {\n <uuid>\n FLOAT x;\n";
  EXPECT_THAT(
      ErrorOf([&] { CheckXText("t.x", open_template); }),
      HasSubstr("t.x:5: expected '}' closing the template opened on line 2 (file ends early)"));
}

// The check runs before assimp on every import of a text .X file (io/assimp_scene.h).
TEST(XTextCheckTest, RunsBeforeAssimpImports) {
  const std::string dir = testing::TempDir("x_text_import");
  const std::string path =
      WriteText(dir, "quad.x", testing::Replace(kQuad, "3;0,2,3;;", "3;0,-1,3;;"));
  EXPECT_THAT(ErrorOf([&] { ReadMeshWithAssimp(path); }),
              HasSubstr(path + ":" + std::to_string(LineOf(kQuad, "3;0,2,3;;")) +
                        ": expected a vertex index in 0..3, found '-1'"));
  EXPECT_THAT(ErrorOf([&] { ReadMesh(path); }), HasSubstr(path + ":"));
}

}  // namespace
}  // namespace deepcap
