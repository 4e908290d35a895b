// Test data for the exporters (export_skeleton, bvh_writer, gltf_writer, mesh_frames): a small
// Skeletool-like character and motion, and the evaluation of a re-imported assimp scene.
#pragma once

#include <assimp/scene.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "io/assimp_scene.h"
#include "io/export_skeleton.h"
#include "model/character.h"
#include "model/kinematics.h"
#include "model/motion.h"

namespace deepcap::testing {

// A Skeletool-like body: a prismatic root translation chain (DOFs in metres, weight 1000) and
// root rotations at one place, a spine of two joints at one place driven by one shared DOF, a
// neck and head end, a left arm whose chain has a fixed orientation and a bone-length
// (prismatic) DOF, a right arm, a left leg. The skin binds a bone to larm_rz inside the left
// arm's chain (so that chain splits) and gives every vertex 6 influences. Each joint carries a
// small tetrahedron; texcoords differ per face, so vertices sit on seams. The rest pose turns the
// body and bends the limbs, so rest rotations matter.
inline Character ExportTestCharacter() {
  Character c;
  Skeleton& s = c.skeleton;
  auto add = [&s](const std::string& name, JointType type, int parent, Eigen::Vector3d offset,
                  Eigen::Vector3d axis) {
    Joint j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.offset = offset;
    j.axis = axis.normalized();
    s.joints.push_back(j);
    return static_cast<int>(s.joints.size()) - 1;
  };
  const auto R = JointType::kRevolute, P = JointType::kPrismatic;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ(), O = Eigen::Vector3d::Zero();
  const int tx = add("root_tx", P, -1, Eigen::Vector3d(0, 900, 0), X);
  const int ty = add("root_ty", P, tx, O, Y);
  const int tz = add("root_tz", P, ty, O, Z);
  const int ry = add("root_ry", R, tz, O, Y);
  const int rz = add("root_rz", R, ry, O, Z);
  const int rx = add("root_rx", R, rz, O, X);
  const int spine1 = add("spine_rx", R, rx, Eigen::Vector3d(0, 100, 0), X);
  const int spine2 = add("spine_rz", R, spine1, O, Z);
  const int neck = add("neck_rx", R, spine2, Eigen::Vector3d(0, 300, 10), X);
  add("head_ee", R, neck, Eigen::Vector3d(0, 150, 0), X);
  const int larm_rz = add("larm_rz", R, spine2, Eigen::Vector3d(150, 250, 0), Z);
  s.joints[larm_rz].orientation = Eigen::AngleAxisd(0.3, Y).toRotationMatrix();
  const int larm_ry = add("larm_ry", R, larm_rz, O, Y);
  const int larm_scale = add("larm_scale", P, larm_ry, O, X);
  const int lfore =
      add("lfore_rx", R, larm_scale, Eigen::Vector3d(250, 0, 0), Eigen::Vector3d(1, 1, 0));
  add("lhand_ee", R, lfore, Eigen::Vector3d(200, 0, 0), X);
  const int rarm = add("rarm_rz", R, spine2, Eigen::Vector3d(-150, 250, 0), Z);
  add("rhand_ee", R, rarm, Eigen::Vector3d(-450, 0, 0), X);
  const int lleg = add("lleg_rx", R, rx, Eigen::Vector3d(100, -50, 0), X);
  const int lknee = add("lknee_rx", R, lleg, Eigen::Vector3d(0, -450, 0), X);
  add("lfoot_ee", R, lknee, Eigen::Vector3d(0, -450, 50), X);
  auto dof = [&s](const std::string& name, std::vector<DofJoint> joints) {
    Dof d;
    d.name = name;
    d.joints = std::move(joints);
    s.dofs.push_back(d);
  };
  dof("tx", {{tx, 1000}});
  dof("ty", {{ty, 1000}});
  dof("tz", {{tz, 1000}});
  dof("ry", {{ry, 1}});
  dof("rz", {{rz, 1}});
  dof("rx", {{rx, 1}});
  dof("spine", {{spine1, 0.5}, {spine2, 0.7}});
  dof("neck", {{neck, 1}});
  dof("larm_rz", {{larm_rz, 1}});
  dof("larm_ry", {{larm_ry, 1}});
  dof("larm_scale", {{larm_scale, 1000}});
  dof("lfore", {{lfore, 1}});
  dof("rarm", {{rarm, 1}});
  dof("lleg", {{lleg, 1}});
  dof("lknee", {{lknee, 1}});
  s.Finalize();

  // Bones on the chain ends, and one inside the left arm's chain.
  const std::vector<std::string> bones = {
      "root_rx",  "spine_rz", "neck_rx",  "head_ee", "larm_rz",  "larm_scale", "lfore_rx",
      "lhand_ee", "rarm_rz",  "rhand_ee", "lleg_rx", "lknee_rx", "lfoot_ee"};
  for (const std::string& b : bones) {
    c.skin.bone_names.push_back(b);
    c.skin.bone_joint.push_back(s.FindJoint(b));
  }
  c.rest_dofs = Eigen::VectorXd::Zero(s.NumDofs());
  c.rest_dofs << 0.1, 0.0, 0.2, 0.5, 0.05, -0.1, 0.1, 0.0, 0.4, -0.2, 0.012, 0.3, -0.6, 0.2, 0.3;
  std::vector<RigidTransformd> rest;
  ComputeWorldFromJoint(s, c.rest_dofs.data(), &rest);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double kWeights[6] = {0.4, 0.2, 0.15, 0.1, 0.1, 0.05};
  const Eigen::Vector3d corners[4] = {{30, 0, 0}, {0, 30, 0}, {0, 0, 30}, {-20, -20, -20}};
  for (size_t b = 0; b < bones.size(); ++b) {
    const RigidTransformd& at = rest[c.skin.bone_joint[b]];
    const int base = c.mesh.NumVertices();
    const int texcoord_base = static_cast<int>(c.mesh.texcoords.size());
    for (const Eigen::Vector3d& corner : corners) {
      c.mesh.vertices.push_back(at * corner);
      std::vector<std::pair<int, double>> influences = {{static_cast<int>(b), kWeights[0]}};
      for (int k = 1; k < 6; ++k) influences.emplace_back((b + k) % bones.size(), kWeights[k]);
      c.skin.AddVertex(influences);
      c.mesh.texcoords.emplace_back(unit(rng), unit(rng));
    }
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (int f = 0; f < 4; ++f) {
      c.mesh.faces.emplace_back(base + faces[f][0], base + faces[f][1], base + faces[f][2]);
      Eigen::Vector3i t(texcoord_base + faces[f][0], texcoord_base + faces[f][1],
                        texcoord_base + faces[f][2]);
      if (f == 3) {  // the last face has texcoords of its own: seams
        for (int k = 0; k < 3; ++k) {
          c.mesh.texcoords.emplace_back(unit(rng), unit(rng));
          t[k] = static_cast<int>(c.mesh.texcoords.size()) - 1;
        }
      }
      c.mesh.face_texcoords.push_back(t);
    }
  }
  c.Validate();
  return c;
}

// `frames` seeded random poses around the rest pose (the bone-length DOF kept at rest).
inline Motion ExportTestMotion(const Character& c, int frames, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), metres(-0.5, 0.5);
  Motion motion;
  motion.fps = 30;
  for (int f = 0; f < frames; ++f) {
    Eigen::VectorXd dofs = c.rest_dofs;
    for (int d = 0; d < dofs.size(); ++d) {
      if (d < 3)
        dofs[d] += metres(rng);
      else if (c.skeleton.dofs[d].name != "larm_scale")
        dofs[d] += angle(rng);
    }
    dofs[3] += 2.5 * f;  // the heading turns past +-180 degrees
    motion.frame_ids.push_back(10 + 2 * f);
    motion.frames.push_back(dofs);
  }
  return motion;
}

// World positions (mm) of the scene's nodes by name at animation key `key` of the first
// animation (the node's own transformation where no channel animates it); `scale` converts the
// file's unit to mm.
inline std::map<std::string, Eigen::Matrix4d> AssimpNodeWorldAtKey(const aiScene* scene,
                                                                   unsigned key) {
  std::map<std::string, const aiNodeAnim*> channels;
  if (scene->mNumAnimations > 0) {
    const aiAnimation* a = scene->mAnimations[0];
    for (unsigned c = 0; c < a->mNumChannels; ++c)
      channels[a->mChannels[c]->mNodeName.C_Str()] = a->mChannels[c];
  }
  std::map<std::string, Eigen::Matrix4d> world;
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack = {
      {scene->mRootNode, Eigen::Matrix4d::Identity()}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    Eigen::Matrix4d local = ToEigen(node->mTransformation);
    const auto it = channels.find(node->mName.C_Str());
    if (it != channels.end()) {
      const aiNodeAnim* ch = it->second;
      local.setIdentity();
      if (ch->mNumPositionKeys > 0) {
        const aiVector3D& p = ch->mPositionKeys[std::min(key, ch->mNumPositionKeys - 1)].mValue;
        local.block<3, 1>(0, 3) = Eigen::Vector3d(p.x, p.y, p.z);
      }
      if (ch->mNumRotationKeys > 0) {
        const aiQuaternion& q = ch->mRotationKeys[std::min(key, ch->mNumRotationKeys - 1)].mValue;
        local.block<3, 3>(0, 0) =
            Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
      }
      if (ch->mNumScalingKeys > 0) {
        const aiVector3D& s = ch->mScalingKeys[std::min(key, ch->mNumScalingKeys - 1)].mValue;
        local.block<3, 3>(0, 0) *= Eigen::Vector3d(s.x, s.y, s.z).asDiagonal();
      }
    }
    const Eigen::Matrix4d w = parent * local;
    world[node->mName.C_Str()] = w;
    for (unsigned c = 0; c < node->mNumChildren; ++c) stack.emplace_back(node->mChildren[c], w);
  }
  return world;
}

// The export skeleton's world poses of each motion frame.
inline std::vector<std::vector<RigidTransformd>> Poses(const Character& c, const ExportSkeleton& s,
                                                       const Motion& motion) {
  std::vector<std::vector<RigidTransformd>> poses;
  std::vector<RigidTransformd> world_from_joint;
  for (const Eigen::VectorXd& dofs : motion.frames) {
    ComputeWorldFromJoint(c.skeleton, dofs.data(), &world_from_joint);
    poses.push_back(s.Pose(world_from_joint));
  }
  return poses;
}

}  // namespace deepcap::testing
