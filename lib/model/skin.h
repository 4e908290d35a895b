// Skin weights: any number of (bone, weight) influences per vertex, stored compactly. Each bone
// is bound to a skeleton joint; a vertex follows sum_b w_b * world_from_joint_b(pose) *
// joint_from_world_b(rest).
#pragma once

#include <string>
#include <vector>

namespace deepcap {

struct Skin {
  std::vector<std::string> bone_names;
  std::vector<int> bone_joint;  // joint index per bone

  // Influences of vertex i are [vertex_begin[i], vertex_begin[i + 1]).
  std::vector<int> vertex_begin{0};
  std::vector<int> influence_bone;
  std::vector<double> influence_weight;

  int NumVertices() const { return static_cast<int>(vertex_begin.size()) - 1; }
  int NumBones() const { return static_cast<int>(bone_names.size()); }
  int MaxInfluences() const;

  // Appends the next vertex's influences.
  void AddVertex(const std::vector<std::pair<int, double>>& influences);
  // Scales each vertex's weights to sum to one (vertices with no weight are left alone).
  void NormalizeWeights();
};

}  // namespace deepcap
