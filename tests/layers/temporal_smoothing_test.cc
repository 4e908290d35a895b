#include "layers/temporal_smoothing.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

TEST(TemporalSmoothing, LandmarksAndVerticesGetTheSameFilter) {
  // Frames 10..16; landmark "a" and vertex 0 share a trajectory with a spike at frame 13.
  FramePoints landmarks;
  MeshSequence meshes;
  for (int f = 10; f < 17; ++f) {
    const Eigen::Vector3d p(f, f == 13 ? 8.0 : 0.0, 1.0);
    landmarks[f] = {{"a", p}, {"b", Eigen::Vector3d(0, 0, f)}};
    meshes.frame_ids.push_back(f);
    meshes.frames.push_back({p});
  }
  TemporalFilterOptions options;
  options.window = 3;
  SmoothPrediction(options, &landmarks, &meshes);
  for (size_t i = 0; i < meshes.frame_ids.size(); ++i) {
    const int f = meshes.frame_ids[i];
    EXPECT_NEAR((landmarks[f][0].second - meshes.frames[i][0]).norm(), 0.0, 1e-12) << f;
    EXPECT_NEAR(landmarks[f][0].second.x(), f, 1e-12);  // linear in x: kept
    EXPECT_NEAR(landmarks[f][1].second.z(), f, 1e-12);
    EXPECT_EQ(landmarks[f][1].first, "b");
  }
  EXPECT_LT(landmarks[13][0].second.y(), 8.0);  // the spike is spread out
  EXPECT_GT(landmarks[12][0].second.y(), 0.0);
  EXPECT_EQ(SmoothingToJson(options)["window"], 3);

  landmarks[14].pop_back();
  EXPECT_THROW(SmoothPrediction(options, &landmarks, &meshes), Error);
}

}  // namespace
}  // namespace deepcap
