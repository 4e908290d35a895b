// deepcap check-labels --dataset=SEQ [--frames=a:b[:step]] [--cameras=NAME,...] --out=REPORT.json
// Sanity checks of a sequence's training labels (lib/solve/label_check.h) from an MVBL pose fit:
// outlier detections, left/right swaps, missing persons, disagreeing masks, miscalibrated
// cameras. Prints a table per camera and writes the flags per camera and frame.
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/frame_selection.h"
#include "core/string_list.h"
#include "io/json_util.h"
#include "io/sequence.h"
#include "solve/frame_observations_io.h"
#include "solve/label_check.h"

DECLARE_string(dataset);
DECLARE_string(cameras);
DECLARE_string(frames);
DECLARE_string(out);

namespace deepcap {

int RunCheckLabels() {
  UseOneOpenMpThreadUnlessSet();
  if (FLAGS_dataset.empty()) throw Error("--dataset: expected a sequence folder");
  if (FLAGS_out.empty()) throw Error("--out: expected a report path");
  const Sequence sequence = Sequence::Open(FLAGS_dataset, SplitList(FLAGS_cameras));
  CharacterOptions character_options;
  character_options.landmarks_path = sequence.LandmarksPath();
  const Character character = LoadCharacter(sequence.CharacterPath(), character_options);
  const std::vector<int>& all = sequence.info().frames;
  std::vector<LabelCheckFrame> frames;
  for (int index : ParseFrameSelection(FLAGS_frames, static_cast<int>(all.size()))) {
    LabelCheckFrame frame;
    frame.frame = all[index];
    frame.keypoints =
        ReadFrameObservations(sequence, frame.frame, character.landmarks, {}, &frame.masks)
            .keypoints;
    frames.push_back(std::move(frame));
  }
  FitLabelCheckFrames(character, sequence.rig(), &frames);
  const LabelReport report = CheckLabels(character, sequence.rig(), frames, LabelCheckOptions());

  nlohmann::json json;
  json["frames"] = report.frames;
  json["cameras"] = nlohmann::json::object();
  std::printf("%-10s %9s %7s %8s %10s %12s %s\n", "camera", "outliers", "swaps", "missing",
              "bad masks", "bias (px)", "calibration");
  for (size_t c = 0; c < report.cameras.size(); ++c) {
    nlohmann::json camera;
    int outliers = 0, swaps = 0, missing = 0, masks = 0;
    for (size_t f = 0; f < report.frames.size(); ++f) {
      const CameraFrameLabels& item = report.items[c][f];
      nlohmann::json entry;
      for (int m : item.outlier_landmarks)
        entry["outliers"].push_back(character.landmarks.landmarks[m].name);
      for (const auto& [l, r] : item.swapped_pairs)
        entry["swaps"].push_back(
            {character.landmarks.landmarks[l].name, character.landmarks.landmarks[r].name});
      entry["missing_person"] = item.missing_person;
      entry["mask_iou"] = item.mask_iou;
      entry["mask_disagrees"] = item.mask_disagrees;
      camera["frames"][std::to_string(report.frames[f])] = entry;
      outliers += item.outlier_landmarks.size();
      swaps += item.swapped_pairs.size();
      missing += item.missing_person;
      masks += item.mask_disagrees;
    }
    camera["bias_px"] = {report.camera_bias_px[c].x(), report.camera_bias_px[c].y()};
    camera["miscalibrated"] = static_cast<bool>(report.camera_miscalibrated[c]);
    json["cameras"][report.cameras[c]] = camera;
    std::printf("%-10s %9d %7d %8d %10d %12.1f %s\n", report.cameras[c].c_str(), outliers, swaps,
                missing, masks, report.camera_bias_px[c].norm(),
                report.camera_miscalibrated[c] ? "OFF" : "ok");
  }
  WriteJsonFile(FLAGS_out, json);
  return 0;
}

}  // namespace deepcap
