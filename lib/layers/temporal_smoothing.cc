#include "layers/temporal_smoothing.h"

#include "core/error.h"

namespace deepcap {

void SmoothPrediction(const TemporalFilterOptions& options, FramePoints* landmarks,
                      MeshSequence* meshes) {
  if (!landmarks->empty()) {
    std::vector<int> ids;
    std::vector<std::vector<Eigen::Vector3d>> points;
    const NamedPoints& first = landmarks->begin()->second;
    for (const auto& [frame, named] : *landmarks) {
      if (named.size() != first.size())
        throw Error("SmoothPrediction: frame " + std::to_string(frame) + " has " +
                    std::to_string(named.size()) + " landmarks, expected " +
                    std::to_string(first.size()));
      ids.push_back(frame);
      points.emplace_back();
      for (size_t m = 0; m < named.size(); ++m) {
        if (named[m].first != first[m].first)
          throw Error("SmoothPrediction: frame " + std::to_string(frame) + ": expected landmark '" +
                      first[m].first + "', found '" + named[m].first + "'");
        points.back().push_back(named[m].second);
      }
    }
    const auto smoothed = FilterTrajectories(ids, points, options);
    size_t i = 0;
    for (auto& [frame, named] : *landmarks) {
      for (size_t m = 0; m < named.size(); ++m) named[m].second = smoothed[i][m];
      ++i;
    }
  }
  if (!meshes->frames.empty())
    meshes->frames = FilterTrajectories(meshes->frame_ids, meshes->frames, options);
}

nlohmann::json SmoothingToJson(const TemporalFilterOptions& o) {
  if (o.filter == SmoothingFilter::kGaussian)
    return {{"filter", "gaussian"}, {"window", o.window}, {"online", o.online}};
  return {{"filter", "one_euro"},
          {"online", true},
          {"min_cutoff_hz", o.min_cutoff_hz},
          {"beta_hz_per_mm_s", o.beta},
          {"derivative_cutoff_hz", o.derivative_cutoff_hz},
          {"fps", o.fps}};
}

}  // namespace deepcap
