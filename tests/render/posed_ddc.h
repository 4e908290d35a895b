// The DDC character's mesh posed for render tests and benchmarks: the rest pose, the frame of its
// motion file and seeded random poses around the rest pose (dual-quaternion skinning), so that
// coverage and boundary sets are checked on arms in front of the body and on self-intersections,
// not only on the template's T-pose.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <random>
#include <vector>

#include "io/character_io.h"
#include "io/skeletool_motion.h"
#include "layers/skinning.h"
#include "model/character.h"
#include "model/kinematics.h"

namespace deepcap::testing {

inline std::vector<Eigen::Vector3d> PoseDdcMesh(const Character& character,
                                                const Eigen::VectorXd& dofs) {
  std::vector<RigidTransformd> rest, pose, bones;
  ComputeWorldFromJoint(character.skeleton, character.rest_dofs.data(), &rest);
  for (RigidTransformd& r : rest) r = r.Inverse();
  ComputeWorldFromJoint(character.skeleton, dofs.data(), &pose);
  ComputeBoneTransforms(character.skin, pose, rest, &bones);
  std::vector<Eigen::Vector3d> vertices;
  SkinPoints(character.skin, bones, character.mesh.vertices, SkinningMethod::kDualQuaternion,
             &vertices);
  return vertices;
}

// The rest pose, the motion's frames (when `motion_path` exists) and `num_random` poses with
// every DOF moved by up to +-`amplitude` (seeded).
inline std::vector<std::vector<Eigen::Vector3d>> PosedDdcMeshes(const Character& character,
                                                                const std::string& motion_path,
                                                                int num_random, double amplitude,
                                                                unsigned seed) {
  std::vector<Eigen::VectorXd> poses = {character.rest_dofs};
  if (std::filesystem::exists(motion_path)) {
    for (const Eigen::VectorXd& frame :
         ReadSkeletoolMotion(motion_path, static_cast<int>(character.rest_dofs.size())).frames)
      poses.push_back(frame);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  for (int p = 0; p < num_random; ++p) {
    Eigen::VectorXd dofs = character.rest_dofs;
    for (int d = 0; d < dofs.size(); ++d) dofs[d] += uniform(rng);
    poses.push_back(dofs);
  }
  std::vector<std::vector<Eigen::Vector3d>> meshes;
  for (const Eigen::VectorXd& dofs : poses) meshes.push_back(PoseDdcMesh(character, dofs));
  return meshes;
}

inline Eigen::Vector3d MeanPoint(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

}  // namespace deepcap::testing
