// Retargeting BVH motion capture onto a character's skeleton by transferring bone rotations
// (not positions), so the character keeps its own bone lengths.
//
// Scheme (per mapped pair: source BVH joint s, target bone b, i.e. the target's Euler chain
// b_rz, b_ry, b):
//   * Reference poses: the source at its reference frame (the file's frame 0 — CMU's inserted
//     T-pose — or the zero-rotation pose) and the target at its rest DOFs.
//   * Rest alignment A_b, computed once: the minimal rotation taking the target's rest bone
//     direction (b -> its aim child) to the source's reference direction (s -> the same child's
//     source joint). The aim child is, among b's mapped children (nearest mapped descendants in
//     the target hierarchy), the one whose shorter of the two reference bone lengths is longest;
//     children with either length under 1 mm (CMU's zero-length joints) do not count. Bones
//     without an aim child (leaves, the hands' zero-length joints) take their nearest mapped
//     ancestor's A; the root takes identity (both skeletons face +z, y up).
//     This is what makes a T-pose capture drive a character whose arms hang down at rest.
//   * Per frame: dR_s = R_s(frame) * R_s(reference)^-1 (world rotations from forward
//     kinematics), and the target's world rotation Q_b = dR_s * A_b * Q_b(rest). So b's
//     direction to its aim child equals the source's exactly when the joints in between are
//     rigid (unmapped joints of the target keep their rest local rotations).
//   * Q_b becomes DOFs top-down: local = O_b^-1 * Q_parent^-1 * Q_b with Q_parent the posed
//     world rotation of the chain's parent and O_b the chain's fixed `orientation`, decomposed
//     as Rz(b_rz) * Ry(b_ry) * Rx(b_rx).
//   * Root translation: the source root's displacement from the file's frame 0, scaled by
//     target hip height / source hip height (root height above the lowest mapped joint, target
//     at rest, source at frame 0, along y), added to the target's rest translation DOFs (the
//     prismatic joints above the root chain; metres through weight 1000 in assimp skeletons).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/bvh.h"
#include "model/character.h"
#include "model/motion.h"

namespace deepcap {

// JSON file:
//   {"source_root": "Hips", "target_root": "B_Root_Pelvis_L",
//    "bones": [{"source": "Hips", "target": "B_Root_Pelvis_L"}, ...],
//    "description": "optional, ignored"}
struct RetargetMap {
  std::vector<std::pair<std::string, std::string>> bones;  // source BVH joint -> target bone
  std::string source_root, target_root;                    // must be one of the pairs
  std::string path;  // the file it came from, named in errors; empty when built in code
};

// Throws Error "PATH: expected ..." on malformed files (names are checked against skeletons by
// ValidateRetargetMap).
RetargetMap ReadRetargetMap(const std::string& path);
void WriteRetargetMap(const std::string& path, const RetargetMap& map);

// Throws Error naming map.path and the offending name: a source joint missing from the BVH, a
// target bone that is not an Euler ZYX chain (b_rz, b_ry, b with one DOF each) of the target, a
// name mapped twice, or roots that are not a mapped pair.
void ValidateRetargetMap(const RetargetMap& map, const Bvh& source, const Character& target);

enum class RetargetReference {
  kFirstFrame,  // the file's frame 0 (CMU: a T-pose inserted before the capture)
  kZeroPose,    // all BVH rotations zero (the skeleton's offsets)
};

struct RetargetOptions {
  bool drop_first_frame = true;  // CMU files' inserted T-pose frame 0
  // Makes each bone's Euler angles continuous across frames: of the two ZYX solutions, shifted
  // by multiples of 2 pi, the one closest to the previous frame's angles.
  bool unwrap_euler = true;
  RetargetReference reference = RetargetReference::kFirstFrame;
  double translation_scale = 0.0;  // source -> target root displacement; 0: hip height ratio
};

struct RetargetReport {
  double translation_scale = 0.0;
  // Per mapped pair (index into map.bones), the pair whose direction it aims at, -1 for none.
  std::vector<int> aim;
  std::vector<int> parent;                 // nearest mapped ancestor in the target, -1 for the root
  std::vector<Eigen::Matrix3d> alignment;  // per pair, the rest alignment A (world frame)
};

// The source's frames (less frame 0 with drop_first_frame) as DOF vectors of target.skeleton;
// unmapped DOFs keep target.rest_dofs. fps and frame ids come from the BVH.
Motion RetargetMotion(const Bvh& source, const Character& target, const RetargetMap& map,
                      const RetargetOptions& options = {}, RetargetReport* report = nullptr);

}  // namespace deepcap
