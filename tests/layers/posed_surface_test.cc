#include "layers/posed_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "model/embedded_graph.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

// A capped-off cylinder along x (100 mm long, radius 10 mm) on two joints: the root at x = 0
// rotating about z (DOF 0) and an elbow at x = 50 rotating about z too (DOF 1); skin weights
// fade from root to elbow over [25, 75]. The rest pose is a bent elbow, so the rest DOFs matter.
Character BendCharacter() {
  Character c;
  Joint root;
  root.name = "root";
  root.axis = Eigen::Vector3d::UnitZ();
  Joint elbow;
  elbow.name = "elbow";
  elbow.parent = 0;
  elbow.offset = Eigen::Vector3d(50, 0, 0);
  elbow.axis = Eigen::Vector3d::UnitZ();
  c.skeleton.joints = {root, elbow};
  c.skeleton.dofs = {Dof{"root", false, 0, 0, {{0, 1.0}}}, Dof{"elbow", false, 0, 0, {{1, 1.0}}}};
  c.skeleton.Finalize();
  c.skin.bone_names = {"root", "elbow"};
  c.skin.bone_joint = {0, 1};
  const int rings = 21, segments = 12;
  for (int r = 0; r < rings; ++r) {
    const double x = 100.0 * r / (rings - 1);
    const double w = std::clamp((x - 25.0) / 50.0, 0.0, 1.0);
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      c.mesh.vertices.emplace_back(x, 10 * std::cos(phi), 10 * std::sin(phi));
      c.skin.AddVertex({{0, 1 - w}, {1, w}});
    }
  }
  for (int r = 0; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      c.mesh.faces.emplace_back(a, b, b + segments);
      c.mesh.faces.emplace_back(a, b + segments, a + segments);
    }
  }
  c.rest_dofs = Eigen::Vector2d(0.0, 0.2);
  return c;
}

std::vector<RigidTransformd> Pose(const Character& c, const Eigen::VectorXd& dofs) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(c.skeleton, dofs.data(), &world_from_joint);
  return world_from_joint;
}

const Eigen::Vector3d kT(10, -20, 3000);

TEST(PosedSurface, WithoutALayerIsTheSkinnedTemplatePlusT) {
  const Character c = BendCharacter();
  const Eigen::Vector2d dofs(0.3, -0.7);
  std::vector<RigidTransformd> rest = Pose(c, c.rest_dofs), bones;
  for (RigidTransformd& t : rest) t = t.Inverse();
  ComputeBoneTransforms(c.skin, Pose(c, dofs), rest, &bones);
  for (SkinningMethod method : {SkinningMethod::kDualQuaternion, SkinningMethod::kLinearBlend}) {
    std::vector<Eigen::Vector3d> expected;
    SkinPoints(c.skin, bones, c.mesh.vertices, method, &expected);
    const std::vector<Eigen::Vector3d> surface = PosedSurface(c, nullptr, dofs, kT, {}, {}, method);
    ASSERT_EQ(surface.size(), expected.size());
    for (size_t i = 0; i < surface.size(); ++i) EXPECT_EQ(surface[i], expected[i] + kT) << i;
  }
  // DQS by default; the rest pose gives the template back.
  const std::vector<Eigen::Vector3d> rest_surface =
      PosedSurface(c, nullptr, c.rest_dofs, Eigen::Vector3d::Zero(), {}, {});
  for (size_t i = 0; i < rest_surface.size(); ++i)
    EXPECT_LT((rest_surface[i] - c.mesh.vertices[i]).norm(), 1e-9) << i;
}

TEST(PosedSurface, WithALayerIsTheDeformationLayerPlusT) {
  const Character c = BendCharacter();
  const EmbeddedGraph graph = BuildEmbeddedGraphFromTemplate(c.mesh, 12);
  const DeformationLayer layer(c, graph);
  const Eigen::Vector2d dofs(-0.2, 0.9);
  std::vector<double> a(3 * graph.NumNodes()), t(3 * graph.NumNodes());
  for (size_t i = 0; i < a.size(); ++i) {
    a[i] = 0.01 * std::sin(i + 1.0);
    t[i] = 2.0 * std::cos(i + 2.0);
  }
  DeformationOutput<double> expected;
  layer.Evaluate(Pose(c, dofs), a.data(), t.data(), nullptr, false, &expected);
  std::vector<Eigen::Vector3d> surface = PosedSurface(c, &layer, dofs, kT, a, t);
  ASSERT_EQ(surface.size(), expected.vertices.size());
  for (size_t i = 0; i < surface.size(); ++i) EXPECT_EQ(surface[i], expected.vertices[i] + kT);
  // Empty A and T: the undeformed graph, bit for bit, with t = 0.
  layer.Evaluate(Pose(c, dofs), nullptr, nullptr, nullptr, false, &expected);
  surface = PosedSurface(c, &layer, dofs, Eigen::Vector3d::Zero(), {}, {});
  for (size_t i = 0; i < surface.size(); ++i) EXPECT_EQ(surface[i], expected.vertices[i]);
}

TEST(PosedSurface, RejectsWhatDoesNotFit) {
  const Character c = BendCharacter();
  const EmbeddedGraph graph = BuildEmbeddedGraphFromTemplate(c.mesh, 12);
  const DeformationLayer layer(c, graph);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_THROW(PosedSurface(c, nullptr, Eigen::Vector3d(0, 0, 0), zero, {}, {}), Error);
  EXPECT_THROW(PosedSurface(c, &layer, c.rest_dofs, zero, {0.0, 0.0}, {}), Error);
  EXPECT_THROW(PosedSurface(c, nullptr, c.rest_dofs, zero, {}, {0.0, 0.0, 0.0}), Error);
}

}  // namespace
}  // namespace deepcap
