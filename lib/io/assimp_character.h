// Rigged characters from assimp scenes (X, FBX, Collada, glTF): the bone hierarchy becomes a
// Skeleton (per bone a root-relative fixed orientation plus Euler ZYX revolute joints; the root
// also gets three prismatic joints), skin weights from the bones, and the template at the rest
// pose computed by skinning the bind-space vertices with the bind (offset) matrices. Meshes of
// the scene are merged and seams welded. Positions in mm.
//
// Skeleton built from the scene (file order, parents first):
//   root_tx, root_ty, root_tz   prismatic along world x, y, z; DOFs of the same names drive them
//                               with weight 1000, so these DOF values are metres.
//   per skeleton node N (the bones and their ancestors up to the bones' common ancestor):
//     N_rz  revolute about z; offset = N's rest position in its parent node's frame (mm),
//           orientation = N's rest rotation relative to its parent node.
//     N_ry  revolute about y.
//     N     revolute about x. The chain's last joint carries the node's own name, so skin bones
//           resolve to it by exact name; its world frame at rest is N's rest world frame.
//   DOFs N_rz, N_ry, N_rx drive them with weight 1 (radians, no limits), so the bone's motion
//   relative to its rest orientation is Rz(N_rz) * Ry(N_ry) * Rx(N_rx) (Euler ZYX, rotation.h).
//   The first node's parent is the world (its ancestors' rest transforms are folded into it).
// Rest pose = the nodes' mTransformation; all rest DOFs are zero. Node transforms are split into
// their rigid part (what the joints carry) and any scale, which only moves positions: rest
// frames are taken from the world matrices, so scale ends up baked into the offsets.
#pragma once

#include <string>
#include <vector>

#include "model/character.h"
#include "model/motion.h"

namespace deepcap {

struct AssimpCharacterOptions {
  // Vertices closer than this are merged (the seams between the scene's meshes and assimp's
  // texture seams); the first vertex keeps its skin weights. Texcoords stay per face corner.
  double weld_distance_mm = 0.1;
  double mm_per_unit = 0.0;  // 0: guess from the rest height (metres, centimetres or mm)
};

// What ReadAssimpCharacter found, for logs and tests.
struct AssimpCharacterReport {
  double mm_per_unit = 0.0;
  double height_in_units = 0.0;       // largest rest bounding-box extent, file units
  double max_node_scale_error = 0.0;  // max |singular value - 1| over skeleton node world matrices
  std::vector<std::string> part_names;  // the scene's meshes, in the order they were merged
  std::vector<int> part_begin;          // first raw vertex of each part, plus the total
  std::vector<int> vertex_of_raw;       // raw (part, assimp vertex) -> welded template vertex
  std::vector<int> raw_of_vertex;       // welded vertex -> the raw vertex it was taken from
  int dropped_faces = 0;                // faces degenerate after welding
  // Largest disagreement (file units) between the rest positions a vertex's bones give it. Zero
  // (up to float noise) when the nodes' rest pose is the bind pose, as in BCN_Epileptic.X;
  // otherwise the template is the weighted blend and posing it only approximates the file.
  double max_bind_mismatch_units = 0.0;
};

Character ReadAssimpCharacter(const std::string& path, const AssimpCharacterOptions& options = {});
Character ReadAssimpCharacter(const std::string& path, const AssimpCharacterOptions& options,
                              AssimpCharacterReport* report);

struct AssimpAnimationReport {
  std::string name;
  double ticks_per_second = 0.0;  // as used (25 when the file says 0)
  double duration_s = 0.0;
  // Non-root bones are rigid (fixed offsets); this is how far the file's animated local
  // translations stray from the rest ones, mm, and where.
  double max_translation_deviation_mm = 0.0;
  std::string worst_translation_node;
};

// The file's first animation sampled at `fps` (0: its own key rate) as DOF vectors of the
// skeleton ReadAssimpCharacter builds from the same file. Keys are interpolated linearly
// (rotations by slerp); frame k is at k / fps seconds from tick 0.
Motion ReadAssimpAnimation(const std::string& path, const Character& character, double fps = 0.0);
Motion ReadAssimpAnimation(const std::string& path, const Character& character, double fps,
                           AssimpAnimationReport* report);

}  // namespace deepcap
