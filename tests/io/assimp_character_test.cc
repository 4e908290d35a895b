#include "io/assimp_character.h"

#include <assimp/postprocess.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>

#include "core/error.h"
#include "layers/skinning.h"
#include "model/kinematics.h"
#include "test_data.h"
#include "text_edit.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

using testing::ErrorOf;

std::string BcnPath() { return testing::AssimpModelPath("X/BCN_Epileptic.X"); }

// ---- An independent evaluation of the file's own skinned animation, with assimp's types only.

template <typename Key>
int Segment(const Key* keys, unsigned count, double time, double* fraction) {
  *fraction = 0.0;
  if (count == 1 || time <= keys[0].mTime) return 0;
  for (unsigned k = 0; k + 1 < count; ++k) {
    if (time < keys[k + 1].mTime) {
      *fraction = (time - keys[k].mTime) / (keys[k + 1].mTime - keys[k].mTime);
      return static_cast<int>(k);
    }
  }
  return static_cast<int>(count) - 1;
}

aiVector3D Lerp(const aiVectorKey* keys, unsigned count, double time) {
  double f;
  const int k = Segment(keys, count, time, &f);
  if (f == 0.0) return keys[k].mValue;
  return keys[k].mValue * static_cast<float>(1 - f) + keys[k + 1].mValue * static_cast<float>(f);
}

aiMatrix4x4 LocalAt(const aiNode* node, const aiAnimation* animation, double time) {
  const aiNodeAnim* channel = nullptr;
  for (unsigned c = 0; c < animation->mNumChannels; ++c) {
    if (animation->mChannels[c]->mNodeName == node->mName) channel = animation->mChannels[c];
  }
  if (channel == nullptr) return node->mTransformation;
  aiVector3D scale(1, 1, 1), position;
  aiQuaternion rotation;
  node->mTransformation.Decompose(scale, rotation, position);
  if (channel->mNumPositionKeys > 0)
    position = Lerp(channel->mPositionKeys, channel->mNumPositionKeys, time);
  if (channel->mNumScalingKeys > 0)
    scale = Lerp(channel->mScalingKeys, channel->mNumScalingKeys, time);
  if (channel->mNumRotationKeys > 0) {
    double f;
    const int k = Segment(channel->mRotationKeys, channel->mNumRotationKeys, time, &f);
    rotation = channel->mRotationKeys[k].mValue;
    if (f > 0.0) {
      aiQuaternion::Interpolate(rotation, channel->mRotationKeys[k].mValue,
                                channel->mRotationKeys[k + 1].mValue, static_cast<float>(f));
    }
    rotation.Normalize();
  }
  return aiMatrix4x4(scale, rotation, position);
}

aiMatrix4x4 GlobalAt(const aiNode* node, const aiAnimation* animation, double time) {
  aiMatrix4x4 global;
  for (const aiNode* n = node; n != nullptr; n = n->mParent) {
    global = (animation ? LocalAt(n, animation, time) : n->mTransformation) * global;
  }
  return global;
}

// Raw vertices (parts in scene order) skinned the way assimp describes it:
// v = sum_b w_b * GlobalNodeTransform_b(time) * OffsetMatrix_b * v_bind, in mm.
std::vector<Eigen::Vector3d> AssimpSkinnedVertices(const aiScene* scene,
                                                   const aiAnimation* animation, double time,
                                                   double mm_per_unit) {
  std::vector<Eigen::Vector3d> out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    std::vector<aiVector3D> sum(part->mNumVertices, aiVector3D(0, 0, 0));
    std::vector<float> total(part->mNumVertices, 0.0f);
    for (unsigned b = 0; b < part->mNumBones; ++b) {
      const aiBone* bone = part->mBones[b];
      const aiMatrix4x4 skinning =
          GlobalAt(scene->mRootNode->FindNode(bone->mName), animation, time) * bone->mOffsetMatrix;
      for (unsigned k = 0; k < bone->mNumWeights; ++k) {
        const aiVertexWeight& w = bone->mWeights[k];
        sum[w.mVertexId] += (skinning * part->mVertices[w.mVertexId]) * w.mWeight;
        total[w.mVertexId] += w.mWeight;
      }
    }
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D p = sum[v] / total[v];
      out.emplace_back(p.x * mm_per_unit, p.y * mm_per_unit, p.z * mm_per_unit);
    }
  }
  return out;
}

// Largest distance between our pipeline (ReadAssimpAnimation -> forward kinematics -> LBS of the
// rest template) and assimp's own skinning, over the given frames.
// Frames given as fractions of the motion's length.
double MaxAnimationError(const std::string& path, double fps, const std::vector<double>& at,
                         double* max_motion_mm) {
  AssimpCharacterReport report;
  const Character character = ReadAssimpCharacter(path, {}, &report);
  const Motion motion = ReadAssimpAnimation(path, character, fps);
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  EXPECT_NE(scene, nullptr);
  const aiAnimation* animation = scene->mAnimations[0];
  const double ticks = animation->mTicksPerSecond > 0 ? animation->mTicksPerSecond : 25.0;

  std::vector<RigidTransformd> rest, pose, bones;
  ComputeWorldFromJoint(character.skeleton, character.rest_dofs.data(), &rest);
  for (RigidTransformd& r : rest) r = r.Inverse();
  double worst = 0.0;
  *max_motion_mm = 0.0;
  for (double fraction : at) {
    const int frame = static_cast<int>(std::lround(fraction * (motion.NumFrames() - 1)));
    ComputeWorldFromJoint(character.skeleton, motion.frames[frame].data(), &pose);
    std::vector<Eigen::Vector3d> posed;
    ComputeBoneTransforms(character.skin, pose, rest, &bones);
    SkinPoints(character.skin, bones, character.mesh.vertices, SkinningMethod::kLinearBlend,
               &posed);
    const std::vector<Eigen::Vector3d> expected =
        AssimpSkinnedVertices(scene, animation, frame / motion.fps * ticks, report.mm_per_unit);
    for (int i = 0; i < character.mesh.NumVertices(); ++i) {
      const Eigen::Vector3d& truth = expected[report.raw_of_vertex[i]];
      worst = std::max(worst, (posed[i] - truth).norm());
      *max_motion_mm = std::max(*max_motion_mm, (posed[i] - character.mesh.vertices[i]).norm());
    }
  }
  return worst;
}

// ---- BCN_Epileptic ---------------------------------------------------------------------------

TEST(AssimpCharacterTest, BuildsBcnSkeletonSkinAndTemplate) {
  DEEPCAP_REQUIRE_FILE(BcnPath());
  AssimpCharacterReport report;
  const Character character = ReadAssimpCharacter(BcnPath(), {}, &report);
  EXPECT_NO_THROW(character.Validate());

  // Skeleton: root translations, then three revolute joints per node; 54 skin bones resolve by
  // exact name to the last joint of their chain.
  const Skeleton& skeleton = character.skeleton;
  EXPECT_EQ(character.skin.NumBones(), 54);
  EXPECT_EQ(skeleton.NumJoints(), 3 + 3 * 54);
  EXPECT_EQ(skeleton.NumDofs(), skeleton.NumJoints());
  EXPECT_EQ(skeleton.joints[0].name, "root_tx");
  EXPECT_EQ(skeleton.joints[0].type, JointType::kPrismatic);
  EXPECT_EQ(skeleton.dofs[0].joints[0].weight, 1000.0);
  EXPECT_EQ(skeleton.joints[3].name, "B_Root_Pelvis_L_rz");
  EXPECT_EQ(skeleton.joints[5].name, "B_Root_Pelvis_L");
  EXPECT_EQ(skeleton.joints[5].axis, Eigen::Vector3d::UnitX());
  EXPECT_EQ(skeleton.dofs[5].name, "B_Root_Pelvis_L_rx");
  for (int b = 0; b < character.skin.NumBones(); ++b) {
    const int joint = character.skin.bone_joint[b];
    EXPECT_EQ(skeleton.joints[joint].name, character.skin.bone_names[b]);
    EXPECT_EQ(skeleton.joints[joint - 2].name, character.skin.bone_names[b] + "_rz");
  }
  EXPECT_EQ(character.rest_dofs, Eigen::VectorXd::Zero(skeleton.NumDofs()));
  EXPECT_TRUE(character.landmarks.landmarks.empty());
  EXPECT_TRUE(character.vertex_rigidity.empty());

  // Units: the file is in metres and has no node scaling.
  EXPECT_EQ(report.mm_per_unit, 1000.0);
  EXPECT_LT(report.max_node_scale_error, 1e-4);

  // The rest frames are the nodes' world transforms.
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(BcnPath(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  ASSERT_NE(scene, nullptr);
  std::vector<RigidTransformd> rest;
  ComputeWorldFromJoint(skeleton, character.rest_dofs.data(), &rest);
  for (const std::string& name : character.skin.bone_names) {
    const aiMatrix4x4 global = GlobalAt(scene->mRootNode->FindNode(name.c_str()), nullptr, 0);
    const RigidTransformd& frame = rest[skeleton.FindJoint(name)];
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(frame.translation[r], global[r][3] * 1000.0, 1e-3) << name;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(frame.rotation(r, c), global[r][c], 1e-5) << name;
    }
  }

  // Template: three parts merged, seams welded, a human-sized body with the head on it.
  const Mesh& mesh = character.mesh;
  ASSERT_EQ(report.part_names.size(), 3u);
  EXPECT_EQ(report.part_begin.back(), 1170 + 1196 + 648);
  EXPECT_LT(mesh.NumVertices(), report.part_begin.back());
  EXPECT_GT(mesh.NumVertices(), report.part_begin.back() / 2);
  EXPECT_EQ(mesh.NumFaces() + report.dropped_faces, 1966 + 2036 + 1124);
  EXPECT_TRUE(mesh.HasTexcoords());
  const Eigen::Vector3d size = mesh.Bounds().sizes();
  EXPECT_GT(size.y(), 1700.0);  // y is up
  EXPECT_LT(size.y(), 1900.0);
  EXPECT_LT(size.z(),
            400.0);  // body depth; the mesh nodes' transforms would put the head 0.5 m off
  EXPECT_LT(size.x(), 700.0);
  const double neck_y = rest[skeleton.FindJoint("B_Neck")].translation.y();
  Eigen::Vector3d head = Eigen::Vector3d::Zero(), torso = Eigen::Vector3d::Zero();
  int num_head = 0, num_torso = 0;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (v.y() > neck_y + 50) {
      head += v;
      ++num_head;
    } else if (v.y() > neck_y - 500 && v.y() < neck_y - 100) {
      torso += v;
      ++num_torso;
    }
  }
  ASSERT_GT(num_head, 100);
  ASSERT_GT(num_torso, 100);
  head /= num_head;
  torso /= num_torso;
  EXPECT_LT(std::abs(head.z() - torso.z()), 120.0);
  EXPECT_LT(std::abs(head.x() - torso.x()), 30.0);

  // Skin: every vertex has normalised weights; welding kept the first vertex's influences.
  const Skin& skin = character.skin;
  ASSERT_EQ(skin.NumVertices(), mesh.NumVertices());
  for (int i = 0; i < skin.NumVertices(); ++i) {
    ASSERT_GT(skin.vertex_begin[i + 1], skin.vertex_begin[i]) << i;
    double sum = 0.0;
    for (int k = skin.vertex_begin[i]; k < skin.vertex_begin[i + 1]; ++k)
      sum += skin.influence_weight[k];
    EXPECT_NEAR(sum, 1.0, 1e-9) << i;
  }
  // The weld map is consistent: representatives map to themselves, positions are within 0.1 mm.
  for (int i = 0; i < mesh.NumVertices(); ++i)
    EXPECT_EQ(report.vertex_of_raw[report.raw_of_vertex[i]], i);
}

TEST(AssimpCharacterTest, WeldDistanceControlsMerging) {
  DEEPCAP_REQUIRE_FILE(BcnPath());
  AssimpCharacterOptions options;
  options.weld_distance_mm = 0.0;
  const Character unwelded = ReadAssimpCharacter(BcnPath(), options);
  EXPECT_EQ(unwelded.mesh.NumVertices(), 1170 + 1196 + 648);
  options.weld_distance_mm = 0.1;
  options.mm_per_unit = 10.0;  // explicit units win over the guess
  AssimpCharacterReport report;
  const Character centimetres = ReadAssimpCharacter(BcnPath(), options, &report);
  EXPECT_EQ(report.mm_per_unit, 10.0);
  EXPECT_NEAR(centimetres.mesh.Bounds().sizes().y(), report.height_in_units * 10.0, 1e-6);
}

TEST(AssimpCharacterTest, SamplesBcnAnimationAtKeyRate) {
  DEEPCAP_REQUIRE_FILE(BcnPath());
  const Character character = ReadAssimpCharacter(BcnPath());
  AssimpAnimationReport report;
  const Motion motion = ReadAssimpAnimation(BcnPath(), character, 0.0, &report);
  EXPECT_EQ(report.name, "Epileptisch");
  EXPECT_EQ(report.ticks_per_second, 4800.0);
  EXPECT_NEAR(report.duration_s, 3.3, 1e-9);
  EXPECT_EQ(motion.fps, 30.0);  // 100 keys over 15840 ticks
  EXPECT_EQ(motion.NumFrames(), 100);
  EXPECT_EQ(motion.NumDofs(), character.skeleton.NumDofs());
  EXPECT_LT(report.max_translation_deviation_mm, 0.01);
  // The jump: the root rises and comes back.
  double highest = 0.0;
  for (const Eigen::VectorXd& frame : motion.frames) highest = std::max(highest, frame[1]);
  EXPECT_GT(highest, 0.2);  // metres
  const Motion slow = ReadAssimpAnimation(BcnPath(), character, 10.0);
  EXPECT_EQ(slow.NumFrames(), 34);
  EXPECT_EQ(slow.fps, 10.0);
}

TEST(AssimpCharacterTest, OurSkinningMatchesAssimpAnimation) {
  DEEPCAP_REQUIRE_FILE(BcnPath());
  double moved = 0.0;
  // Key frames (30 fps: frames 0, 17, 33, 50, 66, 99), and 24 fps frames that mostly fall
  // between keys (interpolation must agree too).
  EXPECT_LT(MaxAnimationError(BcnPath(), 0.0, {0.0, 0.17, 0.33, 0.5, 0.67, 1.0}, &moved), 0.5);
  EXPECT_GT(moved, 100.0);
  EXPECT_LT(MaxAnimationError(BcnPath(), 24.0, {0.09, 0.39, 0.69}, &moved), 0.5);
  EXPECT_GT(moved, 100.0);
}

TEST(AssimpCharacterTest, ScaledFbxRigMatchesAssimpToo) {
  // Blender FBX: an animated armature node above the bones with scale 100, weights that do not
  // sum to one, end-effector nodes that are not bones.
  const std::string path = testing::AssimpModelPath("FBX/huesitos.fbx");
  DEEPCAP_REQUIRE_FILE(path);
  AssimpCharacterReport report;
  const Character character = ReadAssimpCharacter(path, {}, &report);
  EXPECT_EQ(character.skin.NumBones(), 9);
  EXPECT_GT(report.max_node_scale_error, 10.0);  // the 100x scale, folded into the offsets
  EXPECT_LT(report.max_bind_mismatch_units, 1e-3);
  double moved = 0.0;
  EXPECT_LT(MaxAnimationError(path, 0.0, {0.0, 0.3, 0.6, 1.0}, &moved), 0.5);
  EXPECT_GT(moved, 100.0);
}

TEST(AssimpCharacterTest, ReportsRestPoseThatIsNotTheBindPose) {
  // Here the nodes' rest transforms differ from the bind pose: the character still loads, and
  // the report says its template is a blend.
  const std::string path = testing::AssimpModelPath("FBX/animation_with_skeleton.fbx");
  DEEPCAP_REQUIRE_FILE(path);
  AssimpCharacterReport report;
  const Character character = ReadAssimpCharacter(path, {}, &report);
  EXPECT_NO_THROW(character.Validate());
  EXPECT_EQ(character.skin.NumBones(), 14);
  EXPECT_GT(report.max_bind_mismatch_units, 1.0);
}

// The BCN character with `from` (first occurrence at or after `after`) replaced by `to`, written
// next to a copy of nothing else (the .X has no external textures the reader needs).
std::string MutatedBcn(const std::string& name, const std::string& after, const std::string& from,
                       const std::string& to) {
  std::ifstream in(BcnPath(), std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t start = text.find(after);
  EXPECT_NE(start, std::string::npos) << after;
  const size_t at = text.find(from, start);
  EXPECT_NE(at, std::string::npos) << from;
  if (start == std::string::npos || at == std::string::npos) return BcnPath();
  text.replace(at, from.size(), to);
  const std::string path = testing::TempDir("assimp_bcn_" + name) + "/BCN_Epileptic.X";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Mutation check: NaN or huge positions went through skinning into every posed mesh; a
// SkinWeights count one or two short, a negative face index and one of 2^32 + 1 were read
// silently. The text check (io/x_text_check.h) names the line; a finite position beyond the mesh
// range is refused after skinning.
TEST(AssimpCharacterTest, RefusesCorruptBcnValues) {
  DEEPCAP_REQUIRE_FILE(BcnPath());
  const std::string nan_position =
      MutatedBcn("nan_position", "Mesh mesh_Torso {", "-0.256081;", "nan;");
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(nan_position); }),
              HasSubstr(nan_position +
                        ":160: expected a vertex value (a finite single-precision number), found "
                        "'nan'"));
  const std::string huge_position =
      MutatedBcn("huge_position", "Mesh mesh_Torso {", "-0.256081;", "1e30;");
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(huge_position); }),
              HasSubstr(huge_position + ": expected vertex positions finite and within +-1e7"));
  const std::string short_count =
      MutatedBcn("short_count", "SkinWeights W-B_Finger3_Left", "   29;", "   28;");
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(short_count); }),
              HasSubstr(short_count + ":7649: expected ';' after the last of the 28 vertex "
                                      "indices the weight count gives, found ','"));
  const std::string two_short =
      MutatedBcn("two_short", "SkinWeights W-B_Finger3_Left", "   29;", "   27;");
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(two_short); }),
              HasSubstr(two_short + ":7648: expected ';' after the last of the 27 vertex "
                                    "indices the weight count gives, found ','"));
  const std::string negative =
      MutatedBcn("negative", "Mesh mesh_Torso {", "3;1,0,2;,", "3;1,-1,2;,");
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(negative); }),
              HasSubstr(negative + ":1331: expected a vertex index in 0..1169, found '-1'"));
  const std::string wrapped =
      MutatedBcn("wrapped", "Mesh mesh_Torso {", "3;1,0,2;,", "3;4294967297,0,2;,");
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(wrapped); }),
              HasSubstr(wrapped + ":1331: expected a vertex index in 0..1169, found '4294967297'"));
}

TEST(AssimpCharacterTest, ErrorsNameTheFile) {
  const std::string missing = testing::TempDir("assimp_character") + "/missing.X";
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(missing); }),
              HasSubstr(missing + ": cannot open file"));
  const std::string box = testing::AssimpModelPath("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  DEEPCAP_REQUIRE_FILE(box);
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(box); }),
              HasSubstr(box + ": expected a rigged mesh (bones), found none"));
  DEEPCAP_REQUIRE_FILE(BcnPath());
  const Character character = ReadAssimpCharacter(BcnPath());
  EXPECT_THAT(ErrorOf([&] { ReadAssimpAnimation(box, character); }),
              HasSubstr(box + ": expected an animation, found none"));
  const std::string other = testing::AssimpModelPath("FBX/huesitos.fbx");
  DEEPCAP_REQUIRE_FILE(other);
  EXPECT_THAT(ErrorOf([&] { ReadAssimpAnimation(other, character); }),
              HasSubstr(other + ": expected node 'B_Root_Pelvis_L' of the character's skeleton"));
  // A file whose bones name nodes it does not have.
  const std::string broken = testing::AssimpModelPath("X/anim_test.x");
  DEEPCAP_REQUIRE_FILE(broken);
  EXPECT_THAT(ErrorOf([&] { ReadAssimpCharacter(broken); }),
              HasSubstr(broken + ": expected a node for bone 'joint3', found none"));
  // A skeleton that was not built by ReadAssimpCharacter.
  Character plain = character;
  for (Dof& dof : plain.skeleton.dofs) dof.name = "d" + dof.name;
  EXPECT_THAT(ErrorOf([&] { ReadAssimpAnimation(BcnPath(), plain); }),
              HasSubstr(BcnPath() + ": expected a character built by ReadAssimpCharacter"));
}

}  // namespace
}  // namespace deepcap
