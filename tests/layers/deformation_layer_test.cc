#include "layers/deformation_layer.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/skeletool_motion.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

// The DDC character with the graph built from its graph mesh, loaded once for all tests.
class DdcDeformationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(testing::DdcPath("ddc.character"))) return;
    character_ = std::make_unique<Character>(LoadCharacter(testing::DdcPath("ddc.character")));
    graph_ = std::make_unique<EmbeddedGraph>(BuildEmbeddedGraphFromGraphMesh(
        character_->mesh, ReadObj(testing::DdcPath("ddc_graph.obj")), character_->vertex_rigidity,
        LandmarkRestPositions(*character_)));
    motion_ = std::make_unique<Motion>(ReadSkeletoolMotion(
        testing::DdcPath("skeletoolToGTPose/poseAngles.motion"), character_->skeleton.NumDofs()));
  }
  void SetUp() override {
    if (!character_) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  }
  std::vector<RigidTransformd> Pose(const Eigen::VectorXd& dofs) const {
    std::vector<RigidTransformd> world_from_joint;
    ComputeWorldFromJoint(character_->skeleton, dofs.data(), &world_from_joint);
    return world_from_joint;
  }

  static std::unique_ptr<Character> character_;
  static std::unique_ptr<EmbeddedGraph> graph_;
  static std::unique_ptr<Motion> motion_;
};

std::unique_ptr<Character> DdcDeformationTest::character_;
std::unique_ptr<EmbeddedGraph> DdcDeformationTest::graph_;
std::unique_ptr<Motion> DdcDeformationTest::motion_;

TEST_F(DdcDeformationTest, RestPoseWithoutDeformationIsTheTemplate) {
  const DeformationLayer layer(*character_, *graph_);
  DeformationOutput<double> out;
  layer.Evaluate(Pose(character_->rest_dofs), nullptr, nullptr, nullptr, false, &out);
  for (int i = 0; i < layer.NumVertices(); ++i)
    ASSERT_LT((out.vertices[i] - character_->mesh.vertices[i]).norm(), 1e-8) << i;
  for (int m = 0; m < character_->landmarks.Size(); ++m)
    EXPECT_LT((out.landmarks[m] - layer.rest_landmarks()[m]).norm(), 1e-8);
}

TEST_F(DdcDeformationTest, ZeroDeformationIsPlainNodeSkinning) {
  const DeformationLayer layer(*character_, *graph_);
  const std::vector<RigidTransformd> pose = Pose(motion_->frames[321]);
  DeformationOutput<double> out;
  const std::vector<double> zeros(3 * graph_->NumNodes(), 0.0);
  layer.Evaluate(pose, zeros.data(), zeros.data(), nullptr, false, &out);
  // Reference written from the equations with the skinning primitives only.
  std::vector<RigidTransformd> bones;
  std::vector<DualQuaternion<double>> dqs;
  ComputeBoneTransforms(character_->skin, pose, layer.rest_joint_from_world(), &bones);
  ComputeBoneDualQuaternions(bones, &dqs);
  for (int i = 0; i < layer.NumVertices(); i += 7) {
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    for (int e = graph_->vertex_begin[i]; e < graph_->vertex_begin[i + 1]; ++e) {
      const RigidTransformd node =
          BlendDualQuaternions(character_->skin, graph_->node_vertex[graph_->vertex_node[e]], dqs);
      expected += graph_->vertex_weight[e] * (node * character_->mesh.vertices[i]);
    }
    ASSERT_LT((out.vertices[i] - expected).norm(), 1e-9) << i;
  }
}

TEST_F(DdcDeformationTest, TheSameRigidMotionOnAllNodesMovesTheMeshRigidly) {
  const DeformationLayer layer(*character_, *graph_);
  const Eigen::Vector3d euler(0.3, -0.5, 0.8), t(12, -40, 7);
  const Eigen::Matrix3d r = EulerZYXToRotationMatrix(euler.data());
  std::vector<double> a, tr;
  for (int k = 0; k < graph_->NumNodes(); ++k) {
    const Eigen::Vector3d g = graph_->node_position[k];
    const Eigen::Vector3d tk = t + r * g - g;  // R(x - G) + G + T_k = R x + t
    for (int c = 0; c < 3; ++c) {
      a.push_back(euler[c]);
      tr.push_back(tk[c]);
    }
  }
  DeformationOutput<double> out;
  layer.Evaluate(Pose(character_->rest_dofs), a.data(), tr.data(), nullptr, true, &out);
  const std::vector<Eigen::Vector3d> rest_normals = character_->mesh.VertexNormals();
  for (int i = 0; i < layer.NumVertices(); ++i) {
    ASSERT_LT((out.vertices[i] - (r * character_->mesh.vertices[i] + t)).norm(), 1e-8) << i;
    ASSERT_LT((out.normals[i] - r * rest_normals[i]).norm(), 1e-8) << i;
  }
  for (int m = 0; m < character_->landmarks.Size(); ++m)
    EXPECT_LT((out.landmarks[m] - (r * layer.rest_landmarks()[m] + t)).norm(), 1e-8);
}

TEST_F(DdcDeformationTest, GlobalTransformIsAppliedLast) {
  const DeformationLayer layer(*character_, *graph_);
  const std::vector<RigidTransformd> pose = Pose(motion_->frames[100]);
  DeformationOutput<double> plain, moved;
  layer.Evaluate(pose, nullptr, nullptr, nullptr, false, &plain);
  const RigidTransformd world_from_model(RotationY(0.4), Eigen::Vector3d(100, 0, -50));
  layer.Evaluate(pose, nullptr, nullptr, &world_from_model, false, &moved);
  for (int i = 0; i < layer.NumVertices(); i += 11)
    ASSERT_LT((moved.vertices[i] - world_from_model * plain.vertices[i]).norm(), 1e-8);
}

// Skinning stretches the creases of deeply bent joints (the capture has lunges with 90 degree
// knees), so the bound is on the distribution: in every sampled frame at least 90% of the edges
// stay within 20% of their rest length and the median change is under 5%.
TEST_F(DdcDeformationTest, CapturedPosesKeepEdgeLengthsWithinTwentyPercent) {
  const DeformationLayer layer(*character_, *graph_);
  DeformationOutput<double> out;
  for (int f = 0; f < motion_->NumFrames(); f += 50) {
    layer.Evaluate(Pose(motion_->frames[f]), nullptr, nullptr, nullptr, false, &out);
    std::vector<double> change;
    for (const Eigen::Vector3i& face : character_->mesh.faces) {
      for (int c = 0; c < 3; ++c) {
        const int a = face[c], b = face[(c + 1) % 3];
        const double rest = (character_->mesh.vertices[a] - character_->mesh.vertices[b]).norm();
        change.push_back(std::abs((out.vertices[a] - out.vertices[b]).norm() / rest - 1.0));
      }
    }
    std::sort(change.begin(), change.end());
    EXPECT_LT(change[change.size() * 9 / 10], 0.2) << "frame " << f;
    EXPECT_LT(change[change.size() / 2], 0.05) << "frame " << f;
  }
}

TEST_F(DdcDeformationTest, JetDerivativesMatchFiniteDifferences) {
  const DeformationLayer layer(*character_, *graph_);
  using Jet = ceres::Jet<double, 6>;
  std::mt19937 rng(17);
  std::normal_distribution<double> noise;
  const int K = graph_->NumNodes();
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd dofs = motion_->frames[trial * 150];
    std::vector<double> a(3 * K), t(3 * K);
    for (double& v : a) v = 0.05 * noise(rng);
    for (double& v : t) v = 5.0 * noise(rng);
    // Seeds: two DOFs, two A entries and two T entries of one node.
    std::uniform_int_distribution<int> pick_dof(6, character_->skeleton.NumDofs() - 1),
        pick_node(0, K - 1);
    const int d0 = pick_dof(rng), d1 = 3 /* root rotation */, node = pick_node(rng);
    const int params[6] = {d0, d1, 3 * node, 3 * node + 2, 3 * node + 1, 3 * node + 2};
    std::vector<Jet> jdofs(dofs.data(), dofs.data() + dofs.size()), ja(a.begin(), a.end()),
        jt(t.begin(), t.end());
    jdofs[d0].v[0] = 1;
    jdofs[d1].v[1] = 1;
    ja[params[2]].v[2] = 1;
    ja[params[3]].v[3] = 1;
    jt[params[4]].v[4] = 1;
    jt[params[5]].v[5] = 1;
    std::vector<RigidTransform<Jet>> pose;
    ComputeWorldFromJoint(character_->skeleton, jdofs.data(), &pose);
    DeformationOutput<Jet> jet_out;
    layer.Evaluate(pose, ja.data(), jt.data(), nullptr, false, &jet_out);
    // Vertices the node moves, plus a few landmarks.
    std::vector<int> vertices;
    for (int i = 0; i < layer.NumVertices() && vertices.size() < 20; ++i) {
      for (int e = graph_->vertex_begin[i]; e < graph_->vertex_begin[i + 1]; ++e)
        if (graph_->vertex_node[e] == node) vertices.push_back(i);
    }
    vertices.push_back(0);
    for (int k = 0; k < 6; ++k) {
      const double h = k < 2 ? 1e-6 : (k < 4 ? 1e-6 : 1e-4);
      auto evaluate = [&](double delta) {
        Eigen::VectorXd d = dofs;
        std::vector<double> aa = a, tt = t;
        if (k < 2)
          d[params[k]] += delta;
        else if (k < 4)
          aa[params[k]] += delta;
        else
          tt[params[k]] += delta;
        DeformationOutput<double> out;
        layer.Evaluate(Pose(d), aa.data(), tt.data(), nullptr, false, &out);
        return out;
      };
      const DeformationOutput<double> plus = evaluate(h), minus = evaluate(-h);
      for (int i : vertices) {
        const Eigen::Vector3d fd = (plus.vertices[i] - minus.vertices[i]) / (2 * h);
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(jet_out.vertices[i][c].v[k], fd[c], 1e-4 * std::max(1.0, fd.norm()))
              << "vertex " << i << " parameter " << k;
      }
      for (int m = 0; m < character_->landmarks.Size(); ++m) {
        const Eigen::Vector3d fd = (plus.landmarks[m] - minus.landmarks[m]) / (2 * h);
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(jet_out.landmarks[m][c].v[k], fd[c], 1e-4 * std::max(1.0, fd.norm()))
              << "landmark " << m << " parameter " << k;
      }
    }
  }
}

}  // namespace
}  // namespace deepcap
