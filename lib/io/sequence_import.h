// Real multi-view footage into the sequence layout (io/sequence.h): an EasyMocap-style folder
//   images/<cam>/<frame>.jpg|png   (or videos/<cam>.mp4|avi|mov|mkv, one per camera)
//   openpose/<cam>/<frame>_keypoints.json  or  annots/<cam>/<frame>.json (EasyMocap)
//   masks/<cam>/<frame>.png|jpg    (optional)
// with cameras from EasyMocap/OpenCV intri.yml + extri.yml or a Skeletool .calibration. Frame
// numbers come from the file names (000800.jpg is frame 800).
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "io/frame_files.h"

namespace deepcap {

struct SequenceImportOptions {
  std::string images;     // DIR/<cam>/ frames; or empty with `videos`
  std::string videos;     // DIR/<cam>.<ext>: decoded into OUT/images/<cam>/ from frame 0
  std::string keypoints;  // DIR/<cam>/ OpenPose or EasyMocap files; empty: no detections
  std::string masks;      // DIR/<cam>/ masks (foreground >= 128); empty: none
  // {intri.yml, extri.yml} or {X.calibration}.
  std::vector<std::string> calibration;
  double calibration_mm_per_unit = 1000.0;  // intri/extri translation unit (EasyMocap: metres)
  std::string character, landmarks, graph;  // as sequence.json names them
  double fps = 0.0;                         // 0: the videos' rate, else 25
  std::string frames;                       // selection by frame number (core/frame_selection.h)
  std::vector<std::string> cameras;         // a subset of names; empty: every usable camera
  bool copy_images = false;  // JPEGs are symlinked unless set; other formats become JPEG
  std::string out;
};

struct SequenceImportReport {
  std::vector<std::string> cameras;          // imported, in calibration order
  std::vector<int> frames;                   // imported frame numbers
  std::vector<std::string> dropped_cameras;  // "NAME: reason"
  std::vector<int> incomplete_frames;        // frames lacking an image in some camera
  std::vector<UnusableFile> unusable;        // every input file not used, and why
  std::map<std::string, int> detections;     // per camera, frames with a keypoints file
  std::map<std::string, int> masks;          // per camera, frames with a mask
  int frames_without_detections = 0;         // camera-frames with no person (not an error)
};

// Builds OUT (sequence.json last, so an interrupted import has none and a rerun redoes only the
// missing files). Throws Error naming the file or flag at fault: no calibration camera with
// images, an image of another size than its calibration, a character that does not load.
SequenceImportReport ImportSequence(const SequenceImportOptions& options,
                                    std::ostream* progress = nullptr);

}  // namespace deepcap
