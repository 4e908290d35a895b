// deepcap check-labels --dataset=SEQ [--frames=a:b[:step]] [--cameras=NAME,...] --out=REPORT.json
// Sanity checks of a sequence's training labels (lib/solve/label_check.h) from an MVBL pose fit:
// outlier detections, left/right swaps, missing persons, disagreeing masks, miscalibrated
// cameras. Prints a table per camera and writes the flags per camera and frame. --frames selects
// by frame number.
#include <cstdio>

#include "apps/commands.h"
#include "core/frame_selection.h"
#include "core/string_list.h"
#include "io/json_util.h"
#include "io/sequence.h"
#include "solve/frame_observations_io.h"
#include "solve/label_check.h"
#include "solve/label_report.h"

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
  std::vector<LabelCheckFrame> frames;
  for (int number : SelectFrameNumbers(FLAGS_frames, sequence.info().frames)) {
    LabelCheckFrame frame;
    frame.frame = number;
    frame.keypoints =
        ReadFrameObservations(sequence, frame.frame, character.landmarks, {}, &frame.masks)
            .keypoints;
    frames.push_back(std::move(frame));
  }
  FitLabelCheckFrames(character, sequence.rig(), &frames);
  const LabelReport report = CheckLabels(character, sequence.rig(), frames, LabelCheckOptions());

  std::printf("%s", FormatLabelTable(report).c_str());
  WriteJsonFile(FLAGS_out, LabelReportToJson(report, character.landmarks));
  return 0;
}

}  // namespace deepcap
