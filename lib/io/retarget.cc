#include "io/retarget.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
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

// A target bone: an Euler chain (closed form) or any revolute joint (joint solve).
struct TargetBone {
  bool is_chain = false;
  Chain chain;
  int joint = -1;  // the chain's last joint, or the revolute joint: its world frame is the bone's
  int first = -1;  // the chain's first joint, or the joint
};

bool FindTargetBone(const Skeleton& skeleton, const std::string& name, TargetBone* bone,
                    std::string* why) {
  if (FindChain(skeleton, name, &bone->chain, why)) {
    bone->is_chain = true;
    bone->joint = bone->chain.joint[2];
    bone->first = bone->chain.joint[0];
    return true;
  }
  const int j = skeleton.FindJoint(name);
  if (j < 0) return false;  // `why` names the unknown bone
  if (skeleton.joints[j].type != JointType::kRevolute) {
    *why = "target bone '" + name + "' is not a chain " + name + "_rz, " + name + "_ry, " + name +
           " nor a revolute joint";
    return false;
  }
  bone->is_chain = false;
  bone->joint = bone->first = j;
  return true;
}

// "a, b, c" of at most `limit` names, then "... (N in all)".
std::string NameList(const std::vector<std::string>& names, size_t limit = 12) {
  std::string out;
  for (size_t i = 0; i < names.size() && i < limit; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > limit) out += ", ... (" + std::to_string(names.size()) + " in all)";
  return out;
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Required source joints of `map` that `source` lacks.
std::vector<std::string> MissingSources(const RetargetMap& map, const Bvh& source) {
  std::vector<std::string> missing;
  for (const auto& [s, t] : map.bones) {
    if (!map.optional.count(s) && FindRetargetSourceJoint(source, s) < 0) missing.push_back(s);
  }
  return missing;
}

// Rotation by quarter_turns * 90 degrees about y, exactly (entries 0 and +-1).
Eigen::Matrix3d QuarterTurnsAboutY(int quarter_turns) {
  static const int kCos[4] = {1, 0, -1, 0}, kSin[4] = {0, 1, 0, -1};
  const int k = ((quarter_turns % 4) + 4) % 4;
  Eigen::Matrix3d r;
  r << kCos[k], 0, kSin[k], 0, 1, 0, -kSin[k], 0, kCos[k];
  return r;
}

// Axis-angle vector of a rotation matrix (its logarithm).
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// The joint solve of one frame: the rotation DOFs above the mapped joints, so each mapped joint's
// world rotation and aim direction come as close as they can to the wanted ones (damped
// Gauss-Newton with the DOFs' limits, from the previous frame's solution).
class JointSolver final {
 public:
  JointSolver(const Skeleton& skeleton, const Eigen::VectorXd& rest,
              const std::vector<int>& bone_joint, const std::vector<int>& aim)
      : skeleton_(skeleton), rest_(rest), bone_joint_(bone_joint), aim_(aim) {
    const int joints = skeleton.NumJoints();
    std::vector<char> above(joints, 0);  // ancestor-or-self of a mapped joint
    for (int j : bone_joint)
      for (int a = j; a >= 0 && !above[a]; a = skeleton.joints[a].parent) above[a] = 1;
    column_.assign(skeleton.NumDofs(), -1);
    for (int d = 0; d < skeleton.NumDofs(); ++d) {
      const Dof& dof = skeleton.dofs[d];
      bool revolute = !dof.joints.empty(), useful = false;
      for (const DofJoint& dj : dof.joints) {
        revolute &= skeleton.joints[dj.joint].type == JointType::kRevolute;
        useful |= above[dj.joint] && dj.weight != 0;
      }
      if (revolute && useful) {
        column_[d] = static_cast<int>(unknowns_.size());
        unknowns_.push_back(d);
      }
    }
    rows_ = 0;
    for (size_t i = 0; i < bone_joint.size(); ++i) rows_ += aim[i] >= 0 ? 6 : 3;
  }

  int NumUnknowns() const { return static_cast<int>(unknowns_.size()); }

  // Solves `dofs` (its unknowns start where they are) for the wanted world rotations and aim
  // directions (unit, world) of the bones; returns the final cost.
  double Solve(const std::vector<Eigen::Matrix3d>& wanted,
               const std::vector<Eigen::Vector3d>& aim_dir, int max_iterations,
               Eigen::VectorXd* dofs) {
    const int m = NumUnknowns();
    Eigen::VectorXd r(rows_);
    Eigen::MatrixXd jacobian(rows_, m);
    double cost = Evaluate(*dofs, wanted, aim_dir, &r, &jacobian);
    double damping = 1e-4;
    Eigen::VectorXd trial = *dofs;
    for (int iteration = 0; iteration < max_iterations; ++iteration) {
      Eigen::MatrixXd h = jacobian.transpose() * jacobian;
      Eigen::VectorXd g = jacobian.transpose() * r;
      for (int k = 0; k < m; ++k) {  // a faint pull to the rest pose keeps unused DOFs defined
        h(k, k) += kRestWeight;
        g[k] += kRestWeight * ((*dofs)[unknowns_[k]] - rest_[unknowns_[k]]);
      }
      bool improved = false, converged = false;
      while (!improved && damping < 1e8) {
        Eigen::MatrixXd damped = h;
        damped.diagonal() += damping * (h.diagonal().array() + 1e-9).matrix();
        const Eigen::VectorXd delta = -damped.ldlt().solve(g);
        trial = *dofs;
        for (int k = 0; k < m; ++k) {
          const Dof& dof = skeleton_.dofs[unknowns_[k]];
          double& x = trial[unknowns_[k]];
          x += delta[k];
          if (dof.has_limits) x = std::clamp(x, dof.lower, dof.upper);
        }
        Eigen::VectorXd trial_r(rows_);
        Eigen::MatrixXd trial_jacobian(rows_, m);
        const double trial_cost = Evaluate(trial, wanted, aim_dir, &trial_r, &trial_jacobian);
        if (trial_cost < cost) {
          improved = true;
          converged = (trial - *dofs).cwiseAbs().maxCoeff() < 1e-10 ||
                      cost - trial_cost < 1e-14 * (1 + cost);
          *dofs = trial;
          r = trial_r;
          jacobian = trial_jacobian;
          damping = std::max(damping * 0.3, 1e-9);
          cost = trial_cost;
        } else {
          damping *= 10;
        }
      }
      if (!improved || converged) break;
    }
    return cost;
  }

 private:
  static constexpr double kRestWeight = 1e-6;

  // Residuals (rotation logs, aim direction errors) and their Jacobian; returns half the squared
  // norm plus the rest pull.
  double Evaluate(const Eigen::VectorXd& dofs, const std::vector<Eigen::Matrix3d>& wanted,
                  const std::vector<Eigen::Vector3d>& aim_dir, Eigen::VectorXd* r,
                  Eigen::MatrixXd* jacobian) {
    ComputeWorldFromJoint(skeleton_, dofs.data(), &pose_);
    jacobian->setZero();
    const auto& drivers = skeleton_.drivers();
    // Adds row block `row` += weight * d(joint parameter j) contributions for every unknown
    // driving j.
    auto add = [&](int row, int j, const Eigen::Vector3d& derivative) {
      for (const Skeleton::Driver& driver : drivers[j]) {
        const int c = column_[driver.dof];
        if (c >= 0) jacobian->block<3, 1>(row, c) += driver.weight * derivative;
      }
    };
    auto world_axis = [&](int j) -> Eigen::Vector3d {
      return pose_[j].rotation * skeleton_.joints[j].axis;
    };
    int row = 0;
    for (size_t i = 0; i < bone_joint_.size(); ++i) {
      const int t = bone_joint_[i];
      // The logarithm's derivative by a joint angle is taken as the joint's world axis: exact at
      // zero error, and enough for Gauss-Newton to get there.
      r->segment<3>(row) = RotationLog(pose_[t].rotation * wanted[i].transpose());
      for (int j = t; j >= 0; j = skeleton_.joints[j].parent)
        if (skeleton_.joints[j].type == JointType::kRevolute) add(row, j, world_axis(j));
      row += 3;
      if (aim_[i] < 0) continue;
      const int c = bone_joint_[aim_[i]];
      const Eigen::Vector3d v = pose_[c].translation - pose_[t].translation;
      const double length = std::max(v.norm(), 1e-9);
      const Eigen::Vector3d direction = v / length;
      r->segment<3>(row) = direction - aim_dir[i];
      const Eigen::Matrix3d project =
          (Eigen::Matrix3d::Identity() - direction * direction.transpose()) / length;
      ancestor_of_bone_.assign(skeleton_.NumJoints(), 0);
      for (int j = t; j >= 0; j = skeleton_.joints[j].parent) ancestor_of_bone_[j] = 1;
      for (int j = c; j >= 0; j = skeleton_.joints[j].parent) {
        if (skeleton_.joints[j].type != JointType::kRevolute) continue;
        const Eigen::Vector3d a = world_axis(j);
        Eigen::Vector3d dv = a.cross(pose_[c].translation - pose_[j].translation);
        if (ancestor_of_bone_[j]) dv -= a.cross(pose_[t].translation - pose_[j].translation);
        add(row, j, project * dv);
      }
      row += 3;
    }
    double cost = 0.5 * r->squaredNorm();
    for (int d : unknowns_) cost += 0.5 * kRestWeight * std::pow(dofs[d] - rest_[d], 2);
    return cost;
  }

  const Skeleton& skeleton_;
  const Eigen::VectorXd& rest_;
  std::vector<int> bone_joint_, aim_;
  std::vector<int> unknowns_;  // DOF indices
  std::vector<int> column_;    // per DOF, its column or -1
  int rows_ = 0;
  std::vector<RigidTransformd> pose_;
  std::vector<char> ancestor_of_bone_;
};

}  // namespace

RetargetMap ReadRetargetMap(const std::string& path) {
  const nlohmann::json json = ReadJsonFile(path);
  auto fail = [&](const std::string& what) -> void { throw Error(path + ": expected " + what); };
  if (!json.is_object()) fail("a JSON object with \"source_root\", \"target_root\", \"bones\"");
  RetargetMap map;
  map.path = path;
  map.convention = Stem(path);
  for (const char* key : {"source_root", "target_root"}) {
    if (!json.contains(key) || !json[key].is_string()) fail(std::string("\"") + key + "\": a name");
  }
  map.source_root = json["source_root"].get<std::string>();
  map.target_root = json["target_root"].get<std::string>();
  if (json.contains("convention")) {
    if (!json["convention"].is_string()) fail("\"convention\": a name");
    map.convention = json["convention"].get<std::string>();
  }
  if (json.contains("reference")) {
    const nlohmann::json& reference = json["reference"];
    if (reference == "first_frame") {
      map.reference = RetargetReference::kFirstFrame;
    } else if (reference == "zero_pose") {
      map.reference = RetargetReference::kZeroPose;
    } else {
      fail("\"reference\": \"first_frame\" or \"zero_pose\"");
    }
  }
  if (json.contains("drop_first_frame")) {
    if (!json["drop_first_frame"].is_boolean()) fail("\"drop_first_frame\": true or false");
    map.drop_first_frame = json["drop_first_frame"].get<bool>();
  }
  if (!json.contains("bones") || !json["bones"].is_array()) fail("\"bones\": an array");
  const nlohmann::json& bones = json["bones"];
  for (size_t i = 0; i < bones.size(); ++i) {
    const nlohmann::json& bone = bones[i];
    if (!bone.is_object() || !bone.contains("source") || !bone.contains("target") ||
        !bone["source"].is_string() || !bone["target"].is_string() ||
        (bone.contains("optional") && !bone["optional"].is_boolean())) {
      fail("bones[" + std::to_string(i) +
           "]: {\"source\": NAME, \"target\": NAME[, \"optional\": true]}");
    }
    map.bones.emplace_back(bone["source"].get<std::string>(), bone["target"].get<std::string>());
    if (bone.value("optional", false)) map.optional.insert(map.bones.back().first);
  }
  return map;
}

void WriteRetargetMap(const std::string& path, const RetargetMap& map) {
  nlohmann::json json;
  if (!map.convention.empty()) json["convention"] = map.convention;
  json["source_root"] = map.source_root;
  json["target_root"] = map.target_root;
  json["reference"] = map.reference == RetargetReference::kFirstFrame ? "first_frame" : "zero_pose";
  json["drop_first_frame"] = map.drop_first_frame;
  json["bones"] = nlohmann::json::array();
  for (const auto& [source, target] : map.bones) {
    nlohmann::json bone = {{"source", source}, {"target", target}};
    if (map.optional.count(source)) bone["optional"] = true;
    json["bones"].push_back(bone);
  }
  WriteJsonFile(path, json);
}

int FindRetargetSourceJoint(const Bvh& source, const std::string& name) {
  const auto& names = source.bvh_joint_names;
  const auto exact = std::find(names.begin(), names.end(), name);
  if (exact != names.end()) return static_cast<int>(exact - names.begin());
  int found = -1;
  const std::string suffix = ":" + name;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n.size() <= suffix.size() || n.compare(n.size() - suffix.size(), suffix.size(), suffix))
      continue;
    if (found >= 0) {
      throw Error("BVH joint name '" + name + "' is ambiguous: '" + names[found] + "' and '" + n +
                  "'");
    }
    found = static_cast<int>(i);
  }
  return found;
}

RetargetMap ResolveOptionalBones(const RetargetMap& map, const Bvh& source) {
  RetargetMap resolved = map;
  resolved.bones.clear();
  for (const auto& pair : map.bones) {
    if (map.optional.count(pair.first) && FindRetargetSourceJoint(source, pair.first) < 0) continue;
    resolved.bones.push_back(pair);
  }
  return resolved;
}

void ValidateRetargetMap(const RetargetMap& map, const Bvh& source, const Character& target) {
  const std::string where = Where(map);
  std::set<std::string> sources, targets;
  bool root_found = false;
  for (size_t i = 0; i < map.bones.size(); ++i) {
    const auto& [s, t] = map.bones[i];
    const std::string at = where + ": bones[" + std::to_string(i) + "]: ";
    if (!sources.insert(s).second) throw Error(at + "source joint '" + s + "' mapped twice");
    if (!targets.insert(t).second) throw Error(at + "target bone '" + t + "' mapped twice");
    TargetBone bone;
    std::string why;
    if (!FindTargetBone(target.skeleton, t, &bone, &why)) throw Error(at + why);
    if (FindRetargetSourceJoint(source, s) < 0) {
      if (map.optional.count(s)) continue;
      throw Error(at + "unknown source joint '" + s + "'");
    }
    root_found |= s == map.source_root && t == map.target_root;
  }
  if (!root_found) {
    throw Error(where + ": expected the roots '" + map.source_root + "' -> '" + map.target_root +
                "' among the bones");
  }
}

bool RetargetMapFitsTarget(const RetargetMap& map, const Character& target) {
  for (const auto& pair : map.bones) {
    TargetBone bone;
    std::string why;
    if (!FindTargetBone(target.skeleton, pair.second, &bone, &why)) return false;
  }
  return !map.bones.empty();
}

std::vector<std::string> ShippedRetargetMaps() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(DEEPCAP_SOURCE_DIR) / "datasets" / "retarget";
  std::vector<std::string> paths;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".json") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

RetargetMap SelectRetargetMap(const Bvh& source, const std::string& source_path,
                              const Character& target, const std::vector<std::string>& candidates) {
  std::vector<RetargetMap> tried;
  std::vector<std::string> other_targets, tried_text;
  int best = -1;
  size_t best_pairs = 0;
  for (const std::string& path : candidates) {
    RetargetMap map = ReadRetargetMap(path);
    if (!RetargetMapFitsTarget(map, target)) {
      other_targets.push_back(Stem(path));
      continue;
    }
    const std::vector<std::string> missing = MissingSources(map, source);
    tried_text.push_back(Stem(path) +
                         (missing.empty() ? "" : " (lacks " + NameList(missing, 4) + ")"));
    if (missing.empty()) {
      const size_t pairs = ResolveOptionalBones(map, source).bones.size();
      if (best < 0 || pairs > best_pairs) {
        best = static_cast<int>(tried.size());
        best_pairs = pairs;
      }
    }
    tried.push_back(std::move(map));
  }
  if (best >= 0) return tried[best];
  const std::string hint = "; give a map with --retarget_map (datasets/retarget/README.md)";
  if (tried.empty()) {
    throw Error(source_path + ": no retargeting map is for the character " +
                (target.source_path.empty() ? std::string("given") : target.source_path) +
                " (tried " + (other_targets.empty() ? "none" : NameList(other_targets)) + ")" +
                hint);
  }
  // The BVH's joints (End Sites aside) that no tried map names: what makes the convention unknown.
  std::vector<std::string> unknown;
  for (size_t j = 0; j < source.bvh_joint_names.size(); ++j) {
    const std::string& name = source.bvh_joint_names[j];
    if (name.size() > 4 && name.compare(name.size() - 4, 4, "_End") == 0) continue;
    bool named = false;
    for (const RetargetMap& map : tried) {
      for (const auto& pair : map.bones) {
        if (FindRetargetSourceJoint(source, pair.first) == static_cast<int>(j)) named = true;
      }
    }
    if (!named) unknown.push_back(name);
  }
  throw Error(source_path + ": unknown joint naming convention: no map names its joints " +
              NameList(unknown) + "; maps tried: " + NameList(tried_text, 100) + hint);
}

Motion RetargetMotion(const Bvh& source, const Character& target, const RetargetMap& map_in,
                      const RetargetOptions& options, RetargetReport* report) {
  ValidateRetargetMap(map_in, source, target);
  const RetargetMap map = ResolveOptionalBones(map_in, source);
  const Skeleton& skeleton = target.skeleton;
  if (source.motion.NumFrames() == 0) throw Error(Where(map) + ": the BVH has no frames");
  if (target.rest_dofs.size() != skeleton.NumDofs())
    throw Error("retarget: the target's rest DOFs do not match its skeleton");
  const bool drop_first_frame = options.drop_first_frame.value_or(map.drop_first_frame);
  const RetargetReference reference = options.reference.value_or(map.reference);

  // Resolve the pairs; order them by the target bone's first joint so parents come first.
  const int n = static_cast<int>(map.bones.size());
  std::vector<int> source_joint(n);  // skeleton joint of the BVH joint's chain end
  std::vector<TargetBone> bone(n);
  std::vector<int> bone_joint(n);                            // the bone's frame joint
  std::vector<int> pair_of_joint(skeleton.NumJoints(), -1);  // bone joint -> pair
  std::vector<int> pair_of_first(skeleton.NumJoints(), -1);  // chain first joint -> pair
  int root = -1;
  bool closed_form = true;
  for (int i = 0; i < n; ++i) {
    source_joint[i] = source.bvh_joint_last[FindRetargetSourceJoint(source, map.bones[i].first)];
    std::string why;
    FindTargetBone(skeleton, map.bones[i].second, &bone[i], &why);
    closed_form &= bone[i].is_chain;
    bone_joint[i] = bone[i].joint;
    pair_of_joint[bone[i].joint] = i;
    pair_of_first[bone[i].first] = i;
    if (map.bones[i].first == map.source_root) root = i;
  }
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return bone[a].first < bone[b].first; });

  // Nearest mapped ancestor of each pair in the target hierarchy.
  std::vector<int> parent(n, -1);
  for (int i = 0; i < n; ++i) {
    for (int j = skeleton.joints[bone[i].first].parent; j >= 0; j = skeleton.joints[j].parent) {
      if (pair_of_joint[j] >= 0) {
        parent[i] = pair_of_joint[j];
        break;
      }
    }
  }

  // Reference poses.
  const std::vector<RigidTransformd> target_rest = Pose(skeleton, target.rest_dofs);
  const Eigen::VectorXd source_reference_dofs =
      reference == RetargetReference::kFirstFrame
          ? source.motion.frames[0]
          : Eigen::VectorXd::Zero(source.skeleton.NumDofs());
  const std::vector<RigidTransformd> source_reference =
      Pose(source.skeleton, source_reference_dofs);
  const std::vector<RigidTransformd> source_first = Pose(source.skeleton, source.motion.frames[0]);
  auto target_at = [&](int i) -> const Eigen::Vector3d& {
    return target_rest[bone_joint[i]].translation;
  };
  auto source_at = [&](int i) -> const Eigen::Vector3d& {
    return source_reference[source_joint[i]].translation;
  };

  // Facing: the quarter turn about y that best takes the target's rest layout onto the source's.
  int quarter_turns = 0;
  double best_agreement = -INFINITY;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d turn = QuarterTurnsAboutY(k);
    double agreement = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d s = source_at(i) - source_at(root), t = target_at(i) - target_at(root);
      agreement += (s / std::max(s.norm(), 1.0)).dot(turn * t / std::max(t.norm(), 1.0));
    }
    if (agreement > best_agreement + 1e-9) {
      best_agreement = agreement;
      quarter_turns = k;
    }
  }
  const Eigen::Matrix3d facing = QuarterTurnsAboutY(quarter_turns);

  // Rest alignments.
  constexpr double kMinBoneLengthMm = 1.0;
  std::vector<int> aim(n, -1);
  std::vector<Eigen::Matrix3d> align(n, facing);
  for (int i : order) {
    if (i == root) continue;
    double best = kMinBoneLengthMm;
    Eigen::Vector3d best_source, best_target;
    for (int c = 0; c < n; ++c) {
      if (parent[c] != i) continue;
      const Eigen::Vector3d s = source_at(c) - source_at(i);
      const Eigen::Vector3d t = target_at(c) - target_at(i);
      const double length = std::min(s.norm(), t.norm());
      if (length > best) {
        best = length;
        aim[i] = c;
        best_source = s;
        best_target = t;
      }
    }
    if (aim[i] >= 0) {
      // (Identity facing: the closed form's alignments stay those of the plain minimal rotation.)
      align[i] =
          quarter_turns == 0
              ? Eigen::Quaterniond::FromTwoVectors(best_target, best_source).toRotationMatrix()
              : Eigen::Quaterniond::FromTwoVectors(facing * best_target, best_source)
                        .toRotationMatrix() *
                    facing;
    } else if (parent[i] >= 0) {
      align[i] = align[parent[i]];  // parents come first in `order`
    }
  }

  // Root translation: the prismatic joints above the root with no revolute joint above them,
  // with their world directions.
  std::vector<int> translation_joints;
  {
    std::vector<int> above;
    for (int j = skeleton.joints[bone[root].first].parent; j >= 0; j = skeleton.joints[j].parent)
      above.push_back(j);
    for (auto it = above.rbegin(); it != above.rend(); ++it) {
      if (skeleton.joints[*it].type != JointType::kPrismatic) break;
      translation_joints.push_back(*it);
    }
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
      target_low = std::min(target_low, target_at(i).y());
      source_low = std::min(source_low, source_first[source_joint[i]].translation.y());
    }
    const double target_height = target_at(root).y() - target_low;
    const double source_height = source_first[source_joint[root]].translation.y() - source_low;
    if (!(target_height > kMinBoneLengthMm && source_height > kMinBoneLengthMm))
      throw Error(Where(map) + ": cannot measure hip heights for the translation scale");
    scale = target_height / source_height;
  }
  const Eigen::Vector3d source_root_first = source_first[source_joint[root]].translation;

  // The joint solve's wanted aim directions, in each bone's rest frame.
  std::vector<Eigen::Vector3d> aim_in_bone(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    if (aim[i] >= 0)
      aim_in_bone[i] = target_rest[bone_joint[i]].rotation.transpose() *
                       (target_at(aim[i]) - target_at(i)).normalized();
  }
  std::optional<JointSolver> solver;
  int yaw_dof = -1;  // the root chain's turn about the vertical, for the first frame's starts
  double yaw_weight = 1.0;
  if (!closed_form) {
    solver.emplace(skeleton, target.rest_dofs, bone_joint, aim);
    double best_vertical = 0.5;
    for (int d : RootChainDofs(skeleton)) {
      const Dof& dof = skeleton.dofs[d];
      if (dof.joints.size() != 1 || dof.has_limits || dof.joints[0].weight == 0) continue;
      const int j = dof.joints[0].joint;
      if (skeleton.joints[j].type != JointType::kRevolute) continue;
      const double vertical = std::abs((target_rest[j].rotation * skeleton.joints[j].axis).y());
      if (vertical > best_vertical) {
        best_vertical = vertical;
        yaw_dof = d;
        yaw_weight = dof.joints[0].weight;
      }
    }
  }

  Motion motion;
  motion.fps = source.motion.fps;
  std::vector<Eigen::Vector3d> previous_euler(n);
  std::vector<Eigen::Matrix3d> wanted(n);
  std::vector<Eigen::Vector3d> wanted_aim(n);
  std::vector<RigidTransformd> source_pose, posed;
  std::vector<Eigen::Matrix3d> rotation(skeleton.NumJoints());
  const auto& drivers = skeleton.drivers();
  Eigen::VectorXd previous_solution = target.rest_dofs;
  double error_sum = 0, error_max = 0;
  long error_count = 0;
  for (int f = drop_first_frame ? 1 : 0; f < source.motion.NumFrames(); ++f) {
    ComputeWorldFromJoint(source.skeleton, source.motion.frames[f].data(), &source_pose);
    for (int i = 0; i < n; ++i) {
      const int s = source_joint[i];
      wanted[i] = source_pose[s].rotation * source_reference[s].rotation.transpose() * align[i] *
                  target_rest[bone_joint[i]].rotation;
      wanted_aim[i] = wanted[i] * aim_in_bone[i];
    }
    Eigen::VectorXd dofs = target.rest_dofs;
    if (solver) {
      // Rotations only (translations stay at rest until the root is placed below), from the
      // previous frame's solution; the first frame gets more iterations to come from the rest.
      for (int d = 0; d < skeleton.NumDofs(); ++d) {
        bool rotation_only = !skeleton.dofs[d].joints.empty();
        for (const DofJoint& dj : skeleton.dofs[d].joints)
          rotation_only &= skeleton.joints[dj.joint].type == JointType::kRevolute;
        if (rotation_only) dofs[d] = previous_solution[d];
      }
      if (motion.frames.empty() && yaw_dof >= 0) {
        // The first frame starts from the rest pose, which may face away from the capture: a
        // solve from half a turn away gets stuck (the rotation error's logarithm is singular
        // there), so it starts from four headings and keeps the best.
        double best_cost = INFINITY;
        Eigen::VectorXd best = dofs;
        for (int k = 0; k < 4; ++k) {
          Eigen::VectorXd start = dofs;
          start[yaw_dof] += k * M_PI_2 / yaw_weight;
          const double cost =
              solver->Solve(wanted, wanted_aim, 10 * options.max_iterations, &start);
          if (cost < best_cost) {
            best_cost = cost;
            best = start;
          }
        }
        dofs = best;
      } else {
        solver->Solve(wanted, wanted_aim, options.max_iterations, &dofs);
      }
      previous_solution = dofs;
      ComputeWorldFromJoint(skeleton, dofs.data(), &posed);
      for (int i = 0; i < n; ++i) {
        const double degrees =
            Eigen::AngleAxisd(posed[bone_joint[i]].rotation * wanted[i].transpose()).angle() *
            180.0 / M_PI;
        error_sum += degrees;
        error_max = std::max(error_max, degrees);
        ++error_count;
      }
    } else {
      // One top-down pass: a chain's DOFs are set when its first joint is reached, from the
      // parent's posed rotation.
      for (int j = 0; j < skeleton.NumJoints(); ++j) {
        const Joint& joint = skeleton.joints[j];
        const Eigen::Matrix3d parent_rotation =
            joint.parent < 0 ? Eigen::Matrix3d::Identity() : rotation[joint.parent];
        if (pair_of_first[j] >= 0) {
          const int i = pair_of_first[j];
          const Chain& chain = bone[i].chain;
          const Eigen::Matrix3d local =
              joint.orientation.transpose() * parent_rotation.transpose() * wanted[i];
          const bool continuous = options.unwrap_euler && !motion.frames.empty();
          const Eigen::Vector3d euler = EulerNear(local, continuous ? &previous_euler[i] : nullptr);
          previous_euler[i] = euler;
          for (int k = 0; k < 3; ++k) dofs[chain.dof[k]] = euler[2 - k] / chain.weight[k];
        }
        Eigen::Matrix3d r = parent_rotation * joint.orientation;
        if (joint.type == JointType::kRevolute) {
          double p = 0;
          for (const auto& driver : drivers[j]) p += driver.weight * dofs[driver.dof];
          r = r * RotationAboutUnitAxis<double>(joint.axis, p);
        }
        rotation[j] = r;
      }
    }
    // The root joint lands at its rest position plus the scaled source displacement (rotations
    // above it move it: the DDC actor's pelvis hangs below its thorax; for BCN's root chain the
    // correction is exactly zero).
    Eigen::Vector3d displacement =
        scale * (source_pose[source_joint[root]].translation - source_root_first);
    ComputeWorldFromJoint(skeleton, dofs.data(), &posed);
    displacement += target_at(root) - posed[bone_joint[root]].translation;
    for (size_t k = 0; k < translation_joints.size(); ++k) {
      const auto& driver = drivers[translation_joints[k]][0];
      dofs[driver.dof] += translation_axis[k].dot(displacement) / driver.weight;
    }
    motion.frames.push_back(std::move(dofs));
    motion.frame_ids.push_back(
        f < static_cast<int>(source.motion.frame_ids.size()) ? source.motion.frame_ids[f] : f);
  }

  if (report) {
    report->translation_scale = scale;
    report->aim = aim;
    report->parent = parent;
    report->alignment = align;
    report->facing_quarter_turns = quarter_turns;
    report->joint_solve = !closed_form;
    report->mean_rotation_error_deg = error_count ? error_sum / error_count : 0.0;
    report->max_rotation_error_deg = error_max;
    report->map = map;
  }
  return motion;
}

Motion RetargetBvhFile(const std::string& bvh_path, const Character& target,
                       const std::string& map_path, std::string* map_used) {
  const Bvh bvh = ReadBvh(bvh_path);
  const RetargetMap map = map_path.empty()
                              ? SelectRetargetMap(bvh, bvh_path, target, ShippedRetargetMaps())
                              : ReadRetargetMap(map_path);
  if (map_used) *map_used = map.path;
  return RetargetMotion(bvh, target, map);
}

}  // namespace deepcap
