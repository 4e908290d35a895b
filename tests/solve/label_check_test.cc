#include "solve/label_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <tuple>

#include "core/rotation.h"
#include "io/character_io.h"
#include "io/sequence.h"
#include "small_ddc_recipe.h"
#include "test_data.h"

namespace deepcap {
namespace {

// One fault class of the check: how many faults were injected and flagged (recall), and how many
// clean items it flagged (precision).
struct FaultClass {
  int injected = 0, caught = 0;
  int clean = 0, false_alarms = 0;
  void Fault(bool flagged) {
    ++injected;
    caught += flagged;
  }
  void Clean(bool flagged) {
    ++clean;
    false_alarms += flagged;
  }
  double Recall() const { return injected ? static_cast<double>(caught) / injected : 0.0; }
  double Precision() const {
    return caught + false_alarms ? static_cast<double>(caught) / (caught + false_alarms) : 1.0;
  }
};

using FaultClasses = std::map<std::string, FaultClass>;

// One run of the check on the small sequence: camera `bad_camera` miscalibrated by `perturb` and,
// when `label_faults`, detection outliers, left/right swaps, missing persons and shifted masks
// on the other cameras (seeded). The tallies of every class go into `classes`; the miscalibrated
// camera's labels are neither faults nor clean items of the other classes.
void RunCheck(const Sequence& sequence, const Character& character, int bad_camera,
              const std::function<void(Camera*)>& perturb, bool label_faults, unsigned seed,
              FaultClasses* classes) {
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
  Rig rig = sequence.rig();
  perturb(&rig.cameras[bad_camera]);

  std::mt19937 rng(seed);
  std::set<std::pair<int, int>> missing, bad_masks;
  std::set<std::tuple<int, int, int>> outliers;
  std::set<std::tuple<int, int, int, int>> swaps;  // camera, frame, left, right
  auto usable = [&](int c, int f) { return c != bad_camera && missing.count({c, f}) == 0; };
  auto random_item = [&](int* c, int* f) {
    do {
      *c = std::uniform_int_distribution<int>(0, cameras - 1)(rng);
      *f = std::uniform_int_distribution<int>(0, F - 1)(rng);
    } while (!usable(*c, *f));
  };
  if (label_faults) {
    // Missing persons: every detection of a camera and frame gone.
    while (missing.size() < 3) {
      int c, f;
      random_item(&c, &f);
      for (Eigen::Vector3d& k : frames[f].keypoints[c]) k.setZero();
      missing.insert({c, f});
    }
    // Masks shifted by 70 px.
    while (bad_masks.size() < 4) {
      int c, f;
      random_item(&c, &f);
      if (!bad_masks.insert({c, f}).second) continue;
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 70, 0, 1, 0);
      cv::warpAffine(frames[f].masks[c].clone(), frames[f].masks[c], shift,
                     frames[f].masks[c].size());
    }
    // Outliers: a detection moved by 60 to 100 px.
    while (outliers.size() < 12) {
      int c, f;
      random_item(&c, &f);
      const int m = std::uniform_int_distribution<int>(0, M - 1)(rng);
      if (frames[f].keypoints[c][m][2] < 0.4 || outliers.count({c, f, m})) continue;
      outliers.insert({c, f, m});
      frames[f].keypoints[c][m].x() += 60 + 40 * std::uniform_real_distribution<double>()(rng);
    }
    // Swaps of a left/right pair, neither of them an outlier.
    const std::vector<std::pair<std::string, std::string>> swappable = {{"l_wrist", "r_wrist"},
                                                                        {"l_knee", "r_knee"},
                                                                        {"l_ankle", "r_ankle"},
                                                                        {"l_elbow", "r_elbow"}};
    while (swaps.size() < 6) {
      int c, f;
      random_item(&c, &f);
      const auto& [ln, rn] = swappable[swaps.size() % swappable.size()];
      const int l = character.landmarks.Find(ln), r = character.landmarks.Find(rn);
      auto& k = frames[f].keypoints[c];
      if (k[l][2] < 0.4 || k[r][2] < 0.4 || swaps.count({c, f, l, r})) continue;
      if (outliers.count({c, f, l}) || outliers.count({c, f, r})) continue;
      std::swap(k[l], k[r]);
      swaps.insert({c, f, l, r});
    }
  }

  // Fit with MVBL's pose stage on the faulty labels, then check.
  FitLabelCheckFrames(character, rig, &frames);
  const LabelReport report = CheckLabels(character, rig, frames, LabelCheckOptions());

  FaultClass& calibration = (*classes)["miscalibrated camera"];
  FaultClass& person = (*classes)["missing person"];
  FaultClass& mask = (*classes)["mask disagrees"];
  FaultClass& outlier = (*classes)["outlier detection"];
  FaultClass& swap = (*classes)["left/right swap"];
  for (int c = 0; c < cameras; ++c) {
    std::printf("camera %d: median residual (%.1f, %.1f) px%s\n", c, report.camera_bias_px[c].x(),
                report.camera_bias_px[c].y(), c == bad_camera ? " (miscalibrated)" : "");
    if (c == bad_camera) {
      calibration.Fault(report.camera_miscalibrated[c]);
      continue;
    }
    calibration.Clean(report.camera_miscalibrated[c]);
    for (int f = 0; f < F; ++f) {
      const CameraFrameLabels& item = report.items[c][f];
      if (missing.count({c, f})) {
        person.Fault(item.missing_person);
        continue;  // no detections left
      }
      person.Clean(item.missing_person);
      if (bad_masks.count({c, f})) {
        mask.Fault(item.mask_disagrees);
      } else {
        mask.Clean(item.mask_disagrees);
      }
      auto swap_flagged = [&](int l, int r) {
        return std::find(item.swapped_pairs.begin(), item.swapped_pairs.end(),
                         std::make_pair(l, r)) != item.swapped_pairs.end();
      };
      std::set<int> swapped_landmarks;
      for (const auto& [sc, sf, l, r] : swaps) {
        if (sc != c || sf != f) continue;
        swap.Fault(swap_flagged(l, r));
        swapped_landmarks.insert({l, r});
      }
      for (int m = 0; m < M; ++m) {
        if (frames[f].keypoints[c][m][2] < 0.4 || swapped_landmarks.count(m)) continue;
        const bool flagged_outlier =
            std::find(item.outlier_landmarks.begin(), item.outlier_landmarks.end(), m) !=
            item.outlier_landmarks.end();
        bool flagged_swap = false;
        for (const auto& [l, r] : item.swapped_pairs) flagged_swap |= m == l || m == r;
        if (outliers.count({c, f, m})) {
          outlier.Fault(flagged_outlier);
        } else {
          outlier.Clean(flagged_outlier);
          swap.Clean(flagged_swap);  // per clean detection
        }
      }
    }
  }
}

// Faults of every class the check knows, injected into a clean synthetic sequence of 8 cameras
// and 4 frames (3 px detection noise), at least 3 of each: detection outliers, left/right swaps,
// missing persons and shifted masks in one run with a miscalibrated camera, and two more runs
// with another camera miscalibrated another way (one camera in eight at a time: more would pull
// the pose fit itself off). Each class on its own: at least 90% of its faults flagged, at most
// 2% of its clean items.
TEST(LabelCheck, FlagsEveryFaultClass) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const Sequence sequence =
      Sequence::Open(testing::SynthesizeSmallDdcSequence(testing::TempDir("label_check"), 8, 3.0));
  const Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  ASSERT_EQ(sequence.rig().Size(), 8);
  ASSERT_GE(sequence.info().frames.size(), 4u);

  FaultClasses classes;
  RunCheck(
      sequence, character, 5,
      [](Camera* camera) {  // 1.4 degrees about the camera's y axis
        camera->cam_from_world.rotation = RotationY(0.025) * camera->cam_from_world.rotation;
      },
      true, 9, &classes);
  RunCheck(
      sequence, character, 1,
      [](Camera* camera) {  // 1.1 degrees about its x axis
        camera->cam_from_world.rotation = RotationX(-0.02) * camera->cam_from_world.rotation;
      },
      false, 10, &classes);
  RunCheck(
      sequence, character, 6,
      [](Camera* camera) {  // moved by 8 cm
        camera->cam_from_world.translation += Eigen::Vector3d(60, -50, 0);
      },
      false, 11, &classes);

  for (const auto& [name, k] : classes) {
    std::printf("%-20s recall %d/%d (%.0f%%), precision %.0f%%, %d of %d clean items flagged\n",
                name.c_str(), k.caught, k.injected, 100 * k.Recall(), 100 * k.Precision(),
                k.false_alarms, k.clean);
    EXPECT_GE(k.injected, 3) << name;
    EXPECT_GE(k.Recall(), 0.9) << name;
    EXPECT_LE(k.false_alarms, 0.02 * k.clean) << name;
  }
}

}  // namespace
}  // namespace deepcap
