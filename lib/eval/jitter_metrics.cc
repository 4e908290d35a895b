#include "eval/jitter_metrics.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace deepcap {

AccelerationSummary EvaluateAcceleration(
    const std::vector<int>& frame_ids, const std::vector<std::vector<Eigen::Vector3d>>& predicted,
    const std::vector<std::vector<Eigen::Vector3d>>& ground_truth, int step) {
  if (predicted.size() != frame_ids.size() || ground_truth.size() != frame_ids.size() || step < 1)
    throw Error("EvaluateAcceleration: expected one prediction and one truth per frame, step >= 1");
  AccelerationSummary s;
  double error = 0, pred = 0, gt = 0;
  long count = 0;
  for (size_t i = 1; i + 1 < frame_ids.size(); ++i) {
    if (frame_ids[i] - frame_ids[i - 1] != step || frame_ids[i + 1] - frame_ids[i] != step)
      continue;
    const size_t n = predicted[i].size();
    for (size_t j = i - 1; j <= i + 1; ++j) {
      if (predicted[j].size() != n || ground_truth[j].size() != n)
        throw Error("EvaluateAcceleration: frame " + std::to_string(frame_ids[j]) + ": expected " +
                    std::to_string(n) + " vertices in prediction and truth");
    }
    for (size_t v = 0; v < n; ++v) {
      const Eigen::Vector3d a_pred =
          predicted[i - 1][v] - 2 * predicted[i][v] + predicted[i + 1][v];
      const Eigen::Vector3d a_gt =
          ground_truth[i - 1][v] - 2 * ground_truth[i][v] + ground_truth[i + 1][v];
      error += (a_pred - a_gt).norm();
      pred += a_pred.norm();
      gt += a_gt.norm();
    }
    count += static_cast<long>(n);
    ++s.frames;
  }
  const double nan = std::nan("");
  s.error_mm = count ? error / count : nan;
  s.predicted_mm = count ? pred / count : nan;
  s.ground_truth_mm = count ? gt / count : nan;
  return s;
}

}  // namespace deepcap
