// Retargeting BVH motion capture onto a character's skeleton by transferring bone rotations
// (not positions), so the character keeps its own bone lengths.
//
// Scheme (per mapped pair: source BVH joint s, target bone b):
//   * Reference poses: the source at its reference frame (the file's frame 0 — CMU's inserted
//     T-pose — or the zero-rotation pose, per map) and the target at its rest DOFs.
//   * Facing F: the turn about y (a multiple of 90 degrees) that best takes the target's rest
//     joint positions, relative to its root, onto the source's reference ones: identity when both
//     face +z (CMU, Vicon and Mixamo files; BCN_Epileptic), a half turn for the DDC actor (-z).
//   * Rest alignment A_b, computed once: F followed by the minimal rotation taking the turned
//     target rest bone direction (b -> its aim child) to the source's reference direction (s ->
//     the same child's source joint). The aim child is, among b's mapped children (nearest mapped
//     descendants in the target hierarchy), the one whose shorter of the two reference bone
//     lengths is longest; children with either length under 1 mm (CMU's zero-length joints) do
//     not count. Bones without an aim child (leaves, the hands' zero-length joints) take their
//     nearest mapped ancestor's A; the root takes F.
//     This is what makes a T-pose capture drive a character whose arms hang down at rest.
//   * Per frame: dR_s = R_s(frame) * R_s(reference)^-1 (world rotations from forward
//     kinematics), and the target's wanted world rotation Q_b = dR_s * A_b * Q_b(rest). So b's
//     direction to its aim child equals the source's exactly when the joints in between are
//     rigid (unmapped joints of the target keep their rest local rotations).
//   * Q_b becomes DOFs in one of two ways:
//       - every target bone an Euler ZYX chain (b_rz, b_ry, b with one DOF each, as assimp
//         skeletons are): closed form, top-down: local = O_b^-1 * Q_parent^-1 * Q_b with
//         Q_parent the posed world rotation of the chain's parent and O_b the chain's fixed
//         `orientation`, decomposed as Rz(b_rz) * Ry(b_ry) * Rx(b_rx);
//       - otherwise (Skeletool skeletons: one-axis joints in any order, DOFs shared by several
//         joints, limits): a bone is any revolute joint, and the rotation DOFs above the mapped
//         joints are solved together per frame by damped Gauss-Newton, started from the previous
//         frame's solution: residuals log(Q_b(dofs) * Q_b^-1) and the aim direction's error per
//         bone (radians), within the DOFs' limits.
//   * Root translation: the source root's displacement from the file's frame 0, scaled by
//     target hip height / source hip height (root height above the lowest mapped joint, target
//     at rest, source at frame 0, along y), moves the target root joint: the translation DOFs
//     (prismatic joints above the root with no revolute joint above them; metres through weight
//     1000) are set so the root joint lands at its rest position plus that displacement.
//
// Conventions: datasets/retarget/ holds one map file per source convention (CMU, Vicon or
// MotionBuilder, Mixamo) and target character; SelectRetargetMap picks the one whose joint names
// a BVH has.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "io/bvh.h"
#include "model/character.h"
#include "model/motion.h"

namespace deepcap {

enum class RetargetReference {
  kFirstFrame,  // the file's frame 0 (CMU: a T-pose inserted before the capture)
  kZeroPose,    // all BVH rotations zero (the skeleton's offsets)
};

// JSON file:
//   {"convention": "cmu", "source_root": "Hips", "target_root": "B_Root_Pelvis_L",
//    "reference": "first_frame" | "zero_pose", "drop_first_frame": true,
//    "bones": [{"source": "Hips", "target": "B_Root_Pelvis_L"},
//              {"source": "LeftHandIndex1", "target": "...", "optional": true}, ...],
//    "description": "optional, ignored"}
// Source names match a BVH joint of that name or one with any namespace prefix
// ("mixamorig:Hips" matches "Hips"). An optional pair is dropped when the BVH lacks its joint.
struct RetargetMap {
  std::vector<std::pair<std::string, std::string>> bones;  // source BVH joint -> target bone
  std::set<std::string> optional;                          // source joints that may be absent
  std::string source_root, target_root;                    // must be one of the pairs
  std::string convention;  // the source convention's name; default: the file's stem
  // How the convention's files are laid out (defaults: CMU's).
  RetargetReference reference = RetargetReference::kFirstFrame;
  bool drop_first_frame = true;  // CMU files' inserted T-pose frame 0
  std::string path;              // the file it came from, named in errors; empty when built in code
};

// Throws Error "PATH: expected ..." on malformed files (names are checked against skeletons by
// ValidateRetargetMap).
RetargetMap ReadRetargetMap(const std::string& path);
void WriteRetargetMap(const std::string& path, const RetargetMap& map);

// Index into source.bvh_joint_names of the joint `name` names: the exact name, else the one
// joint named "<prefix>:<name>"; -1 when there is none. Throws Error when several joints match.
int FindRetargetSourceJoint(const Bvh& source, const std::string& name);

// `map` without the optional pairs whose source joint `source` lacks.
RetargetMap ResolveOptionalBones(const RetargetMap& map, const Bvh& source);

// Throws Error naming map.path and the offending name: a required source joint missing from the
// BVH, a target bone that is neither an Euler ZYX chain (b_rz, b_ry, b with one DOF each) nor a
// revolute joint of the target, a name mapped twice, or roots that are not a mapped pair.
void ValidateRetargetMap(const RetargetMap& map, const Bvh& source, const Character& target);

// Whether every target bone of `map` is a bone of `target` (an Euler chain or a revolute joint):
// the map is one for this character.
bool RetargetMapFitsTarget(const RetargetMap& map, const Character& target);

// The maps shipped with the project: datasets/retarget/*.json, sorted.
std::vector<std::string> ShippedRetargetMaps();

// Among the map files `candidates`, those that fit `target` and whose required source joints
// `source` has; the one mapping the most pairs (the first file on a tie). Throws one Error naming
// `source_path` when none does: the BVH joints no tried map names and, per map tried, the
// joints it missed; or, when no candidate fits the target, the maps tried.
RetargetMap SelectRetargetMap(const Bvh& source, const std::string& source_path,
                              const Character& target, const std::vector<std::string>& candidates);

struct RetargetOptions {
  std::optional<bool> drop_first_frame;  // unset: the map's
  // Makes each bone's Euler angles continuous across frames: of the two ZYX solutions, shifted
  // by multiples of 2 pi, the one closest to the previous frame's angles (closed form; the joint
  // solve is continuous by starting from the previous frame).
  bool unwrap_euler = true;
  std::optional<RetargetReference> reference;  // unset: the map's
  double translation_scale = 0.0;  // source -> target root displacement; 0: hip height ratio
  int max_iterations = 30;         // joint solve, per frame
};

struct RetargetReport {
  double translation_scale = 0.0;
  // Per mapped pair (index into the resolved map's bones), the pair whose direction it aims at,
  // -1 for none.
  std::vector<int> aim;
  std::vector<int> parent;                 // nearest mapped ancestor in the target, -1 for the root
  std::vector<Eigen::Matrix3d> alignment;  // per pair, the rest alignment A (world frame)
  int facing_quarter_turns = 0;            // F = Ry(quarter turns * 90 degrees)
  bool joint_solve = false;                // false: closed form (Euler chains)
  // Joint solve: the mean and largest per-bone rotation error over all frames (degrees).
  double mean_rotation_error_deg = 0.0, max_rotation_error_deg = 0.0;
  RetargetMap map;  // the map used, optional pairs resolved
};

// The source's frames (less frame 0 with drop_first_frame) as DOF vectors of target.skeleton;
// unmapped DOFs keep target.rest_dofs. fps and frame ids come from the BVH.
Motion RetargetMotion(const Bvh& source, const Character& target, const RetargetMap& map,
                      const RetargetOptions& options = {}, RetargetReport* report = nullptr);

// Reads the BVH at `bvh_path` and retargets it with the map file `map_path`, or, when it is
// empty, the shipped map SelectRetargetMap picks. `map_used` receives the map's path.
Motion RetargetBvhFile(const std::string& bvh_path, const Character& target,
                       const std::string& map_path, std::string* map_used = nullptr);

}  // namespace deepcap
