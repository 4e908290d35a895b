#include "solve/mvbl_init.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.h"
#include "core/rotation.h"
#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "layers/deformation_layer.h"
#include "model/kinematics.h"
#include "posed_joints.h"
#include "test_data.h"

namespace deepcap {
namespace {

Character LoadBcn() { return LoadCharacter(testing::AssimpModelPath("X/BCN_Epileptic.X")); }

// A pose near the rest pose: every DOF moved by up to `spread`.
Eigen::VectorXd RandomPose(const Character& character, double spread, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-spread, spread);
  Eigen::VectorXd dofs = character.rest_dofs;
  for (int d = 0; d < dofs.size(); ++d) dofs[d] += u(*rng);
  return dofs;
}

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized();
  return AxisAngleToRotationMatrix<double>(
      axis * std::uniform_real_distribution<double>(-M_PI, M_PI)(*rng));
}

void ExpectFoldsRotations(const Character& character, int trials) {
  const Skeleton& skeleton = character.skeleton;
  const std::vector<int> chain = RootChainDofs(skeleton);
  std::mt19937 rng(11);
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd dofs = RandomPose(character, 0.3, &rng);
    const RigidTransformd world_from_model(RandomRotation(&rng), Eigen::Vector3d(120, -40, 900));
    Eigen::VectorXd folded = dofs;
    Eigen::Vector3d t;
    ASSERT_TRUE(FoldWorldFromModelIntoDofs(skeleton, world_from_model, &folded, &t)) << trial;
    const std::vector<Eigen::Vector3d> expected = testing::PosedJoints(skeleton, dofs);
    const std::vector<Eigen::Vector3d> actual = testing::PosedJoints(skeleton, folded);
    // Every joint the body hangs from the chain's end sits where the prediction puts it.
    int compared = 0;
    for (size_t j = 0; j < expected.size(); ++j) {
      const bool on_chain = std::find_if(chain.begin(), chain.end(), [&](int d) {
                              for (const DofJoint& dj : skeleton.dofs[d].joints)
                                if (dj.joint == static_cast<int>(j)) return true;
                              return false;
                            }) != chain.end();
      if (on_chain) continue;
      EXPECT_LT((actual[j] + t - world_from_model * expected[j]).norm(), 1e-6)
          << "trial " << trial << " joint " << skeleton.joints[j].name;
      ++compared;
    }
    EXPECT_GT(compared, 20);
    // Only the chain's DOFs change.
    for (int d = 0; d < dofs.size(); ++d)
      if (std::find(chain.begin(), chain.end(), d) == chain.end())
        EXPECT_EQ(folded[d], dofs[d]) << "dof " << d;
  }
}

TEST(FoldWorldFromModelIntoDofs, PlacesEveryJointAsThePredictionOnBcn) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  ExpectFoldsRotations(LoadBcn(), 20);
}

TEST(FoldWorldFromModelIntoDofs, PlacesEveryJointAsThePredictionOnDdc) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  ExpectFoldsRotations(LoadCharacter(testing::DdcPath("ddc.character")), 20);
}

TEST(FoldWorldFromModelIntoDofs, IdentityKeepsTheDofs) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  const Character character = LoadBcn();
  std::mt19937 rng(3);
  const Eigen::VectorXd dofs = RandomPose(character, 0.3, &rng);
  Eigen::VectorXd folded = dofs;
  Eigen::Vector3d t;
  const RigidTransformd world_from_model(Eigen::Matrix3d::Identity(), Eigen::Vector3d(5, 6, 7));
  ASSERT_TRUE(FoldWorldFromModelIntoDofs(character.skeleton, world_from_model, &folded, &t));
  EXPECT_LT((folded - dofs).norm(), 1e-9);
  EXPECT_LT((t - Eigen::Vector3d(5, 6, 7)).norm(), 1e-9);
}

struct GraphScene {
  Character character;
  EmbeddedGraph graph;
};

GraphScene LoadDdcGraph() {
  Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  EmbeddedGraph graph =
      BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadObj(testing::DdcPath("ddc_graph.obj")),
                                      character.vertex_rigidity, LandmarkRestPositions(character));
  return {std::move(character), std::move(graph)};
}

// The posed surface (world, mm) of A, T at a pose, moved by t.
std::vector<Eigen::Vector3d> Surface(const GraphScene& scene, const Eigen::VectorXd& dofs,
                                     const Eigen::Vector3d& t, const std::vector<double>& euler,
                                     const std::vector<double>& translation) {
  const DeformationLayer layer(scene.character, scene.graph);
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(scene.character.skeleton, dofs.data(), &world_from_joint);
  DeformationOutput<double> out;
  layer.Evaluate(world_from_joint, euler.data(), translation.data(), nullptr, false, &out);
  for (Eigen::Vector3d& v : out.vertices) v += t;
  return out.vertices;
}

double RmsDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).squaredNorm();
  return std::sqrt(sum / a.size());
}

TEST(FitNodeDeformation, RecoversAGlobalRigidDeformationExactly) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const GraphScene scene = LoadDdcGraph();
  std::mt19937 rng(5);
  const Eigen::VectorXd dofs = RandomPose(scene.character, 0.2, &rng);
  const Eigen::Vector3d t(30, 0, -50);
  // One rotation and offset for every node: the template moves rigidly, y = R x + c.
  const Eigen::Vector3d euler(0.1, -0.05, 0.2), c(10, -5, 8);
  const Eigen::Matrix3d r = EulerZYXToRotationMatrix(euler.data());
  const int num_nodes = scene.graph.NumNodes();
  std::vector<double> a(3 * num_nodes), tr(3 * num_nodes);
  for (int k = 0; k < num_nodes; ++k) {
    const Eigen::Vector3d& g = scene.graph.node_position[k];
    const Eigen::Vector3d tk = c - g + r * g;
    for (int i = 0; i < 3; ++i) a[3 * k + i] = euler[i], tr[3 * k + i] = tk[i];
  }
  std::vector<double> fitted_a, fitted_t;
  FitNodeDeformation(scene.character, scene.graph, dofs, t, Surface(scene, dofs, t, a, tr),
                     &fitted_a, &fitted_t);
  for (int i = 0; i < 3 * num_nodes; ++i) {
    ASSERT_NEAR(fitted_a[i], a[i], 1e-7) << i;
    ASSERT_NEAR(fitted_t[i], tr[i], 1e-5) << i;
  }
}

TEST(FitNodeDeformation, ReproducesASmoothDeformation) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const GraphScene scene = LoadDdcGraph();
  std::mt19937 rng(9);
  const Eigen::VectorXd dofs = RandomPose(scene.character, 0.2, &rng);
  const Eigen::Vector3d t(0, 10, 0);
  // A smooth field: node offsets and twists vary slowly with their rest position.
  const int num_nodes = scene.graph.NumNodes();
  std::vector<double> a(3 * num_nodes), tr(3 * num_nodes), zero(3 * num_nodes, 0.0);
  for (int k = 0; k < num_nodes; ++k) {
    const Eigen::Vector3d& g = scene.graph.node_position[k];
    for (int i = 0; i < 3; ++i) {
      a[3 * k + i] = 0.1 * std::sin(g[(i + 1) % 3] / 300.0);
      tr[3 * k + i] = 20.0 * std::cos(g[(i + 2) % 3] / 250.0 + i);
    }
  }
  const std::vector<Eigen::Vector3d> target = Surface(scene, dofs, t, a, tr);
  const std::vector<Eigen::Vector3d> undeformed = Surface(scene, dofs, t, zero, zero);
  std::vector<double> fitted_a, fitted_t;
  FitNodeDeformation(scene.character, scene.graph, dofs, t, target, &fitted_a, &fitted_t);
  const double before = RmsDistance(undeformed, target);
  const double after = RmsDistance(Surface(scene, dofs, t, fitted_a, fitted_t), target);
  RecordProperty("rms_mm", std::to_string(before) + " -> " + std::to_string(after));
  EXPECT_GT(before, 10.0);
  EXPECT_LT(after, 0.1 * before);
  // The undeformed surface gives no deformation.
  FitNodeDeformation(scene.character, scene.graph, dofs, t, undeformed, &fitted_a, &fitted_t);
  for (int i = 0; i < 3 * num_nodes; ++i) {
    ASSERT_NEAR(fitted_a[i], 0.0, 1e-8) << i;
    ASSERT_NEAR(fitted_t[i], 0.0, 1e-6) << i;
  }
}

TEST(ReadMvblStarts, ReadsAnInferPredictionIntoTheWorldFrame) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const GraphScene scene = LoadDdcGraph();
  const Character& character = scene.character;
  std::mt19937 rng(21);
  const std::string dir = testing::TempDir("mvbl_init_infer");
  // An infer-like prediction: FK in the input camera's model frame, W and t in the report.
  const Eigen::Matrix3d w = RandomRotation(&rng);
  Motion motion;
  MeshSequence meshes;
  nlohmann::json frames;
  std::vector<Eigen::Vector3d> translations;
  const int num_nodes = scene.graph.NumNodes();
  const std::vector<double> zero(3 * num_nodes, 0.0);
  for (int frame : {4, 5}) {
    const Eigen::VectorXd dofs = RandomPose(character, 0.2, &rng);
    const Eigen::Vector3d t(frame * 10.0, 50, 2000);
    std::vector<Eigen::Vector3d> surface =
        Surface(scene, dofs, Eigen::Vector3d::Zero(), zero, zero);
    for (Eigen::Vector3d& v : surface) v = w * v + t;
    motion.frame_ids.push_back(frame);
    motion.frames.push_back(dofs);
    meshes.frame_ids.push_back(frame);
    meshes.frames.push_back(surface);
    frames[std::to_string(frame)] = {{"translation", {t.x(), t.y(), t.z()}}};
  }
  WriteSkeletoolMotion(dir + "/motion.motion", motion);
  WriteSkeletoolMeshes(dir + "/meshes.meshes", meshes);
  nlohmann::json report = {{"format", "deepcap infer v1"}, {"frames", frames}};
  report["world_from_model_rotation"] = {
      {w(0, 0), w(0, 1), w(0, 2)}, {w(1, 0), w(1, 1), w(1, 2)}, {w(2, 0), w(2, 1), w(2, 2)}};
  std::ofstream(dir + "/report.json") << report.dump();

  const MvblStarts starts = ReadMvblStarts(dir, character, &scene.graph);
  EXPECT_EQ(starts.kind, "infer");
  ASSERT_EQ(starts.frames.size(), 2u);
  for (size_t f = 0; f < 2; ++f) {
    const MvblFrameResult& start = starts.frames.at(motion.frame_ids[f]);
    // The start's own surface (MVBL's parameterisation, no world_from_model) is the prediction.
    const std::vector<Eigen::Vector3d> surface =
        Surface(scene, start.dofs, start.translation, start.node_euler, start.node_translation);
    EXPECT_LT(RmsDistance(surface, meshes.frames[f]), 1e-3) << "frame " << motion.frame_ids[f];
  }
  // Without meshes.meshes the starts cannot be read, with a graph: the file is named.
  std::filesystem::remove(dir + "/meshes.meshes");
  try {
    ReadMvblStarts(dir, character, &scene.graph);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("meshes.meshes"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadMvblStarts(dir, character, nullptr).frames.size(), 2u);
}

}  // namespace
}  // namespace deepcap
