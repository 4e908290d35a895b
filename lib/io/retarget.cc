#include "io/retarget.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "io/json_util.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

std::string Where(const RetargetMap& map) { return map.path.empty() ? "retarget map" : map.path; }

// A target bone's Euler chain: joints (rz, ry, rx) and the DOF driving each.
struct Chain {
  int joint[3] = {-1, -1, -1};  // z, y, x; joint[0] carries offset and orientation
  int dof[3] = {-1, -1, -1};
  double weight[3] = {1, 1, 1};
};

// The chain b_rz -> b_ry -> b, or an explanation of why `name` is not one.
bool FindChain(const Skeleton& skeleton, const std::string& name, Chain* chain, std::string* why) {
  const int last = skeleton.FindJoint(name);
  if (last < 0) {
    *why = "unknown target bone '" + name + "'";
    return false;
  }
  const int ry = skeleton.joints[last].parent;
  const int rz = ry < 0 ? -1 : skeleton.joints[ry].parent;
  if (rz < 0 || skeleton.joints[ry].name != name + "_ry" ||
      skeleton.joints[rz].name != name + "_rz") {
    *why = "target bone '" + name + "' is not a chain " + name + "_rz, " + name + "_ry, " + name;
    return false;
  }
  const int joints[3] = {rz, ry, last};
  for (int k = 0; k < 3; ++k) {
    const Joint& joint = skeleton.joints[joints[k]];
    const auto& drivers = skeleton.drivers()[joints[k]];
    const bool axis_ok = (joint.axis - Eigen::Vector3d::Unit(2 - k)).norm() < 1e-9;
    const bool fixed_ok = k == 0 || (joint.orientation.isIdentity(1e-12) && joint.offset.isZero());
    if (joint.type != JointType::kRevolute || !axis_ok || !fixed_ok || drivers.size() != 1 ||
        drivers[0].weight == 0) {
      *why = "target bone '" + name + "': expected Euler ZYX joints with one DOF each";
      return false;
    }
    chain->joint[k] = joints[k];
    chain->dof[k] = drivers[0].dof;
    chain->weight[k] = drivers[0].weight;
  }
  return true;
}

int FindBvhJoint(const Bvh& bvh, const std::string& name) {
  const auto it = std::find(bvh.bvh_joint_names.begin(), bvh.bvh_joint_names.end(), name);
  return it == bvh.bvh_joint_names.end() ? -1 : static_cast<int>(it - bvh.bvh_joint_names.begin());
}

double WrapNear(double angle, double previous) {
  return angle + 2 * M_PI * std::round((previous - angle) / (2 * M_PI));
}

// Euler (x, y, z) angles of `r`, continuous with `previous` when given.
Eigen::Vector3d EulerNear(const Eigen::Matrix3d& r, const Eigen::Vector3d* previous) {
  const Eigen::Vector3d principal = RotationMatrixToEulerZYX(r);
  if (!previous) return principal;
  // Rz(c) Ry(b) Rx(a) = Rz(c + pi) Ry(pi - b) Rx(a + pi).
  const Eigen::Vector3d other(principal[0] + M_PI, M_PI - principal[1], principal[2] + M_PI);
  Eigen::Vector3d best = principal;
  double best_cost = INFINITY;
  for (const Eigen::Vector3d& candidate : {principal, other}) {
    Eigen::Vector3d wrapped;
    for (int k = 0; k < 3; ++k) wrapped[k] = WrapNear(candidate[k], (*previous)[k]);
    const double cost = (wrapped - *previous).cwiseAbs().sum();
    if (cost < best_cost) {
      best_cost = cost;
      best = wrapped;
    }
  }
  return best;
}

// World rotations and positions of every joint.
std::vector<RigidTransformd> Pose(const Skeleton& skeleton, const Eigen::VectorXd& dofs) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
  return world_from_joint;
}

}  // namespace

RetargetMap ReadRetargetMap(const std::string& path) {
  const nlohmann::json json = ReadJsonFile(path);
  auto fail = [&](const std::string& what) -> void { throw Error(path + ": expected " + what); };
  if (!json.is_object()) fail("a JSON object with \"source_root\", \"target_root\", \"bones\"");
  RetargetMap map;
  map.path = path;
  for (const char* key : {"source_root", "target_root"}) {
    if (!json.contains(key) || !json[key].is_string()) fail(std::string("\"") + key + "\": a name");
  }
  map.source_root = json["source_root"].get<std::string>();
  map.target_root = json["target_root"].get<std::string>();
  if (!json.contains("bones") || !json["bones"].is_array()) fail("\"bones\": an array");
  const nlohmann::json& bones = json["bones"];
  for (size_t i = 0; i < bones.size(); ++i) {
    const nlohmann::json& bone = bones[i];
    if (!bone.is_object() || !bone.contains("source") || !bone.contains("target") ||
        !bone["source"].is_string() || !bone["target"].is_string()) {
      fail("bones[" + std::to_string(i) + "]: {\"source\": NAME, \"target\": NAME}");
    }
    map.bones.emplace_back(bone["source"].get<std::string>(), bone["target"].get<std::string>());
  }
  return map;
}

void WriteRetargetMap(const std::string& path, const RetargetMap& map) {
  nlohmann::json json;
  json["source_root"] = map.source_root;
  json["target_root"] = map.target_root;
  json["bones"] = nlohmann::json::array();
  for (const auto& [source, target] : map.bones)
    json["bones"].push_back({{"source", source}, {"target", target}});
  WriteJsonFile(path, json);
}

void ValidateRetargetMap(const RetargetMap& map, const Bvh& source, const Character& target) {
  const std::string where = Where(map);
  std::set<std::string> sources, targets;
  bool root_found = false;
  for (size_t i = 0; i < map.bones.size(); ++i) {
    const auto& [s, t] = map.bones[i];
    const std::string at = where + ": bones[" + std::to_string(i) + "]: ";
    if (FindBvhJoint(source, s) < 0) throw Error(at + "unknown source joint '" + s + "'");
    Chain chain;
    std::string why;
    if (!FindChain(target.skeleton, t, &chain, &why)) throw Error(at + why);
    if (!sources.insert(s).second) throw Error(at + "source joint '" + s + "' mapped twice");
    if (!targets.insert(t).second) throw Error(at + "target bone '" + t + "' mapped twice");
    root_found |= s == map.source_root && t == map.target_root;
  }
  if (!root_found) {
    throw Error(where + ": expected the roots '" + map.source_root + "' -> '" + map.target_root +
                "' among the bones");
  }
}

Motion RetargetMotion(const Bvh& source, const Character& target, const RetargetMap& map,
                      const RetargetOptions& options, RetargetReport* report) {
  ValidateRetargetMap(map, source, target);
  const Skeleton& skeleton = target.skeleton;
  if (source.motion.NumFrames() == 0) throw Error(Where(map) + ": the BVH has no frames");
  if (target.rest_dofs.size() != skeleton.NumDofs())
    throw Error("retarget: the target's rest DOFs do not match its skeleton");

  // Resolve the pairs; order them by the target chain's first joint so parents come first.
  const int n = static_cast<int>(map.bones.size());
  std::vector<int> source_joint(n);  // skeleton joint of the BVH joint's chain end
  std::vector<Chain> chain(n);
  std::vector<int> pair_of_joint(skeleton.NumJoints(), -1);  // chain end joint -> pair
  std::vector<int> pair_of_first(skeleton.NumJoints(), -1);  // chain first joint -> pair
  int root = -1;
  for (int i = 0; i < n; ++i) {
    source_joint[i] = source.bvh_joint_last[FindBvhJoint(source, map.bones[i].first)];
    std::string why;
    FindChain(skeleton, map.bones[i].second, &chain[i], &why);
    pair_of_joint[chain[i].joint[2]] = i;
    pair_of_first[chain[i].joint[0]] = i;
    if (map.bones[i].first == map.source_root) root = i;
  }
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return chain[a].joint[0] < chain[b].joint[0]; });

  // Nearest mapped ancestor of each pair in the target hierarchy.
  std::vector<int> parent(n, -1);
  for (int i = 0; i < n; ++i) {
    for (int j = skeleton.joints[chain[i].joint[0]].parent; j >= 0; j = skeleton.joints[j].parent) {
      if (pair_of_joint[j] >= 0) {
        parent[i] = pair_of_joint[j];
        break;
      }
    }
  }
  if (parent[root] >= 0) throw Error(Where(map) + ": the target root has a mapped ancestor");

  // Reference poses.
  const std::vector<RigidTransformd> target_rest = Pose(skeleton, target.rest_dofs);
  const Eigen::VectorXd source_reference_dofs =
      options.reference == RetargetReference::kFirstFrame
          ? source.motion.frames[0]
          : Eigen::VectorXd::Zero(source.skeleton.NumDofs());
  const std::vector<RigidTransformd> source_reference =
      Pose(source.skeleton, source_reference_dofs);
  const std::vector<RigidTransformd> source_first = Pose(source.skeleton, source.motion.frames[0]);

  // Rest alignments.
  constexpr double kMinBoneLengthMm = 1.0;
  std::vector<int> aim(n, -1);
  std::vector<Eigen::Matrix3d> align(n, Eigen::Matrix3d::Identity());
  for (int i : order) {
    if (i == root) continue;
    double best = kMinBoneLengthMm;
    Eigen::Vector3d best_source, best_target;
    for (int c = 0; c < n; ++c) {
      if (parent[c] != i) continue;
      const Eigen::Vector3d s = source_reference[source_joint[c]].translation -
                                source_reference[source_joint[i]].translation;
      const Eigen::Vector3d t =
          target_rest[chain[c].joint[2]].translation - target_rest[chain[i].joint[2]].translation;
      const double length = std::min(s.norm(), t.norm());
      if (length > best) {
        best = length;
        aim[i] = c;
        best_source = s;
        best_target = t;
      }
    }
    if (aim[i] >= 0) {
      align[i] = Eigen::Quaterniond::FromTwoVectors(best_target, best_source).toRotationMatrix();
    } else if (parent[i] >= 0) {
      align[i] = align[parent[i]];  // parents come first in `order`
    }
  }

  // Root translation: prismatic joints above the root chain, with their world directions.
  std::vector<int> translation_joints;
  for (int j = skeleton.joints[chain[root].joint[0]].parent; j >= 0;
       j = skeleton.joints[j].parent) {
    if (skeleton.joints[j].type != JointType::kPrismatic) {
      throw Error(Where(map) + ": expected only prismatic joints above the target root, found '" +
                  skeleton.joints[j].name + "'");
    }
    translation_joints.push_back(j);
  }
  std::vector<Eigen::Vector3d> translation_axis;
  for (int j : translation_joints) {
    translation_axis.push_back(target_rest[j].rotation * skeleton.joints[j].axis);
    if (skeleton.drivers()[j].size() != 1 || skeleton.drivers()[j][0].weight == 0)
      throw Error("retarget: root translation joint '" + skeleton.joints[j].name +
                  "' needs exactly one DOF");
  }
  for (size_t a = 0; a < translation_axis.size(); ++a) {
    for (size_t b = a + 1; b < translation_axis.size(); ++b) {
      if (std::abs(translation_axis[a].dot(translation_axis[b])) > 1e-9)
        throw Error("retarget: the target root's translation axes are not orthogonal");
    }
  }
  double scale = options.translation_scale;
  if (!(scale > 0)) {
    double target_low = INFINITY, source_low = INFINITY;
    for (int i = 0; i < n; ++i) {
      target_low = std::min(target_low, target_rest[chain[i].joint[2]].translation.y());
      source_low = std::min(source_low, source_first[source_joint[i]].translation.y());
    }
    const double target_height = target_rest[chain[root].joint[2]].translation.y() - target_low;
    const double source_height = source_first[source_joint[root]].translation.y() - source_low;
    if (!(target_height > kMinBoneLengthMm && source_height > kMinBoneLengthMm))
      throw Error(Where(map) + ": cannot measure hip heights for the translation scale");
    scale = target_height / source_height;
  }
  const Eigen::Vector3d source_root_first = source_first[source_joint[root]].translation;

  if (report) {
    report->translation_scale = scale;
    report->aim = aim;
    report->parent = parent;
    report->alignment = align;
  }

  Motion motion;
  motion.fps = source.motion.fps;
  std::vector<Eigen::Vector3d> previous_euler(n);
  std::vector<Eigen::Matrix3d> wanted(n);
  std::vector<RigidTransformd> source_pose;
  std::vector<Eigen::Matrix3d> rotation(skeleton.NumJoints());
  const auto& drivers = skeleton.drivers();
  for (int f = options.drop_first_frame ? 1 : 0; f < source.motion.NumFrames(); ++f) {
    ComputeWorldFromJoint(source.skeleton, source.motion.frames[f].data(), &source_pose);
    for (int i = 0; i < n; ++i) {
      const int s = source_joint[i];
      wanted[i] = source_pose[s].rotation * source_reference[s].rotation.transpose() * align[i] *
                  target_rest[chain[i].joint[2]].rotation;
    }
    Eigen::VectorXd dofs = target.rest_dofs;
    const Eigen::Vector3d displacement =
        scale * (source_pose[source_joint[root]].translation - source_root_first);
    for (size_t k = 0; k < translation_joints.size(); ++k) {
      const auto& driver = drivers[translation_joints[k]][0];
      dofs[driver.dof] += translation_axis[k].dot(displacement) / driver.weight;
    }
    // One top-down pass: a chain's DOFs are set when its first joint is reached, from the
    // parent's posed rotation.
    for (int j = 0; j < skeleton.NumJoints(); ++j) {
      const Joint& joint = skeleton.joints[j];
      const Eigen::Matrix3d parent_rotation =
          joint.parent < 0 ? Eigen::Matrix3d::Identity() : rotation[joint.parent];
      if (pair_of_first[j] >= 0) {
        const int i = pair_of_first[j];
        const Eigen::Matrix3d local =
            joint.orientation.transpose() * parent_rotation.transpose() * wanted[i];
        const bool continuous = options.unwrap_euler && !motion.frames.empty();
        const Eigen::Vector3d euler = EulerNear(local, continuous ? &previous_euler[i] : nullptr);
        previous_euler[i] = euler;
        for (int k = 0; k < 3; ++k) dofs[chain[i].dof[k]] = euler[2 - k] / chain[i].weight[k];
      }
      Eigen::Matrix3d r = parent_rotation * joint.orientation;
      if (joint.type == JointType::kRevolute) {
        double p = 0;
        for (const auto& driver : drivers[j]) p += driver.weight * dofs[driver.dof];
        r = r * RotationAboutUnitAxis<double>(joint.axis, p);
      }
      rotation[j] = r;
    }
    motion.frames.push_back(std::move(dofs));
    motion.frame_ids.push_back(
        f < static_cast<int>(source.motion.frame_ids.size()) ? source.motion.frame_ids[f] : f);
  }
  return motion;
}

}  // namespace deepcap
