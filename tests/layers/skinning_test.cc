#include "layers/skinning.h"

#include <gtest/gtest.h>

#include "model/kinematics.h"

namespace deepcap {
namespace {

// A closed cylinder along x (length 100 mm, radius 10 mm) bound to two joints: the root at x = 0
// and a twist joint at x = 50 rotating about x. Weights fade from root to twist over [25, 75].
struct TwistRig {
  Skeleton skeleton;
  Skin skin;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
};

TwistRig MakeTwistRig() {
  TwistRig rig;
  Joint root;
  root.name = "root";
  root.axis = Eigen::Vector3d::UnitX();
  Joint twist;
  twist.name = "twist";
  twist.parent = 0;
  twist.offset = Eigen::Vector3d(50, 0, 0);
  twist.axis = Eigen::Vector3d::UnitX();
  rig.skeleton.joints = {root, twist};
  rig.skeleton.dofs = {Dof{"twist", false, 0, 0, {{1, 1.0}}}};
  rig.skeleton.Finalize();
  rig.skin.bone_names = {"root", "twist"};
  rig.skin.bone_joint = {0, 1};
  const int rings = 41, segments = 24;
  for (int r = 0; r < rings; ++r) {
    const double x = 100.0 * r / (rings - 1);
    const double w = std::clamp((x - 25.0) / 50.0, 0.0, 1.0);
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      rig.vertices.emplace_back(x, 10 * std::cos(phi), 10 * std::sin(phi));
      rig.skin.AddVertex({{0, 1 - w}, {1, w}});
    }
  }
  for (int r = 0; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      const int c = a + segments, d = b + segments;
      rig.faces.emplace_back(a, b, d);
      rig.faces.emplace_back(a, d, c);
    }
  }
  // Caps, fanned around centre vertices.
  const int first_centre = static_cast<int>(rig.vertices.size());
  rig.vertices.emplace_back(0, 0, 0);
  rig.skin.AddVertex({{0, 1.0}});
  rig.vertices.emplace_back(100, 0, 0);
  rig.skin.AddVertex({{1, 1.0}});
  const int last_ring = (rings - 1) * segments;
  for (int s = 0; s < segments; ++s) {
    rig.faces.emplace_back(first_centre, (s + 1) % segments, s);
    rig.faces.emplace_back(first_centre + 1, last_ring + s, last_ring + (s + 1) % segments);
  }
  return rig;
}

double Volume(const std::vector<Eigen::Vector3i>& faces, const std::vector<Eigen::Vector3d>& v) {
  double volume = 0;
  for (const Eigen::Vector3i& f : faces) volume += v[f[0]].dot(v[f[1]].cross(v[f[2]])) / 6.0;
  return volume;
}

std::vector<Eigen::Vector3d> Skinned(const TwistRig& rig, double angle, SkinningMethod method) {
  const double zero = 0.0;
  std::vector<RigidTransformd> rest, posed, rest_inverse(2), bones;
  ComputeWorldFromJoint(rig.skeleton, &zero, &rest);
  ComputeWorldFromJoint(rig.skeleton, &angle, &posed);
  for (int j = 0; j < 2; ++j) rest_inverse[j] = rest[j].Inverse();
  ComputeBoneTransforms(rig.skin, posed, rest_inverse, &bones);
  std::vector<Eigen::Vector3d> out;
  SkinPoints(rig.skin, bones, rig.vertices, method, &out);
  return out;
}

TEST(Skinning, RestPoseIsTheIdentity) {
  const TwistRig rig = MakeTwistRig();
  for (SkinningMethod method : {SkinningMethod::kDualQuaternion, SkinningMethod::kLinearBlend}) {
    const std::vector<Eigen::Vector3d> out = Skinned(rig, 0.0, method);
    for (size_t i = 0; i < out.size(); ++i) EXPECT_LT((out[i] - rig.vertices[i]).norm(), 1e-12);
  }
}

TEST(Skinning, HalfTurnTwistKeepsVolumeWithDqsWhereLbsCollapses) {
  const TwistRig rig = MakeTwistRig();
  const double rest_volume = Volume(rig.faces, rig.vertices);
  EXPECT_GT(rest_volume, 0.9 * M_PI * 100 * 100);  // the polygon cylinder is a little smaller
  const double dqs = Volume(rig.faces, Skinned(rig, M_PI, SkinningMethod::kDualQuaternion));
  const double lbs = Volume(rig.faces, Skinned(rig, M_PI, SkinningMethod::kLinearBlend));
  EXPECT_NEAR(dqs / rest_volume, 1.0, 0.02);
  EXPECT_LT(lbs / rest_volume, 0.75);
  // At the middle ring (weights 0.5/0.5) LBS collapses the radius to 0; DQS keeps it.
  const std::vector<Eigen::Vector3d> d = Skinned(rig, M_PI, SkinningMethod::kDualQuaternion);
  const std::vector<Eigen::Vector3d> l = Skinned(rig, M_PI, SkinningMethod::kLinearBlend);
  const int middle = 20 * 24;
  EXPECT_NEAR(d[middle].tail<2>().norm(), 10.0, 1e-9);
  EXPECT_NEAR(l[middle].tail<2>().norm(), 0.0, 1e-9);
}

TEST(Skinning, RigidBoneMovesItsPointsRigidly) {
  const TwistRig rig = MakeTwistRig();
  const std::vector<Eigen::Vector3d> out = Skinned(rig, 0.7, SkinningMethod::kDualQuaternion);
  const Eigen::Matrix3d r = RotationX(0.7);
  const int tip = static_cast<int>(rig.vertices.size()) - 1;  // weight 1 on the twist bone
  const Eigen::Vector3d expected =
      Eigen::Vector3d(50, 0, 0) + r * (rig.vertices[tip] - Eigen::Vector3d(50, 0, 0));
  EXPECT_LT((out[tip] - expected).norm(), 1e-9);
}

}  // namespace
}  // namespace deepcap
