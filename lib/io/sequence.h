// The sequence layout every subcommand reads (documented in datasets/README.md):
//   SEQ/sequence.json                 SequenceInfo ({"format": "deepcap sequence v1", ...})
//   SEQ/calibration.calibration       Skeletool calibration of (at least) the listed cameras
//   SEQ/images/<cam>/<frame:06d>.jpg
//   SEQ/masks/<cam>/<frame:06d>.png
//   SEQ/keypoints/<cam>/<frame:06d>_keypoints.json   OpenPose BODY_25
//   SEQ/gt/motion.motion, gt/landmarks3d.json, gt/deformation.json, gt/meshes.meshes (optional)
// Real sequences may lack gt/ and any per-frame file; readers name the missing file.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "io/deformation_io.h"
#include "io/points_json.h"
#include "io/skeletool_meshes.h"
#include "model/camera.h"
#include "model/landmarks.h"
#include "model/motion.h"

namespace deepcap {

struct SequenceInfo {
  std::string character;  // .character path, relative to the sequence folder or absolute
  std::string landmarks;  // landmark file, same rule; empty = null (the character's default)
  // The embedded graph of the character (a graph.json of `build-graph`), same rule; empty = null
  // (mvbl then builds one from the template).
  std::string graph;
  double fps = 25.0;
  std::vector<int> frames;           // frame numbers (non-negative, distinct), in capture order
  std::vector<std::string> cameras;  // camera names (distinct), the rig's order
  std::string units = "mm";          // only "mm" is accepted
  nlohmann::json recipe;             // how a synthetic sequence was made (null for real data)
  std::int64_t seed = 0;             // the generator's seed (0 for real data)
};

// Throws Error naming the file (and the line for invalid JSON) and the key at fault.
SequenceInfo ReadSequenceInfo(const std::string& path);
SequenceInfo ParseSequenceInfo(const std::string& name, const std::string& contents);
// Validates `info` like the reader (an Error naming `path`), then writes atomically.
void WriteSequenceInfo(const std::string& path, const SequenceInfo& info);

// Paths of the layout's files inside sequence folder `dir`.
namespace sequence_layout {
std::string InfoPath(const std::string& dir);
std::string CalibrationPath(const std::string& dir);
std::string ImagePath(const std::string& dir, const std::string& camera, int frame);
std::string MaskPath(const std::string& dir, const std::string& camera, int frame);
std::string KeypointsPath(const std::string& dir, const std::string& camera, int frame);
std::string GroundTruthDir(const std::string& dir);
std::string GroundTruthMotionPath(const std::string& dir);
std::string GroundTruthLandmarksPath(const std::string& dir);
std::string GroundTruthDeformationPath(const std::string& dir);
std::string GroundTruthMeshesPath(const std::string& dir);
}  // namespace sequence_layout

// What ReadLandmarkDetections does when a keypoints file does not exist. Whole frames for the
// losses are read with kNoDetection, the one policy (solve/frame_observations_io.h).
enum class MissingKeypoints {
  kError,        // throw an Error naming the file (synthetic sequences have every file)
  kNoDetection,  // all confidences 0 (real sequences where OpenPose skipped a frame)
};

class Sequence {
 public:
  // Reads dir/sequence.json and dir/calibration.calibration. `camera_subset` (names) selects
  // cameras, kept in info order; empty selects all. Throws Error for an unknown name (listing the
  // available ones) and for a listed camera the calibration lacks.
  static Sequence Open(const std::string& dir, const std::vector<std::string>& camera_subset = {});

  const std::string& dir() const { return dir_; }
  const SequenceInfo& info() const { return info_; }
  // The selected cameras, in info order; camera indices below index this rig.
  const Rig& rig() const { return rig_; }
  int NumCameras() const { return rig_.Size(); }

  // info's character, landmarks and graph paths resolved against dir ("" when null).
  std::string CharacterPath() const;
  std::string LandmarksPath() const;
  std::string GraphPath() const;

  std::string ImagePath(int camera, int frame) const;
  std::string MaskPath(int camera, int frame) const;
  std::string KeypointsPath(int camera, int frame) const;

  // CV_8UC3 BGR. Throws Error naming the file when it is missing or unreadable.
  cv::Mat ReadImage(int camera, int frame) const;
  // CV_8U, 0 or 255 (pixels >= 128 are foreground), the camera's size. Throws Error naming the
  // file when it is missing, unreadable or of another size.
  cv::Mat ReadMask(int camera, int frame) const;
  // Per landmark (x px, y px, confidence) from the BODY_25 keypoint of its openpose_index;
  // confidence 0 for landmarks without one and when no person is selected (SelectPerson with
  // `person_id`). Confidences are as detected (thresholding is the losses' business). With
  // `degenerate`, the landmarks (indices, increasing) whose keypoint was read as missing for its
  // degenerate values (NaN, infinities, absurd coordinates, negative confidences; io/openpose.h).
  std::vector<Eigen::Vector3d> ReadLandmarkDetections(
      int camera, int frame, const LandmarkSet& landmarks, int person_id = -1,
      MissingKeypoints missing = MissingKeypoints::kError,
      std::vector<int>* degenerate = nullptr) const;

  // Whether the sequence has a gt/ folder (synthetic sequences). Each reader below throws an Error
  // naming its file when that file is absent.
  bool HasGroundTruth() const;
  std::string GroundTruthMotionPath() const;
  std::string GroundTruthLandmarksPath() const;
  std::string GroundTruthDeformationPath() const;
  std::string GroundTruthMeshesPath() const;
  // The frame index column of the motion is the frame number.
  Motion ReadGroundTruthMotion(int expected_dofs = -1) const;
  FramePoints ReadGroundTruthLandmarks() const;  // world mm
  DeformationSequence ReadGroundTruthDeformation(int expected_nodes = -1) const;
  MeshSequence ReadGroundTruthMeshes(int expected_vertices = -1) const;

 private:
  const std::string& CameraName(int camera) const;  // throws for an index out of range

  std::string dir_;
  SequenceInfo info_;
  Rig rig_;
};

// `path` (absolute, or relative to the working folder) as sequence.json of folder `dir` holds it:
// relative to dir when the two share their first folder below the root (a project tree moved or
// copied as a whole keeps working: /work/seq and /work/shared/x give "../shared/x"), else
// absolute (/usr/share/... from /work/...). "" stays "".
std::string PathForSequence(const std::string& dir, const std::string& path);

// Creates dir, its images/, masks/ and keypoints/ folders (one sub-folder per info camera) and gt/
// when `with_ground_truth`, then writes calibration.calibration (the rig's cameras in info order;
// every info camera must be in the rig) and sequence.json last, each atomically, so a folder with
// a sequence.json has a complete calibration. Absolute character, landmarks and graph paths are
// written through PathForSequence.
void CreateSequenceLayout(const std::string& dir, const SequenceInfo& info, const Rig& rig,
                          bool with_ground_truth = false);

}  // namespace deepcap
