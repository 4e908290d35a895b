// Sampling an assimp animation into DOF vectors of the skeleton ReadAssimpCharacter builds.
#include <assimp/postprocess.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>

#include "core/error.h"
#include "core/rotation.h"
#include "io/assimp_character.h"
#include "io/assimp_scene.h"

namespace deepcap {
namespace {

// Validation first: assimp's later steps assert (abort) on indices past the vertex arrays.
constexpr unsigned kImportFlags =
    aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices;

// One skeleton node of the character: its joint chain N_rz, N_ry, N and DOFs.
struct ChainBone {
  std::string name;
  const aiNode* node = nullptr;
  int first_joint = -1;
  int parent = -1;  // index into the bone list, -1 when the chain hangs from root_tz
  int dof_rz = -1, dof_ry = -1, dof_rx = -1;
};

template <typename Key>
int KeyBefore(const Key* keys, unsigned count, double time) {
  // Last key with mTime <= time (0 when time precedes all keys).
  int lo = 0, hi = static_cast<int>(count) - 1;
  if (time <= keys[0].mTime) return 0;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (keys[mid].mTime <= time) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

Eigen::Vector3d InterpolateVector(const aiVectorKey* keys, unsigned count, double time) {
  const int k = KeyBefore(keys, count, time);
  const aiVector3D& a = keys[k].mValue;
  if (k + 1 >= static_cast<int>(count) || time <= keys[k].mTime)
    return Eigen::Vector3d(a.x, a.y, a.z);
  const aiVector3D& b = keys[k + 1].mValue;
  const double span = keys[k + 1].mTime - keys[k].mTime;
  const double f = span > 0 ? (time - keys[k].mTime) / span : 0.0;
  return Eigen::Vector3d(a.x, a.y, a.z) * (1 - f) + Eigen::Vector3d(b.x, b.y, b.z) * f;
}

Eigen::Quaterniond InterpolateRotation(const aiQuatKey* keys, unsigned count, double time) {
  const int k = KeyBefore(keys, count, time);
  const aiQuaternion& a = keys[k].mValue;
  const Eigen::Quaterniond qa(a.w, a.x, a.y, a.z);
  if (k + 1 >= static_cast<int>(count) || time <= keys[k].mTime) return qa.normalized();
  const aiQuaternion& b = keys[k + 1].mValue;
  const double span = keys[k + 1].mTime - keys[k].mTime;
  const double f = span > 0 ? (time - keys[k].mTime) / span : 0.0;
  return qa.normalized().slerp(f, Eigen::Quaterniond(b.w, b.x, b.y, b.z).normalized());
}

// parent_from_node of a node at `time` ticks: its channel's keys, or its rest transform.
Eigen::Matrix4d LocalAt(const aiNode* node, const aiNodeAnim* channel, double time) {
  if (channel == nullptr) return ToEigen(node->mTransformation);
  aiVector3D rest_scale, rest_position;
  aiQuaternion rest_rotation;
  node->mTransformation.Decompose(rest_scale, rest_rotation, rest_position);
  const Eigen::Vector3d position =
      channel->mNumPositionKeys > 0
          ? InterpolateVector(channel->mPositionKeys, channel->mNumPositionKeys, time)
          : Eigen::Vector3d(rest_position.x, rest_position.y, rest_position.z);
  const Eigen::Quaterniond rotation =
      channel->mNumRotationKeys > 0
          ? InterpolateRotation(channel->mRotationKeys, channel->mNumRotationKeys, time)
          : Eigen::Quaterniond(rest_rotation.w, rest_rotation.x, rest_rotation.y, rest_rotation.z);
  const Eigen::Vector3d scale =
      channel->mNumScalingKeys > 0
          ? InterpolateVector(channel->mScalingKeys, channel->mNumScalingKeys, time)
          : Eigen::Vector3d(rest_scale.x, rest_scale.y, rest_scale.z);
  Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
  local.block<3, 3>(0, 0) = rotation.toRotationMatrix() * scale.asDiagonal();
  local.block<3, 1>(0, 3) = position;
  return local;
}

// Of the two Euler ZYX triples of a rotation and their 2*pi shifts, the one nearest `previous`
// (keeps the DOF curves continuous).
Eigen::Vector3d NearestEuler(const Eigen::Vector3d& euler, const Eigen::Vector3d& previous) {
  const Eigen::Vector3d alternative(euler[0] + M_PI, M_PI - euler[1], euler[2] + M_PI);
  Eigen::Vector3d best = euler;
  double best_distance = 1e300;
  for (Eigen::Vector3d candidate : {euler, alternative}) {
    for (int i = 0; i < 3; ++i)
      candidate[i] -= 2 * M_PI * std::round((candidate[i] - previous[i]) / (2 * M_PI));
    const double distance = (candidate - previous).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

int RequireDof(const Skeleton& skeleton, const std::string& name, const std::string& path) {
  const int dof = skeleton.FindDof(name);
  if (dof < 0)
    throw Error(path + ": expected a character built by ReadAssimpCharacter (dof '" + name +
                "'), found none");
  return dof;
}

}  // namespace

Motion ReadAssimpAnimation(const std::string& path, const Character& character, double fps) {
  return ReadAssimpAnimation(path, character, fps, nullptr);
}

Motion ReadAssimpAnimation(const std::string& path, const Character& character, double fps,
                           AssimpAnimationReport* report) {
  Assimp::Importer importer;
  const aiScene* scene = ImportScene(&importer, path, kImportFlags, /*require_meshes=*/false);
  if (scene->mNumAnimations == 0) throw Error(path + ": expected an animation, found none");
  const aiAnimation* animation = scene->mAnimations[0];
  const Skeleton& skeleton = character.skeleton;

  // The character's bone chains (see assimp_character.h for the layout).
  const int root_dofs[3] = {RequireDof(skeleton, "root_tx", path),
                            RequireDof(skeleton, "root_ty", path),
                            RequireDof(skeleton, "root_tz", path)};
  std::vector<ChainBone> bones;
  std::unordered_map<int, int> bone_of_last_joint;
  for (int j = 0; j + 2 < skeleton.NumJoints(); ++j) {
    const std::string& name = skeleton.joints[j].name;
    if (name.size() < 4 || name.compare(name.size() - 3, 3, "_rz") != 0) continue;
    const std::string base = name.substr(0, name.size() - 3);
    if (skeleton.joints[j + 1].name != base + "_ry" || skeleton.joints[j + 2].name != base)
      continue;
    ChainBone bone;
    bone.name = base;
    bone.first_joint = j;
    const int parent_joint = skeleton.joints[j].parent;
    auto it = bone_of_last_joint.find(parent_joint);
    bone.parent = it == bone_of_last_joint.end() ? -1 : it->second;
    bone.dof_rz = RequireDof(skeleton, base + "_rz", path);
    bone.dof_ry = RequireDof(skeleton, base + "_ry", path);
    bone.dof_rx = RequireDof(skeleton, base + "_rx", path);
    bone.node = scene->mRootNode->FindNode(base.c_str());
    if (bone.node == nullptr)
      throw Error(path + ": expected node '" + base + "' of the character's skeleton, found none");
    bone_of_last_joint[j + 2] = static_cast<int>(bones.size());
    bones.push_back(bone);
  }
  if (bones.empty())
    throw Error(path + ": expected a character built by ReadAssimpCharacter, found no bone chains");

  // The character's units: its joint offsets against the file's rest node transforms.
  std::vector<RigidTransformd> rest_in_units(bones.size());
  double offsets_mm = 0.0, offsets_units = 0.0;
  for (size_t b = 0; b < bones.size(); ++b) {
    rest_in_units[b] = RigidPart(WorldFromNode(bones[b].node), 1.0);
    const int p = bones[b].parent;
    const Eigen::Vector3d local = p < 0
                                      ? rest_in_units[b].translation
                                      : (rest_in_units[p].Inverse() * rest_in_units[b]).translation;
    offsets_units += local.norm();
    offsets_mm += skeleton.joints[bones[b].first_joint].offset.norm();
  }
  const double mm = offsets_units > 0 ? offsets_mm / offsets_units : 1000.0;

  // Ticks and frames.
  const double ticks_per_second =
      animation->mTicksPerSecond > 0 ? animation->mTicksPerSecond : 25.0;
  std::unordered_map<std::string, const aiNodeAnim*> channels;
  double keys_per_tick = 0.0;
  for (unsigned c = 0; c < animation->mNumChannels; ++c) {
    const aiNodeAnim* channel = animation->mChannels[c];
    channels[channel->mNodeName.C_Str()] = channel;
    auto rate = [&](unsigned count, double first, double last) {
      if (count >= 2 && last > first)
        keys_per_tick = std::max(keys_per_tick, (count - 1) / (last - first));
    };
    if (channel->mNumPositionKeys > 0)
      rate(channel->mNumPositionKeys, channel->mPositionKeys[0].mTime,
           channel->mPositionKeys[channel->mNumPositionKeys - 1].mTime);
    if (channel->mNumRotationKeys > 0)
      rate(channel->mNumRotationKeys, channel->mRotationKeys[0].mTime,
           channel->mRotationKeys[channel->mNumRotationKeys - 1].mTime);
    if (channel->mNumScalingKeys > 0)
      rate(channel->mNumScalingKeys, channel->mScalingKeys[0].mTime,
           channel->mScalingKeys[channel->mNumScalingKeys - 1].mTime);
  }
  if (fps <= 0) {
    fps = keys_per_tick > 0 ? keys_per_tick * ticks_per_second : 25.0;
    if (std::abs(fps - std::round(fps)) < 1e-6 * fps) fps = std::round(fps);
  }
  const double duration_s = std::max(0.0, animation->mDuration) / ticks_per_second;
  // A day at the frame rate is far beyond any clip; more is a corrupt duration (and an int
  // overflow below).
  if (!(duration_s * fps <= 86400.0 * 1000.0))
    throw Error(path + ": expected an animation duration of at most a day of frames, found " +
                std::to_string(animation->mDuration) + " ticks");
  const int num_frames = static_cast<int>(std::floor(duration_s * fps + 1e-6)) + 1;

  AssimpAnimationReport local_report;
  local_report.name = animation->mName.C_Str();
  local_report.ticks_per_second = ticks_per_second;
  local_report.duration_s = duration_s;

  Motion motion;
  motion.fps = fps;
  std::unordered_map<const aiNode*, Eigen::Matrix4d> world_cache;
  std::vector<RigidTransformd> world(bones.size());
  std::vector<Eigen::Vector3d> previous(bones.size(), Eigen::Vector3d::Zero());
  for (int frame = 0; frame < num_frames; ++frame) {
    const double time = frame / fps * ticks_per_second;
    world_cache.clear();
    // World matrices with every ancestor animated too.
    std::function<Eigen::Matrix4d(const aiNode*)> world_at = [&](const aiNode* node) {
      if (node == nullptr) return Eigen::Matrix4d::Identity().eval();
      auto it = world_cache.find(node);
      if (it != world_cache.end()) return it->second;
      auto channel = channels.find(node->mName.C_Str());
      const Eigen::Matrix4d local =
          LocalAt(node, channel == channels.end() ? nullptr : channel->second, time);
      const Eigen::Matrix4d result = world_at(node->mParent) * local;
      world_cache[node] = result;
      return result;
    };
    Eigen::VectorXd dofs = Eigen::VectorXd::Zero(skeleton.NumDofs());
    for (size_t b = 0; b < bones.size(); ++b) {
      const ChainBone& bone = bones[b];
      const Joint& joint = skeleton.joints[bone.first_joint];
      world[b] = RigidPart(world_at(bone.node), mm);
      Eigen::Matrix3d parent_rotation = Eigen::Matrix3d::Identity();
      if (bone.parent < 0) {
        const Eigen::Vector3d root_m = (world[b].translation - joint.offset) / 1000.0;
        for (int k = 0; k < 3; ++k) dofs[root_dofs[k]] = root_m[k];
      } else {
        const RigidTransformd& parent = world[bone.parent];
        parent_rotation = parent.rotation;
        const Eigen::Vector3d local =
            parent.rotation.transpose() * (world[b].translation - parent.translation);
        const double deviation = (local - joint.offset).norm();
        if (deviation > local_report.max_translation_deviation_mm) {
          local_report.max_translation_deviation_mm = deviation;
          local_report.worst_translation_node = bone.name;
        }
      }
      const Eigen::Matrix3d motion_rotation =
          joint.orientation.transpose() * parent_rotation.transpose() * world[b].rotation;
      const Eigen::Vector3d euler =
          NearestEuler(RotationMatrixToEulerZYX(motion_rotation), previous[b]);
      previous[b] = euler;
      dofs[bone.dof_rz] = euler[2];
      dofs[bone.dof_ry] = euler[1];
      dofs[bone.dof_rx] = euler[0];
    }
    // A nan or huge key (or node transform) ends here as a non-finite or absurd DOF.
    for (int d = 0; d < dofs.size(); ++d) {
      if (!(std::abs(dofs[d]) <= 1e6))
        throw Error(path + ": expected finite animation keys, found DOF '" + skeleton.dofs[d].name +
                    "' = " + std::to_string(dofs[d]) + " at frame " + std::to_string(frame));
    }
    motion.frame_ids.push_back(frame);
    motion.frames.push_back(dofs);
  }
  if (report != nullptr) *report = std::move(local_report);
  return motion;
}

}  // namespace deepcap
