#include "model/skin.h"

#include <algorithm>

namespace deepcap {

int Skin::MaxInfluences() const {
  int most = 0;
  for (int i = 0; i < NumVertices(); ++i)
    most = std::max(most, vertex_begin[i + 1] - vertex_begin[i]);
  return most;
}

void Skin::AddVertex(const std::vector<std::pair<int, double>>& influences) {
  for (const auto& [bone, weight] : influences) {
    influence_bone.push_back(bone);
    influence_weight.push_back(weight);
  }
  vertex_begin.push_back(static_cast<int>(influence_bone.size()));
}

void Skin::NormalizeWeights() {
  for (int i = 0; i < NumVertices(); ++i) {
    double sum = 0;
    for (int k = vertex_begin[i]; k < vertex_begin[i + 1]; ++k) sum += influence_weight[k];
    if (sum <= 0) continue;
    for (int k = vertex_begin[i]; k < vertex_begin[i + 1]; ++k) influence_weight[k] /= sum;
  }
}

}  // namespace deepcap
