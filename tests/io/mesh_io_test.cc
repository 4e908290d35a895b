#include "io/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "test_data.h"
#include "text_edit.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using testing::ErrorOf;

std::string WriteText(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A small textured mesh whose numbers need all 17 digits.
Mesh TexturedQuad(const std::string& texture_path) {
  Mesh mesh;
  mesh.vertices = {{0.1, 0.2, 1.0 / 3.0},
                   {1e-17, -2.5, 1234.5678901234567},
                   {-0.7, 3.0e5, 2.0 / 7.0},
                   {1.0, 1.0, -1.0}};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  mesh.texcoords = {{0.0, 0.0}, {1.0, 0.0}, {0.5, 1.0 / 3.0}, {0.25, 0.75}, {0.9, 0.1}};
  mesh.face_texcoords = {{0, 1, 2}, {4, 2, 3}};  // vertex 0 has two texcoords
  mesh.texture_path = texture_path;
  return mesh;
}

void ExpectSameMesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]) << i;
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t i = 0; i < a.faces.size(); ++i) EXPECT_EQ(a.faces[i], b.faces[i]) << i;
  ASSERT_EQ(a.texcoords.size(), b.texcoords.size());
  for (size_t i = 0; i < a.texcoords.size(); ++i) EXPECT_EQ(a.texcoords[i], b.texcoords[i]) << i;
  ASSERT_EQ(a.face_texcoords.size(), b.face_texcoords.size());
  for (size_t i = 0; i < a.face_texcoords.size(); ++i)
    EXPECT_EQ(a.face_texcoords[i], b.face_texcoords[i]) << i;
  EXPECT_EQ(a.texture_path, b.texture_path);
}

// ---- OBJ -------------------------------------------------------------------------------------

TEST(ObjTest, ReadsDdcTemplateQuickly) {
  const std::string path = testing::DdcPath("ddc.obj");
  DEEPCAP_REQUIRE_FILE(path);
  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = ReadObj(path);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.5);
  EXPECT_EQ(mesh.NumVertices(), 5514);
  EXPECT_EQ(mesh.NumFaces(), 11024);
  EXPECT_EQ(mesh.texcoords.size(), 5964u);
  EXPECT_EQ(mesh.face_texcoords.size(), 11024u);
  // mtllib ./ddc.obj.mtl names map_Kd ddc.png.
  EXPECT_EQ(mesh.texture_path,
            fs::absolute(testing::DdcPath("ddc.png")).lexically_normal().string());
  // First vertex exactly as written (colours after x y z are ignored), first face 1/1/1 2/2/2
  // 3/3/3.
  EXPECT_EQ(mesh.vertices[0], Eigen::Vector3d(485.561890, 1369.734497, 126.120674));
  EXPECT_EQ(mesh.faces[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.face_texcoords[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.texcoords[0], Eigen::Vector2d(0.594953, 0.817783));
  EXPECT_NO_THROW(mesh.Validate(path));
}

TEST(ObjTest, ReadsAllFaceFormsAndTriangulatesPolygons) {
  const std::string dir = testing::TempDir("obj_forms");
  const std::string path = WriteText(dir, "forms.obj",
                                     "# comment\r\n"
                                     "o thing\n"
                                     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                     "vn 0 0 1\n"
                                     "g group\ns off\n"
                                     "f 1/1 2/2 3/3 4/4\n"      // quad -> 2 triangles
                                     "f 1/1/1 2/2/1 3/3/1\n"    // v/vt/vn
                                     "f -4/-4 -3/-3 -2/-2\n");  // negative
  const Mesh mesh = ReadObj(path);
  ASSERT_EQ(mesh.NumFaces(), 4);
  EXPECT_EQ(mesh.faces[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.faces[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(mesh.faces[2], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.faces[3], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.face_texcoords[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_TRUE(mesh.texture_path.empty());

  const std::string plain = WriteText(dir, "plain.obj",
                                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nvn 0 0 1\n"
                                      "f 1//1 2//1 3//1\nf 3 2 1\n");
  const Mesh untextured = ReadObj(plain);
  EXPECT_EQ(untextured.NumFaces(), 2);
  EXPECT_FALSE(untextured.HasTexcoords());
  EXPECT_EQ(untextured.faces[1], Eigen::Vector3i(2, 1, 0));
}

TEST(ObjTest, ResolvesMaterialTexture) {
  const std::string dir = testing::TempDir("obj_mtl");
  fs::create_directories(dir + "/tex");
  WriteText(dir, "my materials.mtl",
            "newmtl other\nKd 1 1 1\nnewmtl skin\nmap_Kd -s 1 1 1 tex/skin.png\n");
  const std::string path = WriteText(dir, "a.obj",
                                     "mtllib my materials.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n"
                                     "usemtl skin\nf 1/1 2/1 3/1\n");
  EXPECT_EQ(ReadObj(path).texture_path, (fs::path(dir) / "tex" / "skin.png").string());
  // A missing .mtl leaves the mesh untextured instead of failing.
  const std::string lost = WriteText(dir, "b.obj", "mtllib gone.mtl\nusemtl x\nv 0 0 0\n");
  EXPECT_TRUE(ReadObj(lost).texture_path.empty());
}

TEST(ObjTest, RoundTripsWithTextureAndMtl) {
  const std::string dir = testing::TempDir("obj_round_trip");
  const std::string texture = dir + "/skin.png";
  const Mesh mesh = TexturedQuad(texture);
  const std::string path = dir + "/quad.obj";
  WriteObj(path, mesh);
  EXPECT_TRUE(fs::exists(dir + "/quad.mtl"));
  ExpectSameMesh(ReadObj(path), mesh);
  // Also through the extension dispatch, upper case.
  WriteMesh(dir + "/QUAD2.OBJ", mesh);
  ExpectSameMesh(ReadMesh(dir + "/QUAD2.OBJ"), mesh);
  // No temporary files are left behind.
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST(ObjTest, RoundTripsWithoutTexcoords) {
  const std::string dir = testing::TempDir("obj_round_trip_plain");
  Mesh mesh = TexturedQuad("");
  mesh.texcoords.clear();
  mesh.face_texcoords.clear();
  WriteObj(dir + "/plain.obj", mesh);
  EXPECT_FALSE(fs::exists(dir + "/plain.mtl"));
  ExpectSameMesh(ReadObj(dir + "/plain.obj"), mesh);
}

// Mutation check: 1e308 is finite, so the OBJ reader passed it on and the graph builder then
// wrote through used[-1].
TEST(ObjTest, RefusesAbsurdCoordinates) {
  const std::string dir = testing::TempDir("obj_far");
  for (const char* bad : {"1e308", "-2e7"}) {
    const std::string path =
        WriteText(dir, "far.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 ") + bad + " 0\nf 1 2 3\n");
    EXPECT_THAT(ErrorOf([&] { ReadObj(path); }),
                HasSubstr(path + ":3: expected vertex coordinates within +-1e7, found 'v 0 " + bad +
                          " 0'"));
  }
  const std::string edge = WriteText(dir, "edge.obj", "v 0 0 0\nv 1e7 0 0\nv 0 -1e7 0\nf 1 2 3\n");
  EXPECT_EQ(ReadObj(edge).NumVertices(), 3);
}

TEST(ObjTest, BadInputNamesFileLineAndExpectation) {
  const std::string dir = testing::TempDir("obj_bad");
  const std::string bad_number = WriteText(dir, "n.obj", "v 0 0 0\nv 1 2 x\n");
  EXPECT_THAT(ErrorOf([&] { ReadObj(bad_number); }),
              HasSubstr(bad_number + ":2: expected vertex z (a number), found 'x'"));
  const std::string range = WriteText(dir, "r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n");
  EXPECT_THAT(ErrorOf([&] { ReadObj(range); }),
              HasSubstr(range + ":4: expected vertex index in 1..3"));
  const std::string zero = WriteText(dir, "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_THAT(ErrorOf([&] { ReadObj(zero); }), HasSubstr(zero + ":4: expected vertex index"));
  const std::string texcoord =
      WriteText(dir, "t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
  EXPECT_THAT(ErrorOf([&] { ReadObj(texcoord); }),
              HasSubstr(texcoord + ":5: expected texcoord index in 1..1 or -1..-1, found '2'"));
  const std::string short_face = WriteText(dir, "f.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
  EXPECT_THAT(ErrorOf([&] { ReadObj(short_face); }),
              HasSubstr(short_face + ":3: expected a face with at least 3 corners"));
  const std::string mixed =
      WriteText(dir, "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3\n");
  EXPECT_THAT(ErrorOf([&] { ReadObj(mixed); }),
              HasSubstr(mixed + ":5: expected the same corner form"));
  const std::string truncated = WriteText(dir, "c.obj", "v 0 0 0\nv 1 0");
  EXPECT_THAT(ErrorOf([&] { ReadObj(truncated); }),
              HasSubstr(truncated + ":2: expected 'v x y z'"));
  const std::string garbage = WriteText(dir, "g.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n");
  EXPECT_THAT(ErrorOf([&] { ReadObj(garbage); }),
              HasSubstr(garbage + ":4: expected vertex index (an integer), found '3x'"));
}

// ---- PLY -------------------------------------------------------------------------------------

TEST(PlyTest, ReadsAsciiWithExtraPropertiesAndElements) {
  const std::string dir = testing::TempDir("ply_ascii");
  const std::string path = WriteText(dir, "a.ply",
                                     "ply\r\nformat ascii 1.0\ncomment hello\n"
                                     "element vertex 4\nproperty float x\nproperty float y\n"
                                     "property float z\nproperty uchar red\nproperty float s\n"
                                     "property float t\n"
                                     "element face 1\nproperty list uchar int vertex_indices\n"
                                     "property list uchar float junk\n"
                                     "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                                     "end_header\n"
                                     "0 0 0 255 0 0\n1 0 0 0 1 0\n1 1 0 0 1 1\n0 1 0 0 0 1\n"
                                     "4 0 1 2 3 2 0.5 0.5\n0 1\n");
  const Mesh mesh = ReadPly(path);
  ASSERT_EQ(mesh.NumVertices(), 4);
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(1, 1, 0));
  ASSERT_EQ(mesh.NumFaces(), 2);
  EXPECT_EQ(mesh.faces[1], Eigen::Vector3i(0, 2, 3));
  ASSERT_TRUE(mesh.HasTexcoords());
  EXPECT_EQ(mesh.texcoords[2], Eigen::Vector2d(1, 1));
  EXPECT_EQ(mesh.face_texcoords[1], Eigen::Vector3i(0, 2, 3));
}

TEST(PlyTest, ReadsPerCornerTexcoords) {
  const std::string dir = testing::TempDir("ply_wedge");
  const std::string path = WriteText(dir, "w.ply",
                                     "ply\nformat ascii 1.0\ncomment TextureFile skin.png\n"
                                     "element vertex 3\nproperty double x\nproperty double y\n"
                                     "property double z\nelement face 1\n"
                                     "property list uchar int vertex_indices\n"
                                     "property list uchar float texcoord\nend_header\n"
                                     "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0 0 1 0 0.5 1\n");
  const Mesh mesh = ReadPly(path);
  ASSERT_TRUE(mesh.HasTexcoords());
  ASSERT_EQ(mesh.texcoords.size(), 3u);
  EXPECT_EQ(mesh.texcoords[2], Eigen::Vector2d(0.5, 1.0));
  EXPECT_EQ(mesh.face_texcoords[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.texture_path, dir + "/skin.png");
}

template <typename T>
void Put(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

TEST(PlyTest, ReadsBinaryIndexTypeVariants) {
  const std::string dir = testing::TempDir("ply_binary");
  for (const char* index_type : {"int", "uint", "ushort"}) {
    std::string data = std::string("ply\nformat binary_little_endian 1.0\nelement vertex 3\n") +
                       "property double x\nproperty double y\nproperty double z\n" +
                       "property short extra\nelement face 1\nproperty list uchar " + index_type +
                       " vertex_indices\nend_header\n";
    for (int v = 0; v < 3; ++v) {
      Put<double>(&data, v * 0.1);
      Put<double>(&data, 1.0 / 3.0);
      Put<double>(&data, -v);
      Put<int16_t>(&data, 7);
    }
    Put<uint8_t>(&data, 3);
    for (int v : {2, 1, 0}) {
      if (std::string(index_type) == "ushort") {
        Put<uint16_t>(&data, v);
      } else {
        Put<int32_t>(&data, v);
      }
    }
    const Mesh mesh = ReadPly(WriteText(dir, std::string(index_type) + ".ply", data));
    ASSERT_EQ(mesh.NumVertices(), 3) << index_type;
    EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(0.2, 1.0 / 3.0, -2.0));
    ASSERT_EQ(mesh.NumFaces(), 1);
    EXPECT_EQ(mesh.faces[0], Eigen::Vector3i(2, 1, 0));
  }
}

TEST(PlyTest, ReadsAssimpSamples) {
  const std::string cube = testing::AssimpModelPath("PLY/cube_uv.ply");
  DEEPCAP_REQUIRE_FILE(cube);
  const Mesh uv = ReadPly(cube);
  EXPECT_EQ(uv.NumVertices(), 24);
  EXPECT_EQ(uv.NumFaces(), 12);
  EXPECT_TRUE(uv.HasTexcoords());
  const Mesh binary = ReadPly(testing::AssimpModelPath("PLY/cube_binary.ply"));
  EXPECT_EQ(binary.NumFaces(), 12);
  EXPECT_NO_THROW(binary.Validate("cube_binary"));
}

TEST(PlyTest, RoundTripsExactlyWithPerVertexTexcoords) {
  const std::string dir = testing::TempDir("ply_round_trip");
  Mesh mesh = TexturedQuad(dir + "/skin.png");
  mesh.texcoords = {{0.0, 0.0}, {1.0, 0.0}, {0.5, 1.0 / 3.0}, {0.25, 0.75}};
  mesh.face_texcoords = mesh.faces;  // one texcoord per vertex
  WritePly(dir + "/quad.ply", mesh);
  ExpectSameMesh(ReadPly(dir + "/quad.ply"), mesh);
  WriteMesh(dir + "/quad2.PLY", mesh);
  ExpectSameMesh(ReadMesh(dir + "/quad2.PLY"), mesh);
}

TEST(PlyTest, DropsTexcoordsThatAreNotPerVertex) {
  const std::string dir = testing::TempDir("ply_round_trip_seams");
  const Mesh mesh = TexturedQuad(dir + "/skin.png");  // vertex 0 has two texcoords
  WritePly(dir + "/quad.ply", mesh);
  const Mesh read = ReadPly(dir + "/quad.ply");
  EXPECT_EQ(read.vertices, mesh.vertices);
  EXPECT_EQ(read.faces, mesh.faces);
  EXPECT_FALSE(read.HasTexcoords());
  EXPECT_TRUE(read.texture_path.empty());
}

TEST(PlyTest, BadInputNamesFileLineAndExpectation) {
  const std::string dir = testing::TempDir("ply_bad");
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string wrong_magic = WriteText(dir, "magic.ply", "plx\nformat ascii 1.0\n");
  EXPECT_THAT(ErrorOf([&] { ReadPly(wrong_magic); }),
              HasSubstr(wrong_magic + ":1: expected 'ply', found 'plx'"));
  const std::string wrong_format =
      WriteText(dir, "format.ply", "ply\nformat binary_middle_endian 1.0\n");
  EXPECT_THAT(ErrorOf([&] { ReadPly(wrong_format); }),
              HasSubstr(wrong_format + ":2: expected format ascii, binary_little_endian or "
                                       "binary_big_endian, found 'binary_middle_endian'"));
  const std::string no_end =
      WriteText(dir, "noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n");
  EXPECT_THAT(ErrorOf([&] { ReadPly(no_end); }),
              HasSubstr(no_end + ":4: expected 'end_header' (file ends early)"));
  const std::string bad_type =
      WriteText(dir, "type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n");
  EXPECT_THAT(ErrorOf([&] { ReadPly(bad_type); }),
              HasSubstr(bad_type + ":4: expected 'property <type> <name>'"));
  const std::string bad_number =
      WriteText(dir, "number.ply", header + "0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(
      ErrorOf([&] { ReadPly(bad_number); }),
      HasSubstr(bad_number + ":11: expected a vertex element value (a number), found 'zero'"));
  const std::string truncated = WriteText(dir, "truncated.ply", header + "0 0 0\n1 0 0\n");
  EXPECT_THAT(ErrorOf([&] { ReadPly(truncated); }),
              HasSubstr(truncated + ":12: expected a vertex element (file ends early)"));
  const std::string range = WriteText(dir, "range.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_THAT(ErrorOf([&] { ReadPly(range); }),
              HasSubstr(range + ":13: expected a vertex index in 0..2, found '3'"));
  const std::string count =
      WriteText(dir, "count.ply", header + "0 0 0\n1 0 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(ErrorOf([&] { ReadPly(count); }),
              HasSubstr(count + ":11: expected a vertex element with 3 values, found '4 values'"));
  // Binary data cut short: the error gives the byte offset.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  for (int k = 0; k < 4; ++k) Put<float>(&binary, 1.0f);
  const std::string short_binary = WriteText(dir, "short.ply", binary);
  EXPECT_THAT(ErrorOf([&] { ReadPly(short_binary); }),
              HasSubstr(short_binary + ": expected a vertex element (file ends early) at byte"));
}

// ---- OFF -------------------------------------------------------------------------------------

std::string Shortest(double value) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof(buffer), value).ptr);
}

// `mesh` as OFF text, numbers in their shortest exact form.
std::string OffText(const Mesh& mesh, const std::string& keyword = "OFF") {
  std::string text = keyword + "\n" + std::to_string(mesh.NumVertices()) + " " +
                     std::to_string(mesh.NumFaces()) + " 0\n";
  for (const Eigen::Vector3d& v : mesh.vertices)
    text += Shortest(v.x()) + " " + Shortest(v.y()) + " " + Shortest(v.z()) + "\n";
  for (const Eigen::Vector3i& f : mesh.faces)
    text += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
            "\n";
  return text;
}

TEST(OffTest, RoundTripsExactly) {
  const std::string dir = testing::TempDir("off_round_trip");
  Mesh mesh = TexturedQuad("");
  mesh.texcoords.clear();
  mesh.face_texcoords.clear();
  const std::string path = WriteText(dir, "quad.off", OffText(mesh));
  ExpectSameMesh(ReadOff(path), mesh);
  // Through the extension dispatch (upper case), with the scale option.
  const std::string upper = WriteText(dir, "QUAD.OFF", OffText(mesh));
  ExpectSameMesh(ReadMesh(upper), mesh);
  MeshReadOptions options;
  options.scale = 1000.0;
  EXPECT_EQ(ReadMesh(upper, options).vertices[2], mesh.vertices[2] * 1000.0);
  // The DDC graph mesh written as OFF reads back as the OBJ it came from.
  const std::string graph = testing::DdcPath("ddc_graph.obj");
  if (fs::exists(graph)) {
    Mesh obj = ReadObj(graph);
    obj.texcoords.clear();
    obj.face_texcoords.clear();
    obj.texture_path.clear();
    ExpectSameMesh(ReadOff(WriteText(dir, "graph.off", OffText(obj))), obj);
  }
}

TEST(OffTest, ReadsHeaderVariantsCommentsAndPolygons) {
  const std::string dir = testing::TempDir("off_variants");
  // assimp-testmodels' cube: six quads, fan-triangulated in corner order.
  const std::string cube = testing::AssimpModelPath("OFF/Cube.off");
  if (fs::exists(cube)) {
    const Mesh mesh = ReadMesh(cube);
    EXPECT_EQ(mesh.NumVertices(), 8);
    ASSERT_EQ(mesh.NumFaces(), 12);
    EXPECT_EQ(mesh.faces[0], Eigen::Vector3i(0, 1, 3));
    EXPECT_EQ(mesh.faces[1], Eigen::Vector3i(0, 3, 2));
    EXPECT_EQ(ReadOff(testing::AssimpModelPath("OFF/Wuson.off")).NumFaces(), 3732);
  }
  const std::string faces = "3 0 1 2\n4 0 1 2 3 255 0 0\n";  // the second with an RGB colour
  const std::string commented = WriteText(dir, "commented.off",
                                          "# made by hand\nOFF # keyword\n\n4 2 0\n"
                                          "0 0 0\n1 0 0 # x\n1 1 0\n0 1 0\r\n" +
                                              faces + "# the end\n");
  const Mesh a = ReadOff(commented);
  EXPECT_EQ(a.NumVertices(), 4);
  ASSERT_EQ(a.NumFaces(), 3);
  EXPECT_EQ(a.faces[2], Eigen::Vector3i(0, 2, 3));
  EXPECT_FALSE(a.HasTexcoords());
  // Counts on the keyword's line; no keyword at all; no edge count.
  const std::string vertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  ExpectSameMesh(ReadOff(WriteText(dir, "oneline.off", "OFF 4 2 0\n" + vertices + faces)), a);
  ExpectSameMesh(ReadOff(WriteText(dir, "bare.off", "4 2\n" + vertices + faces)), a);
  // COFF (RGB or RGBA), NOFF, CNOFF: the extra values are read and checked, not kept.
  ExpectSameMesh(ReadOff(WriteText(dir, "c.off",
                                   "COFF\n4 2 0\n0 0 0 255 0 0\n1 0 0 0 255 0 255\n"
                                   "1 1 0 0.5 0.5 0.5 1\n0 1 0 0 0 1\n" +
                                       faces)),
                 a);
  ExpectSameMesh(ReadOff(WriteText(dir, "n.off",
                                   "NOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n"
                                   "0 1 0 0 0 1\n" +
                                       faces)),
                 a);
  ExpectSameMesh(ReadOff(WriteText(dir, "cn.off",
                                   "CNOFF\n4 2 0\n0 0 0 0 0 1 9 9 9\n1 0 0 0 0 1 9 9 9\n"
                                   "1 1 0 0 0 1 9 9 9\n0 1 0 0 0 1 9 9 9 9\n" +
                                       faces)),
                 a);
  // STOFF: per-vertex texcoords.
  const Mesh st = ReadOff(WriteText(dir, "st.off",
                                    "STOFF\n4 2 0\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n"
                                    "0 1 0 0 0.25\n" +
                                        faces));
  ASSERT_EQ(st.texcoords.size(), 4u);
  EXPECT_EQ(st.texcoords[3], Eigen::Vector2d(0.0, 0.25));
  EXPECT_EQ(st.face_texcoords, st.faces);
  EXPECT_NO_THROW(st.Validate("st.off"));
}

// Mutation check: assimp's OFF loader read -1, -2147483648, -inf and binary bytes in a face
// index as vertex 0 without a word; a raised or lowered count could pass as well. Each is one
// line naming the file and the line now.
TEST(OffTest, BadInputNamesFileLineAndExpectation) {
  const std::string dir = testing::TempDir("off_bad");
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string faces = "3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n";
  struct Case {
    std::string name, text, error;
  };
  const std::vector<Case> cases = {
      {"keyword", "4OFF\n4 4 0\n" + vertices + faces,
       ":1: expected an OFF header ([ST][C][N]OFF) or the vertex and face counts, found '4OFF'"},
      {"binary", "OFF BINARY\n", ":1: expected an ASCII OFF file (binary OFF is not read)"},
      {"empty", "",
       ":1: expected an OFF header ([ST][C][N]OFF) or the vertex and face counts "
       "(file ends early)"},
      {"counts", "OFF\n4\n" + vertices + faces,
       ":2: expected the counts 'vertices faces edges', found '1 value'"},
      {"negative_count", "OFF\n-4 4 0\n" + vertices + faces,
       ":2: expected a vertex count (an integer in 0..2147483647), found '-4'"},
      {"wrapping_count", "OFF\n4 4294967300 0\n" + vertices + faces,
       ":2: expected a face count (an integer in 0..2147483647), found '4294967300'"},
      {"huge_count", "OFF\n4 100000000 0\n" + vertices + faces,
       ":2: expected vertex and face counts that fit in the file's 74 bytes, found '4 100000000'"},
      {"no_faces", "OFF\n4 0 0\n" + vertices, ":2: expected a face count of at least 1, found '0'"},
      {"short_vertex", "OFF\n4 4 0\n0 0 0\n1 0\n0 1 0\n0 0 1\n" + faces,
       ":4: expected a vertex line with 3 values, found '2 values'"},
      {"nan", "OFF\n4 4 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n" + faces,
       ":4: expected a vertex value (a finite number), found 'nan'"},
      {"far", "OFF\n4 4 0\n0 0 0\n1 -1e308 0\n0 1 0\n0 0 1\n" + faces,
       ":4: expected vertex coordinates within +-1e7, found '1 -1e308 0'"},
      {"minus_one", "OFF\n4 4 0\n" + vertices + "3 0 1 2\n3 0 -1 3\n3 0 2 3\n3 1 2 3\n",
       ":8: expected a vertex index in 0..3, found '-1'"},
      {"int_min", "OFF\n4 4 0\n" + vertices + "3 0 1 2\n3 0 1 3\n3 -2147483648 2 3\n3 1 2 3\n",
       ":9: expected a vertex index in 0..3, found '-2147483648'"},
      {"minus_inf", "OFF\n4 4 0\n" + vertices + "3 -inf 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n",
       ":7: expected a vertex index in 0..3, found '-inf'"},
      {"binary_bytes", "OFF\n4 4 0\n" + vertices + "3 0 1 2\n3 0 \x01\x02\x03 3\n3 0 2 3\n",
       ":8: expected a vertex index in 0..3, found '\\x01\\x02\\x03'"},
      {"index_count", "OFF\n4 4 0\n" + vertices + "3 0 1 2\n3 0 1 4\n3 0 2 3\n3 1 2 3\n",
       ":8: expected a vertex index in 0..3, found '4'"},
      {"two_corners", "OFF\n4 4 0\n" + vertices + "2 0 1\n" + faces,
       ":7: expected a face with at least 3 corners, found '2'"},
      {"raised_corners", "OFF\n4 4 0\n" + vertices + "4 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n",
       ":7: expected a face line with 4 vertex indices (then optionally 3 or 4 colour values), "
       "found '3 values after the corner count'"},
      {"corner_count", "OFF\n4 4 0\n" + vertices + "x 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n",
       ":7: expected a face corner count (a non-negative integer), found 'x'"},
      {"raised_faces", "OFF\n4 5 0\n" + vertices + faces,
       ":11: expected face 4 of 5 faces (file ends early)"},
      {"lowered_faces", "OFF\n4 3 0\n" + vertices + faces,
       ":10: expected the end of the file after the 3 faces the header counts, found '3'"},
      {"raised_vertices", "OFF\n5 4 0\n" + vertices + faces,
       ":7: expected a vertex line with 3 values, found '4 values'"},
      {"lowered_vertices", "OFF\n3 4 0\n0 0 0\n1 0 0\n0 1 0\n0.5 0 1\n" + faces,
       ":6: expected a face corner count (a non-negative integer), found '0.5'"},
      {"truncated", "OFF\n4 4 0\n" + vertices + "3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1",
       ":10: expected a face line with 3 vertex indices (then optionally 3 or 4 colour values), "
       "found '1 value after the corner count'"},
      {"cut_counts", "OFF\n4 4 0\n" + vertices + "3 0 1 2\n3 0 1 3\n3 0",
       ":2: expected vertex and face counts that fit in the file's 53 bytes, found '4 4'"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteText(dir, c.name + ".off", c.text);
    EXPECT_THAT(ErrorOf([&] { ReadOff(path); }), HasSubstr(path + c.error)) << c.name;
  }
  // The edges of the coordinate range are valid.
  const std::string edge =
      WriteText(dir, "edge.off", "OFF\n4 4 0\n0 0 0\n1e7 0 0\n0 -1e7 0\n0 0 1\n" + faces);
  EXPECT_EQ(ReadOff(edge).NumFaces(), 4);
}

// ---- assimp and dispatch ---------------------------------------------------------------------

TEST(AssimpMeshTest, ReadsOtherFormats) {
  const std::string gltf = testing::AssimpModelPath("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  DEEPCAP_REQUIRE_FILE(gltf);
  const Mesh box = ReadMesh(gltf);
  EXPECT_EQ(box.NumFaces(), 12);
  EXPECT_EQ(box.NumVertices(), 24);
  EXPECT_TRUE(box.HasTexcoords());
  EXPECT_EQ(fs::path(box.texture_path).filename(), "CesiumLogoFlat.png");
  EXPECT_TRUE(fs::path(box.texture_path).is_absolute());
  EXPECT_NEAR(box.Bounds().sizes().maxCoeff(), 1.0, 1e-6);

  const Mesh fbx = ReadMesh(testing::AssimpModelPath("FBX/box.fbx"));
  EXPECT_EQ(fbx.NumFaces(), 12);
  const Mesh duck = ReadMesh(testing::AssimpModelPath("Collada/duck.dae"));
  EXPECT_EQ(duck.NumFaces(), 4212);
  const Mesh x = ReadMesh(testing::AssimpModelPath("X/test.x"));
  EXPECT_EQ(x.NumFaces(), 12);
  const Mesh stl = ReadMesh(testing::AssimpModelPath("STL/Spider_ascii.stl"));
  EXPECT_EQ(stl.NumFaces(), 1368);
  for (const Mesh* mesh : {&box, &fbx, &duck, &x, &stl}) EXPECT_NO_THROW(mesh->Validate("assimp"));

  // options.scale multiplies positions.
  MeshReadOptions options;
  options.scale = 1000.0;
  const Mesh big = ReadMesh(gltf, options);
  EXPECT_NEAR(big.Bounds().sizes().maxCoeff(), 1000.0, 1e-3);
}

TEST(AssimpMeshTest, MergesMeshesInWorldCoordinates) {
  const std::string path = testing::AssimpModelPath("X/BCN_Epileptic.X");
  DEEPCAP_REQUIRE_FILE(path);
  // Three parts, each placed by its node (the naive, unskinned placement).
  const Mesh mesh = ReadMeshWithAssimp(path);
  EXPECT_EQ(mesh.NumFaces(), 1966 + 2036 + 1124);
  // The nodes turn the parts z-up and move the head: this naive placement is not the skinned
  // rest pose (see assimp_character.h), which is 378 mm deep.
  EXPECT_GT(mesh.Bounds().sizes().y(), 600.0 / 1000.0);
}

// A tetrahedron as OFF, with `faces` as the declared face count and `body` after the vertices.
std::string Off(int faces, const std::string& vertices, const std::string& body) {
  return "OFF\n4 " + std::to_string(faces) + " 0\n" + vertices + body;
}
constexpr char kOffVertices[] = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
constexpr char kOffFaces[] = "3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n";

// Mutation check: a truncated OFF or one whose face count was raised reached assimp's
// TriangulateProcess unvalidated and aborted on its ai_assert; an out-of-range index was clamped
// to the last vertex and a bad corner count dropped the face, both silently.
TEST(AssimpMeshTest, RefusesTruncatedOrInconsistentOff) {
  const std::string dir = testing::TempDir("mesh_bad_off");
  const std::string good = WriteText(dir, "good.off", Off(4, kOffVertices, kOffFaces));
  EXPECT_EQ(ReadMeshWithAssimp(good).NumFaces(), 4);
  const std::string raised = WriteText(dir, "raised.off", Off(5, kOffVertices, kOffFaces));
  EXPECT_THAT(ErrorOf([&] { ReadMeshWithAssimp(raised); }), HasSubstr(raised + ": expected"));
  const std::string truncated =
      WriteText(dir, "truncated.off", Off(4, kOffVertices, "3 0 1 2\n3 0 1 3\n3 0"));
  EXPECT_THAT(ErrorOf([&] { ReadMeshWithAssimp(truncated); }), HasSubstr(truncated + ": expected"));
  const std::string index =
      WriteText(dir, "index.off", Off(4, kOffVertices, "3 0 1 2\n3 0 1 3\n3 0 2 7\n3 1 2 3\n"));
  EXPECT_THAT(ErrorOf([&] { ReadMeshWithAssimp(index); }),
              HasSubstr(index + ": expected a scene assimp reads without errors, found: "));
  const std::string corners =
      WriteText(dir, "corners.off", Off(4, kOffVertices, "3 0 1 2\nnan 0 1 3\n3 0 2 3\n3 1 2 3\n"));
  EXPECT_THAT(ErrorOf([&] { ReadMeshWithAssimp(corners); }), HasSubstr(corners + ": expected"));
}

// Mutation check: inf or 1e308 coordinates passed through to the graph builder.
TEST(AssimpMeshTest, RefusesNonFiniteOrAbsurdCoordinates) {
  const std::string dir = testing::TempDir("mesh_far_off");
  for (const char* bad : {"inf", "-1e308", "2e7"}) {
    const std::string path =
        WriteText(dir, std::string("far") + bad + ".off",
                  Off(4, std::string("0 0 0\n1 0 0\n0 ") + bad + " 0\n0 0 1\n", kOffFaces));
    EXPECT_THAT(ErrorOf([&] { ReadMeshWithAssimp(path); }),
                HasSubstr(path + ": expected vertex coordinates finite and within +-1e7, found "
                                 "vertex "))
        << bad;
  }
}

TEST(MeshIoTest, MissingOrNonMeshFilesNameTheFile) {
  const std::string dir = testing::TempDir("mesh_missing");
  for (const std::string name : {"none.obj", "none.ply", "none.off", "none.fbx"}) {
    const std::string path = dir + "/" + name;
    EXPECT_THAT(ErrorOf([&] { ReadMesh(path); }), HasSubstr(path + ": cannot open file"));
  }
  const std::string text = WriteText(dir, "notes.obj", "this is not a mesh\n");
  EXPECT_THAT(ErrorOf([&] { ReadMesh(text); }),
              HasSubstr(text + ":1: expected OBJ vertex lines ('v x y z') (none in the file)"));
  const std::string junk = WriteText(dir, "junk.dae", "this is not a mesh\n");
  EXPECT_THAT(ErrorOf([&] { ReadMesh(junk); }), HasSubstr(junk + ": expected"));
  EXPECT_THAT(ErrorOf([&] { WriteMesh(dir + "/out.stl", TexturedQuad("")); }),
              HasSubstr(dir + "/out.stl: expected a mesh file name ending in .obj or .ply"));
  EXPECT_FALSE(fs::exists(dir + "/out.stl"));
}

}  // namespace
}  // namespace deepcap
