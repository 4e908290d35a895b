#include "io/mesh_frames.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <filesystem>

#include "core/error.h"
#include "export_test_data.h"
#include "io/mesh_io.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// The template's vertices moved, with digits a float cannot hold.
std::vector<Eigen::Vector3d> Moved(const Mesh& mesh) {
  std::vector<Eigen::Vector3d> v = mesh.vertices;
  for (size_t i = 0; i < v.size(); ++i) v[i] += Eigen::Vector3d(1.0 / 3.0, -1234.56789012345, i);
  return v;
}

TEST(MeshFrames, NamesFilesBySixDigitFrameNumbers) {
  EXPECT_EQ(MeshFramePath("out", 7, MeshFrameFormat::kObj), "out/000007.obj");
  EXPECT_EQ(MeshFramePath("out/", 123456, MeshFrameFormat::kPly), "out/123456.ply");
  EXPECT_EQ(ParseMeshFrameFormat("obj", "--x"), MeshFrameFormat::kObj);
  EXPECT_EQ(ParseMeshFrameFormat("ply", "--x"), MeshFrameFormat::kPly);
  try {
    ParseMeshFrameFormat("stl", "--mesh_format");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--mesh_format: expected obj or ply, found 'stl'");
  }
}

TEST(MeshFrames, WritesTheTemplateWithTheFramesVerticesExactly) {
  Mesh mesh = testing::ExportTestCharacter().mesh;
  const std::string dir = testing::TempDir("mesh_frames") + "/frames";
  mesh.texture_path = dir + "/../texture.png";
  const std::vector<Eigen::Vector3d> vertices = Moved(mesh);
  WriteMeshFrame(dir, 12, MeshFrameFormat::kObj, mesh, vertices);
  WriteMeshFrame(dir, 12, MeshFrameFormat::kPly, mesh, vertices);
  // Read back natively: exact, with the template's faces and texcoords.
  const Mesh obj = ReadMesh(dir + "/000012.obj");
  EXPECT_EQ(obj.vertices, vertices);
  EXPECT_EQ(obj.faces, mesh.faces);
  EXPECT_EQ(obj.texcoords, mesh.texcoords);
  EXPECT_EQ(obj.face_texcoords, mesh.face_texcoords);
  EXPECT_EQ(std::filesystem::path(obj.texture_path).filename(), "texture.png");
  EXPECT_EQ(ReadMesh(dir + "/000012.ply").vertices, vertices);
  // Through assimp (floats): every face corner within 0.01 mm of its vertex.
  for (const char* name : {"/000012.obj", "/000012.ply"}) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(dir + name, aiProcess_Triangulate);
    ASSERT_NE(scene, nullptr) << importer.GetErrorString();
    ASSERT_EQ(scene->mNumMeshes, 1u);
    const aiMesh* m = scene->mMeshes[0];
    ASSERT_EQ(static_cast<int>(m->mNumFaces), mesh.NumFaces()) << name;
    double worst = 0.0;
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      ASSERT_EQ(m->mFaces[f].mNumIndices, 3u);
      for (int k = 0; k < 3; ++k) {
        const aiVector3D& p = m->mVertices[m->mFaces[f].mIndices[k]];
        worst =
            std::max(worst, (Eigen::Vector3d(p.x, p.y, p.z) - vertices[mesh.faces[f][k]]).norm());
      }
    }
    EXPECT_LT(worst, 0.01) << name;
  }
}

TEST(MeshFrames, RefusesAVertexCountOtherThanTheTemplates) {
  const Mesh mesh = testing::ExportTestCharacter().mesh;
  const std::string dir = testing::TempDir("mesh_frames_count");
  std::vector<Eigen::Vector3d> vertices = mesh.vertices;
  vertices.pop_back();
  try {
    WriteMeshFrame(dir, 3, MeshFrameFormat::kPly, mesh, vertices);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("000003.ply: expected 52 vertices (the template's), found 51"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/000003.ply"));
}

}  // namespace
}  // namespace deepcap
