#include "eval/vertex_error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "core/error.h"

namespace deepcap {
namespace {

// Mean, median, p95 and max of `values` (reordered); NaN for none.
void Summarise(std::vector<double>* values, double* mean, double* median, double* p95,
               double* max) {
  double sum = 0;
  for (double v : *values) sum += v;
  *mean = values->empty() ? std::nan("") : sum / static_cast<double>(values->size());
  *median = NearestRankPercentile(values, 50);
  *p95 = NearestRankPercentile(values, 95);
  *max = values->empty() ? std::nan("") : *std::max_element(values->begin(), values->end());
}

bool IsWristName(std::string name) {
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name.find("hand") != std::string::npos || name.find("wrist") != std::string::npos;
}

}  // namespace

double NearestRankPercentile(std::vector<double>* values, double percent) {
  if (!(percent > 0 && percent <= 100))
    throw Error("NearestRankPercentile: expected a percent in (0, 100]");
  if (values->empty()) return std::nan("");
  const size_t n = values->size();
  // percent * n is exact for integer percents, so the ceiling is too.
  size_t k = static_cast<size_t>(std::ceil(percent * static_cast<double>(n) / 100.0));
  k = std::clamp<size_t>(k, 1, n);
  std::nth_element(values->begin(), values->begin() + (k - 1), values->end());
  return (*values)[k - 1];
}

VertexErrorSummary SummariseVertexErrors(const std::vector<std::vector<Eigen::Vector3d>>& predicted,
                                         const std::vector<std::vector<Eigen::Vector3d>>& truth,
                                         const std::vector<int>& hand_vertices) {
  if (predicted.empty()) throw Error("SummariseVertexErrors: expected at least one frame");
  if (predicted.size() != truth.size()) {
    throw Error("SummariseVertexErrors: expected one true mesh per predicted one, found " +
                std::to_string(predicted.size()) + " predicted and " +
                std::to_string(truth.size()) + " true frames");
  }
  const size_t n = truth[0].size();
  std::vector<int> hand = hand_vertices;
  std::sort(hand.begin(), hand.end());
  hand.erase(std::unique(hand.begin(), hand.end()), hand.end());
  if (!hand.empty() && (hand.front() < 0 || static_cast<size_t>(hand.back()) >= n)) {
    throw Error("SummariseVertexErrors: hand vertex " +
                std::to_string(hand.front() < 0 ? hand.front() : hand.back()) +
                " is out of range for " + std::to_string(n) + " vertices");
  }
  std::vector<double> all, hands;
  all.reserve(n * predicted.size());
  hands.reserve(hand.size() * predicted.size());
  for (size_t f = 0; f < predicted.size(); ++f) {
    if (predicted[f].size() != n || truth[f].size() != n) {
      throw Error("SummariseVertexErrors: frame " + std::to_string(f) + ": expected " +
                  std::to_string(n) + " vertices in prediction and truth, found " +
                  std::to_string(predicted[f].size()) + " and " + std::to_string(truth[f].size()));
    }
    const size_t first = all.size();
    for (size_t v = 0; v < n; ++v) {
      if (!predicted[f][v].allFinite() || !truth[f][v].allFinite()) {
        throw Error("SummariseVertexErrors: frame " + std::to_string(f) + ": vertex " +
                    std::to_string(v) + " is not finite");
      }
      const double distance = (predicted[f][v] - truth[f][v]).norm();
      if (!std::isfinite(distance)) {  // finite coordinates can still overflow (1e308)
        throw Error("SummariseVertexErrors: frame " + std::to_string(f) + ": vertex " +
                    std::to_string(v) + " is too far from the truth to measure");
      }
      all.push_back(distance);
    }
    for (int v : hand) hands.push_back(all[first + v]);
  }
  VertexErrorSummary s;
  s.frames = static_cast<int>(predicted.size());
  s.vertices = static_cast<int>(n);
  s.hand_vertices = static_cast<int>(hand.size());
  Summarise(&all, &s.mean_mm, &s.median_mm, &s.p95_mm, &s.max_mm);
  Summarise(&hands, &s.hand_mean_mm, &s.hand_median_mm, &s.hand_p95_mm, &s.hand_max_mm);
  return s;
}

std::vector<int> HandVertices(const Character& character) {
  const Skeleton& skeleton = character.skeleton;
  std::vector<bool> hand_joint(skeleton.NumJoints(), false);
  for (int j = 0; j < skeleton.NumJoints(); ++j) {  // parents come before their children
    const int parent = skeleton.joints[j].parent;
    hand_joint[j] = IsWristName(skeleton.joints[j].name) || (parent >= 0 && hand_joint[parent]);
  }
  const Skin& skin = character.skin;
  std::vector<int> hands;
  for (int v = 0; v < skin.NumVertices(); ++v) {
    int dominant = -1;
    double weight = 0;
    for (int i = skin.vertex_begin[v]; i < skin.vertex_begin[v + 1]; ++i) {
      if (dominant < 0 || skin.influence_weight[i] > weight) {
        dominant = skin.influence_bone[i];
        weight = skin.influence_weight[i];
      }
    }
    if (dominant < 0 || static_cast<size_t>(dominant) >= skin.bone_joint.size()) continue;
    const int joint = skin.bone_joint[dominant];
    if (joint >= 0 && joint < skeleton.NumJoints() && hand_joint[joint]) hands.push_back(v);
  }
  return hands;
}

}  // namespace deepcap
