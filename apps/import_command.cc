// deepcap import (--images=DIR | --videos=DIR) [--keypoints=DIR] [--masks=DIR]
//   --calibration=intri.yml,extri.yml|FILE.calibration --character=PATH [--landmarks] [--graph]
//   [--fps] [--frames] [--cameras] [--copy_images] --out=SEQ
// Real multi-view footage (EasyMocap layout) into a sequence (lib/io/sequence_import.h); and
// deepcap to-easymocap --dataset=SEQ --out=DIR [--masks_out] [--copy_images], the reverse.
#include <cstdio>
#include <iostream>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/string_list.h"
#include "io/easymocap_folder.h"
#include "io/sequence_import.h"

DEFINE_string(images, "", "import: folder of per-camera image folders (<cam>/<frame>.jpg|png)");
DEFINE_string(videos, "", "import: folder of one video per camera (<cam>.mp4|avi|mov|mkv)");
DEFINE_string(keypoints, "",
              "import: folder of per-camera OpenPose (<frame>_keypoints.json) or EasyMocap "
              "annots (<frame>.json) folders; frames without a file have no detection");
DEFINE_string(masks, "", "import: folder of per-camera mask folders (foreground >= 128)");
DEFINE_string(calibration, "",
              "import: intri.yml,extri.yml (EasyMocap/OpenCV) or a Skeletool .calibration");
DEFINE_double(calibration_unit_mm, 1000.0,
              "import: millimetres per unit of extri.yml's T (EasyMocap: metres, 1000)");
DEFINE_double(fps, 0.0, "import: frame rate (0: the videos', else 25)");
DEFINE_bool(copy_images, false,
            "import, to-easymocap: copy JPEGs instead of linking them (other formats are "
            "re-encoded as JPEG either way)");
DEFINE_bool(masks_out, false, "to-easymocap: also write the sequence's masks (mask/<cam>/)");
DECLARE_string(cameras);
DECLARE_string(frames);
DECLARE_string(out);
DECLARE_string(graph);
DECLARE_string(dataset);

namespace deepcap {

int RunImport() {
  SequenceImportOptions options;
  options.images = FLAGS_images;
  options.videos = FLAGS_videos;
  options.keypoints = FLAGS_keypoints;
  options.masks = FLAGS_masks;
  options.calibration = SplitList(FLAGS_calibration);
  options.calibration_mm_per_unit = FLAGS_calibration_unit_mm;
  if (!(options.calibration_mm_per_unit > 0))
    throw Error("--calibration_unit_mm: expected a positive number");
  options.character = FLAGS_character;
  options.landmarks = FLAGS_landmarks;
  options.graph = FLAGS_graph;
  if (FLAGS_fps < 0) throw Error("--fps: expected 0 (automatic) or a positive rate");
  options.fps = FLAGS_fps;
  options.frames = FLAGS_frames;
  options.cameras = SplitList(FLAGS_cameras);
  options.copy_images = FLAGS_copy_images;
  options.out = FLAGS_out;
  if (!options.out.empty()) CheckOutputFolder(options.out);  // before minutes of work
  const SequenceImportReport report = ImportSequence(options, &std::cerr);
  for (const std::string& dropped : report.dropped_cameras)
    std::cerr << "import: dropped camera " << dropped << "\n";
  if (!report.incomplete_frames.empty()) {
    std::cerr << "import: dropped " << report.incomplete_frames.size()
              << " frames without an image in every camera (first: "
              << report.incomplete_frames.front() << ")\n";
  }
  for (const UnusableFile& file : report.unusable)
    std::cerr << "import: not used: " << file.path << ": " << file.reason << "\n";
  std::printf("import: %zu cameras, %zu frames (%d..%d) written to %s\n", report.cameras.size(),
              report.frames.size(), report.frames.front(), report.frames.back(), FLAGS_out.c_str());
  for (const std::string& camera : report.cameras) {
    const auto count = [&](const std::map<std::string, int>& m) {
      const auto it = m.find(camera);
      return it == m.end() ? 0 : it->second;
    };
    std::printf("  %-12s keypoint files %d, masks %d\n", camera.c_str(), count(report.detections),
                count(report.masks));
  }
  std::printf("  camera-frames without a detected person: %d (kept; no keypoint term there)\n",
              report.frames_without_detections);
  std::printf("  files not used: %zu (listed above and in import_report.json)\n",
              report.unusable.size());
  return 0;
}

int RunToEasyMocap() {
  if (FLAGS_dataset.empty() || FLAGS_out.empty())
    throw Error("to-easymocap: expected --dataset=SEQ and --out=DIR");
  const Sequence sequence = Sequence::Open(FLAGS_dataset, SplitList(FLAGS_cameras));
  EasyMocapFolderOptions options;
  options.masks = FLAGS_masks_out;
  options.copy_images = FLAGS_copy_images;
  CheckOutputFolder(FLAGS_out);
  WriteEasyMocapFolder(sequence, FLAGS_out, options);
  std::printf("to-easymocap: %d cameras, %zu frames written to %s\n", sequence.NumCameras(),
              sequence.info().frames.size(), FLAGS_out.c_str());
  return 0;
}

}  // namespace deepcap
