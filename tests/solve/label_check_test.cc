#include "solve/label_check.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "io/character_io.h"
#include "io/sequence.h"
#include "layers/deformation_layer.h"
#include "layers/skinning.h"
#include "model/kinematics.h"
#include "small_ddc_recipe.h"
#include "solve/mvbl.h"
#include "synth/synthesizer.h"
#include "test_data.h"

namespace deepcap {
namespace {

// Faults injected into a clean synthetic sequence: detection outliers, left/right swaps, missing
// persons, wrong masks and one camera whose calibration is off. The check must flag >= 90% of
// them and <= 2% of the clean items.
TEST(LabelCheck, FlagsInjectedFaults) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const Sequence sequence =
      Sequence::Open(testing::SynthesizeSmallDdcSequence(testing::TempDir("label_check"), 8, 3.0));
  const Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  const int cameras = sequence.rig().Size(), M = character.landmarks.Size();
  const std::vector<int>& frame_ids = sequence.info().frames;
  const int F = static_cast<int>(frame_ids.size());

  std::vector<LabelCheckFrame> frames(F);
  for (int f = 0; f < F; ++f) {
    frames[f].frame = frame_ids[f];
    for (int c = 0; c < cameras; ++c) {
      frames[f].keypoints.push_back(
          sequence.ReadLandmarkDetections(c, frame_ids[f], character.landmarks));
      frames[f].masks.push_back(sequence.ReadMask(c, frame_ids[f]));
    }
  }
  // Faults. The miscalibrated camera's own detections are not counted as clean items.
  std::mt19937 rng(9);
  const int bad_camera = 5;
  Rig rig = sequence.rig();
  rig.cameras[bad_camera].cam_from_world.rotation =
      RotationY(0.025) * rig.cameras[bad_camera].cam_from_world.rotation;  // 1.4 degrees
  std::set<std::tuple<int, int, int>> outliers, swaps;
  std::set<std::pair<int, int>> missing, bad_masks;
  auto random_detected = [&](int* c, int* f, int* m) {
    do {
      *c = std::uniform_int_distribution<int>(0, cameras - 1)(rng);
      *f = std::uniform_int_distribution<int>(0, F - 1)(rng);
      *m = std::uniform_int_distribution<int>(0, M - 1)(rng);
    } while (*c == bad_camera || frames[*f].keypoints[*c][*m][2] < 0.4);
  };
  while (outliers.size() < 12) {
    int c, f, m;
    random_detected(&c, &f, &m);
    if (outliers.count({c, f, m})) continue;
    outliers.insert({c, f, m});
    frames[f].keypoints[c][m].x() += 60 + 40 * std::uniform_real_distribution<double>()(rng);
  }
  const std::vector<std::pair<std::string, std::string>> swappable = {
      {"l_wrist", "r_wrist"}, {"l_knee", "r_knee"}, {"l_ankle", "r_ankle"}, {"l_elbow", "r_elbow"}};
  while (swaps.size() < 6) {
    const int c = std::uniform_int_distribution<int>(0, cameras - 1)(rng);
    const int f = std::uniform_int_distribution<int>(0, F - 1)(rng);
    const auto& [ln, rn] = swappable[swaps.size() % swappable.size()];
    const int l = character.landmarks.Find(ln), r = character.landmarks.Find(rn);
    auto& k = frames[f].keypoints[c];
    if (c == bad_camera || k[l][2] < 0.4 || k[r][2] < 0.4 || swaps.count({c, f, l})) continue;
    bool touched = false;
    for (const auto& [oc, of, om] : outliers) touched |= oc == c && of == f && (om == l || om == r);
    if (touched) continue;
    std::swap(k[l], k[r]);
    swaps.insert({c, f, l});
  }
  for (const auto& [c, f] : std::vector<std::pair<int, int>>{{1, 0}, {6, 2}}) {
    for (Eigen::Vector3d& k : frames[f].keypoints[c]) k.setZero();
    missing.insert({c, f});
  }
  for (const auto& [c, f] : std::vector<std::pair<int, int>>{{0, 1}, {3, 3}, {7, 2}}) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 70, 0, 1, 0);
    cv::warpAffine(frames[f].masks[c].clone(), frames[f].masks[c], shift,
                   frames[f].masks[c].size());
    bad_masks.insert({c, f});
  }

  // Fit with MVBL's pose stage on the faulty labels, then check.
  FitLabelCheckFrames(character, rig, &frames);
  const LabelReport report = CheckLabels(character, rig, frames, LabelCheckOptions());

  int faults = 0, caught = 0, clean = 0, false_alarms = 0;
  for (int c = 0; c < cameras; ++c) {
    ++(c == bad_camera ? faults : clean);
    if (report.camera_miscalibrated[c]) ++(c == bad_camera ? caught : false_alarms);
    for (int f = 0; f < F; ++f) {
      const CameraFrameLabels& item = report.items[c][f];
      const bool is_missing = missing.count({c, f}) > 0, is_bad_mask = bad_masks.count({c, f}) > 0;
      ++(is_missing ? faults : clean);
      if (item.missing_person) ++(is_missing ? caught : false_alarms);
      ++(is_bad_mask ? faults : clean);
      if (item.mask_disagrees) ++(is_bad_mask ? caught : false_alarms);
      if (c == bad_camera || is_missing) continue;
      for (int m = 0; m < M; ++m) {
        if (frames[f].keypoints[c][m][2] < 0.4) continue;
        const bool injected = outliers.count({c, f, m}) > 0;
        bool swapped = false, flagged_swap = false;
        for (const auto& [l, r] : item.swapped_pairs) flagged_swap |= m == l || m == r;
        for (const auto& [sc, sf, sl] : swaps) {
          const int sr =
              character.landmarks.Find("r_" + character.landmarks.landmarks[sl].name.substr(2));
          swapped |= sc == c && sf == f && (m == sl || m == sr);
        }
        const bool flagged_outlier =
            std::find(item.outlier_landmarks.begin(), item.outlier_landmarks.end(), m) !=
            item.outlier_landmarks.end();
        if (injected || swapped) {
          ++faults;
          caught += injected ? flagged_outlier : flagged_swap;
        } else {
          ++clean;
          false_alarms += flagged_outlier || flagged_swap;
        }
      }
    }
  }
  std::printf("label check: %d of %d faults flagged, %d of %d clean items flagged\n", caught,
              faults, false_alarms, clean);
  EXPECT_GE(caught, 0.9 * faults);
  EXPECT_LE(false_alarms, 0.02 * clean);
}

}  // namespace
}  // namespace deepcap
