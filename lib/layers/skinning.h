// Skinning of points by a posed skeleton, templated on the scalar (double or ceres::Jet).
// A bone b bound to joint j moves rest-pose points by
//   B_b = world_from_joint_j(pose) * world_from_joint_j(rest)^-1,
// and a point blends its bones' B_b with its skin weights: linear blend skinning (LBS) averages
// the transforms, dual-quaternion skinning (DQS, Kavan et al. 2007) averages their unit dual
// quaternions (each flipped to the hemisphere of the point's heaviest bone) and normalises.
#pragma once

#include <vector>

#include "core/dual_quaternion.h"
#include "core/rigid_transform.h"
#include "model/skin.h"

namespace deepcap {

enum class SkinningMethod { kDualQuaternion, kLinearBlend };

// B_b for every bone of `skin`. `rest_joint_from_world` holds world_from_joint(rest)^-1 per joint.
template <typename T>
void ComputeBoneTransforms(const Skin& skin, const std::vector<RigidTransform<T>>& world_from_joint,
                           const std::vector<RigidTransformd>& rest_joint_from_world,
                           std::vector<RigidTransform<T>>* bone_transforms) {
  bone_transforms->resize(skin.NumBones());
  for (int b = 0; b < skin.NumBones(); ++b) {
    const int j = skin.bone_joint[b];
    (*bone_transforms)[b] = world_from_joint[j] * rest_joint_from_world[j].Cast<T>();
  }
}

// Unit dual quaternions of the bone transforms (computed once per pose, shared by all points).
template <typename T>
void ComputeBoneDualQuaternions(const std::vector<RigidTransform<T>>& bone_transforms,
                                std::vector<DualQuaternion<T>>* bone_dqs) {
  bone_dqs->resize(bone_transforms.size());
  for (size_t b = 0; b < bone_transforms.size(); ++b)
    (*bone_dqs)[b] = DualQuaternion<T>::FromRigid(bone_transforms[b]);
}

// The blended rigid transform of skin entry (vertex) `i`.
template <typename T>
RigidTransform<T> BlendDualQuaternions(const Skin& skin, int i,
                                       const std::vector<DualQuaternion<T>>& bone_dqs) {
  const int begin = skin.vertex_begin[i], end = skin.vertex_begin[i + 1];
  if (begin == end) return RigidTransform<T>();
  int heaviest = begin;
  for (int k = begin + 1; k < end; ++k) {
    if (skin.influence_weight[k] > skin.influence_weight[heaviest]) heaviest = k;
  }
  const Quaternion<T> reference = bone_dqs[skin.influence_bone[heaviest]].real;
  DualQuaternion<T> sum;
  sum.real.setZero();
  for (int k = begin; k < end; ++k)
    AccumulateDualQuaternion(bone_dqs[skin.influence_bone[k]], T(skin.influence_weight[k]),
                             reference, &sum);
  sum.Normalize();
  return sum.ToRigid();
}

template <typename T>
RigidTransform<T> BlendLinear(const Skin& skin, int i,
                              const std::vector<RigidTransform<T>>& bone_transforms) {
  RigidTransform<T> sum;
  sum.rotation.setZero();
  for (int k = skin.vertex_begin[i]; k < skin.vertex_begin[i + 1]; ++k) {
    const T w(skin.influence_weight[k]);
    const RigidTransform<T>& b = bone_transforms[skin.influence_bone[k]];
    sum.rotation += w * b.rotation;
    sum.translation += w * b.translation;
  }
  return sum;  // not a rigid transform in general: LBS shrinks twisted joints
}

// Skins the rest points (one per skin entry) into `posed`.
template <typename T>
void SkinPoints(const Skin& skin, const std::vector<RigidTransform<T>>& bone_transforms,
                const std::vector<Eigen::Vector3d>& rest_points, SkinningMethod method,
                std::vector<Vector3<T>>* posed) {
  posed->resize(rest_points.size());
  std::vector<DualQuaternion<T>> bone_dqs;
  if (method == SkinningMethod::kDualQuaternion)
    ComputeBoneDualQuaternions(bone_transforms, &bone_dqs);
  for (size_t i = 0; i < rest_points.size(); ++i) {
    const RigidTransform<T> t = method == SkinningMethod::kDualQuaternion
                                    ? BlendDualQuaternions(skin, static_cast<int>(i), bone_dqs)
                                    : BlendLinear(skin, static_cast<int>(i), bone_transforms);
    (*posed)[i] = t * rest_points[i].cast<T>();
  }
}

}  // namespace deepcap
