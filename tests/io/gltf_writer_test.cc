#include "io/gltf_writer.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/error.h"
#include "export_test_data.h"
#include "io/character_io.h"
#include "io/skeletool_motion.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

using testing::ExportTestCharacter;
using testing::ExportTestMotion;
using ::testing::HasSubstr;
using testing::Poses;

// The template skinned with all of its weights (linear blend), moved by a wave: a surface that
// 4 glTF joints cannot give, as a deformed prediction is.
std::vector<std::vector<Eigen::Vector3d>> Surfaces(const Character& c, const Motion& motion) {
  std::vector<RigidTransformd> rest, pose;
  ComputeWorldFromJoint(c.skeleton, c.rest_dofs.data(), &rest);
  std::vector<std::vector<Eigen::Vector3d>> surfaces;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    ComputeWorldFromJoint(c.skeleton, motion.frames[f].data(), &pose);
    std::vector<Eigen::Vector3d> surface;
    for (int v = 0; v < c.mesh.NumVertices(); ++v) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int k = c.skin.vertex_begin[v]; k < c.skin.vertex_begin[v + 1]; ++k) {
        const int j = c.skin.bone_joint[c.skin.influence_bone[k]];
        p += c.skin.influence_weight[k] * (pose[j] * (rest[j].Inverse() * c.mesh.vertices[v]));
      }
      p += Eigen::Vector3d(0, 5.0 * std::sin(0.01 * c.mesh.vertices[v].x() + f), 0);
      surface.push_back(p);
    }
    surfaces.push_back(surface);
  }
  return surfaces;
}

GltfWriteOptions Options(const Motion& motion,
                         const std::vector<std::vector<Eigen::Vector3d>>* surfaces) {
  GltfWriteOptions options;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    options.times_s.push_back((motion.frame_ids[f] - motion.frame_ids[0]) / 30.0);
    options.frame_ids.push_back(motion.frame_ids[f]);
  }
  options.surfaces = surfaces;
  return options;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The JSON chunk of a .glb.
nlohmann::json GlbJson(const std::string& bytes) {
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

// The skinned, morphed surface at animation key `key` of an imported scene (mm), per vertex of
// the first mesh: what a glTF viewer shows at that frame.
std::vector<Eigen::Vector3d> ImportedSurface(const aiScene* scene, unsigned key, int morph) {
  const aiMesh* mesh = scene->mMeshes[0];
  const auto world = testing::AssimpNodeWorldAtKey(scene, key);
  std::vector<Eigen::Vector3d> out(mesh->mNumVertices, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> base(mesh->mNumVertices);
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    const aiVector3D& p = morph >= 0 ? mesh->mAnimMeshes[morph]->mVertices[v] : mesh->mVertices[v];
    base[v] = Eigen::Vector3d(p.x, p.y, p.z);
  }
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    const Eigen::Matrix4d m = world.at(bone->mName.C_Str()) * ToEigen(bone->mOffsetMatrix);
    for (unsigned k = 0; k < bone->mNumWeights; ++k) {
      const aiVertexWeight& w = bone->mWeights[k];
      out[w.mVertexId] +=
          w.mWeight * (m.block<3, 3>(0, 0) * base[w.mVertexId] + m.block<3, 1>(0, 3));
    }
  }
  for (Eigen::Vector3d& p : out) p *= 1000.0;
  return out;
}

TEST(GltfWriter, VertexLayoutSplitsSeamsAfterTheTemplateVertices) {
  const Character c = ExportTestCharacter();
  const GltfVertexLayout layout = MakeGltfVertexLayout(c.mesh);
  const int n = c.mesh.NumVertices();
  // Each tetrahedron's last face has texcoords of its own: its 3 corners are split.
  ASSERT_EQ(static_cast<int>(layout.template_vertex.size()), n + 3 * 13);
  for (int v = 0; v < n; ++v) EXPECT_EQ(layout.template_vertex[v], v);
  ASSERT_EQ(layout.faces.size(), c.mesh.faces.size());
  for (size_t f = 0; f < c.mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(layout.template_vertex[layout.faces[f][k]], c.mesh.faces[f][k]);
      EXPECT_EQ(layout.texcoord[layout.faces[f][k]], c.mesh.texcoords[c.mesh.face_texcoords[f][k]]);
    }
  }
  Mesh plain = c.mesh;
  plain.texcoords.clear();
  plain.face_texcoords.clear();
  EXPECT_EQ(static_cast<int>(MakeGltfVertexLayout(plain).template_vertex.size()), n);
}

TEST(GltfWriter, KeepsTheFourLargestWeightsRenormalised) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  double dropped = 0.0;
  const auto influences = LimitSkinInfluences(c.skin, s, c.mesh.NumVertices(), 4, &dropped);
  EXPECT_NEAR(dropped, 0.15, 1e-12);  // of 0.4, 0.2, 0.15, 0.1, 0.1, 0.05
  for (int v = 0; v < c.mesh.NumVertices(); ++v) {
    ASSERT_EQ(influences[v].size(), 4u);
    EXPECT_NEAR(influences[v][0].second, 0.4 / 0.85, 1e-12);
    EXPECT_NEAR(influences[v][3].second, 0.1 / 0.85, 1e-12);
    double sum = 0;
    for (const auto& [joint, w] : influences[v]) sum += w;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    // The first bone of a vertex is the one its tetrahedron sits on.
    EXPECT_EQ(influences[v][0].first, s.ChainOf(c.skin.bone_joint[v / 4]));
  }
  Skin short_skin = c.skin;
  short_skin.vertex_begin.pop_back();
  EXPECT_THROW(LimitSkinInfluences(short_skin, s, c.mesh.NumVertices(), 4), Error);
}

TEST(GltfWriter, AssimpReadsTheMeshSkinNodesAnimationAndSurface) {
  Character c = ExportTestCharacter();
  const std::string dir = testing::TempDir("gltf_writer_assimp");
  c.mesh.texture_path = dir + "/texture.png";
  cv::imwrite(c.mesh.texture_path, cv::Mat(4, 4, CV_8UC3, cv::Scalar(10, 200, 30)));
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const Motion motion = ExportTestMotion(c, 6);
  const auto poses = Poses(c, s, motion);
  const auto surfaces = Surfaces(c, motion);
  const std::string path = dir + "/out.glb";
  const GltfWriteReport report =
      WriteGlb(path, c.mesh, c.skin, s, poses, Options(motion, &surfaces));
  EXPECT_EQ(report.vertices, c.mesh.NumVertices() + 39);
  EXPECT_EQ(report.joints, 13);
  EXPECT_EQ(report.morph_targets, 6);
  EXPECT_TRUE(report.texture);
  EXPECT_NEAR(report.max_dropped_weight, 0.15, 1e-12);
  EXPECT_GT(report.max_residual_mm, 1.0);
  EXPECT_LT(report.max_surface_error_mm, 1e-9);

  const std::string bytes = ReadBytes(path);
  ASSERT_GT(bytes.size(), 20u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(report.bytes, bytes.size());
  const nlohmann::json json = GlbJson(bytes);
  EXPECT_EQ(json["asset"]["version"], "2.0");
  EXPECT_EQ(json["images"][0]["mimeType"], "image/png");
  EXPECT_EQ(json["meshes"][0]["extras"]["targetNames"][1], "frame_000012");

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* mesh = scene->mMeshes[0];
  EXPECT_EQ(static_cast<int>(mesh->mNumVertices), report.vertices);
  EXPECT_EQ(static_cast<int>(mesh->mNumFaces), c.mesh.NumFaces());
  EXPECT_EQ(scene->mNumTextures, 1u);  // embedded
  ASSERT_TRUE(mesh->HasTextureCoords(0));
  // glTF's v runs down the image.
  EXPECT_NEAR(mesh->mTextureCoords[0][0].y, c.mesh.texcoords[c.mesh.face_texcoords[0][0]].y(),
              1e-6);  // assimp flips v back on import

  // Skin: 13 bones, at most 4 weights per vertex summing to 1, as LimitSkinInfluences gives.
  const auto influences = LimitSkinInfluences(c.skin, s, c.mesh.NumVertices(), 4);
  const GltfVertexLayout layout = MakeGltfVertexLayout(c.mesh);
  EXPECT_EQ(mesh->mNumBones, 13u);
  std::vector<double> sum(mesh->mNumVertices, 0.0);
  std::vector<int> count(mesh->mNumVertices, 0);
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    int e = -1;
    for (int j = 0; j < s.NumJoints(); ++j)
      if (s.joints()[j].name == bone->mName.C_Str()) e = j;
    ASSERT_GE(e, 0) << bone->mName.C_Str();
    for (unsigned k = 0; k < bone->mNumWeights; ++k) {
      const aiVertexWeight& w = bone->mWeights[k];
      if (w.mWeight == 0) continue;
      sum[w.mVertexId] += w.mWeight;
      ++count[w.mVertexId];
      double expected = 0;
      for (const auto& [joint, weight] : influences[layout.template_vertex[w.mVertexId]])
        if (joint == e) expected = weight;
      EXPECT_NEAR(w.mWeight, expected, 1e-6);
    }
  }
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    EXPECT_NEAR(sum[v], 1.0, 1e-6) << v;
    EXPECT_LE(count[v], 4) << v;
  }

  // Nodes: every export joint, under its parent.
  for (const ExportJoint& j : s.joints()) {
    const aiNode* node = scene->mRootNode->FindNode(j.name.c_str());
    ASSERT_NE(node, nullptr) << j.name;
    if (j.parent >= 0) {
      EXPECT_EQ(std::string(node->mParent->mName.C_Str()), s.joints()[j.parent].name);
    }
  }

  // Animation: a rotation key per frame for every joint, the root's translation too.
  ASSERT_EQ(scene->mNumAnimations, 1u);
  const aiAnimation* animation = scene->mAnimations[0];
  EXPECT_EQ(animation->mNumChannels, 13u);
  for (unsigned ch = 0; ch < animation->mNumChannels; ++ch) {
    const aiNodeAnim* channel = animation->mChannels[ch];
    EXPECT_EQ(channel->mNumRotationKeys, 6u) << channel->mNodeName.C_Str();
    if (std::string(channel->mNodeName.C_Str()) == "root_rx") {
      EXPECT_EQ(channel->mNumPositionKeys, 6u);
    }
  }
  EXPECT_NEAR(animation->mChannels[0]->mRotationKeys[5].mTime /
                  (animation->mTicksPerSecond > 0 ? animation->mTicksPerSecond : 1.0),
              10.0 / 30.0, 1e-4);

  // Morph targets and the surface a viewer shows at each frame: within float precision of the
  // given surfaces (2e-7 relative in metres: 3e-4 mm at 1.5 m, after a few products).
  ASSERT_EQ(mesh->mNumAnimMeshes, 6u);
  double worst = 0.0, worst_without = 0.0;
  for (unsigned f = 0; f < 6; ++f) {
    const std::vector<Eigen::Vector3d> shown = ImportedSurface(scene, f, static_cast<int>(f));
    const std::vector<Eigen::Vector3d> skinned = ImportedSurface(scene, f, -1);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const Eigen::Vector3d& truth = surfaces[f][layout.template_vertex[v]];
      worst = std::max(worst, (shown[v] - truth).norm());
      worst_without = std::max(worst_without, (skinned[v] - truth).norm());
    }
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(worst_without, 1.0);  // the residuals matter
}

TEST(GltfWriter, WithoutSurfacesHoldsNoMorphTargets) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const Motion motion = ExportTestMotion(c, 3);
  const std::string path = testing::TempDir("gltf_writer_plain") + "/plain.glb";
  const GltfWriteReport report =
      WriteGlb(path, c.mesh, c.skin, s, Poses(c, s, motion), Options(motion, nullptr));
  EXPECT_EQ(report.morph_targets, 0);
  EXPECT_FALSE(report.texture);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  EXPECT_EQ(scene->mMeshes[0]->mNumAnimMeshes, 0u);
  EXPECT_EQ(scene->mAnimations[0]->mChannels[0]->mNumRotationKeys, 3u);
}

TEST(GltfWriter, RejectsMismatchedInputs) {
  const Character c = ExportTestCharacter();
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const Motion motion = ExportTestMotion(c, 2);
  const auto poses = Poses(c, s, motion);
  const std::string path = testing::TempDir("gltf_writer_errors") + "/bad.glb";
  auto surfaces = Surfaces(c, motion);
  surfaces[1].pop_back();
  try {
    WriteGlb(path, c.mesh, c.skin, s, poses, Options(motion, &surfaces));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.glb: expected 52 vertices in the surface of frame 12"));
  }
  GltfWriteOptions options = Options(motion, nullptr);
  options.times_s = {0.0, 0.0};
  EXPECT_THROW(WriteGlb(path, c.mesh, c.skin, s, poses, options), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(GltfWriter, DdcSurfaceIsShownExactlyAtEveryFrame) {
  const std::string character_path = testing::DdcPath("ddc.character");
  const std::string motion_path = testing::DdcPath("skeletoolToGTPose/poseAngles.motion");
  DEEPCAP_REQUIRE_FILE(character_path);
  DEEPCAP_REQUIRE_FILE(motion_path);
  const Character c = LoadCharacter(character_path);
  const ExportSkeleton s(c.skeleton, c.skin, c.rest_dofs);
  const Motion all = ReadSkeletoolMotion(motion_path, c.skeleton.NumDofs());
  Motion motion;
  for (int f : {0, 300, 600}) {
    motion.frame_ids.push_back(f);
    motion.frames.push_back(all.frames[f]);
  }
  const auto poses = Poses(c, s, motion);
  const auto surfaces = Surfaces(c, motion);  // 6 weights per vertex and a wave
  const std::string path = testing::TempDir("gltf_writer_ddc") + "/ddc.glb";
  const GltfWriteReport report =
      WriteGlb(path, c.mesh, c.skin, s, poses, Options(motion, &surfaces));
  EXPECT_TRUE(report.texture);
  EXPECT_EQ(report.joints, 73);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  const GltfVertexLayout layout = MakeGltfVertexLayout(c.mesh);
  ASSERT_EQ(scene->mMeshes[0]->mNumVertices, layout.template_vertex.size());
  double worst = 0.0;
  for (unsigned f = 0; f < 3; ++f) {
    const std::vector<Eigen::Vector3d> shown = ImportedSurface(scene, f, static_cast<int>(f));
    for (size_t v = 0; v < shown.size(); ++v)
      worst = std::max(worst, (shown[v] - surfaces[f][layout.template_vertex[v]]).norm());
  }
  EXPECT_LT(worst, 0.01);
}

}  // namespace
}  // namespace deepcap
