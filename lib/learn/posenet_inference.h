// Monocular inference with a trained PoseNet run (the paper's test time): per frame, the crop
// around the input camera's detections (background removed when the sequence has masks),
// PoseNet, then the translation from the global alignment layer with that one camera's rays.
// Writes into PRED, in the layout `deepcap eval` reads:
//   landmarks3d.json  world landmarks (mm)
//   meshes.meshes     the template skinned (dual quaternions) at the predicted pose, world mm
//   motion.motion     the predicted DOFs; the root rotation is relative to the input camera
//                     (world = W model + t with W = ModelFrameOfCamera; W and each frame's t
//                     are in report.json)
//   report.json       per frame: milliseconds for crop, network and alignment + skinning,
//                     "status" and "warnings" (below)
// With a DefNet run (options.defnet), DefNet regresses the graph's A, T from the same crop and
// meshes.meshes holds the deformed template (Eq. 10); deformation.json (io/deformation_io.h)
// holds A, T per frame and the report DefNet's milliseconds (network and deformation layer).
// With smoothing on, landmarks3d.json and meshes.meshes are filtered over time
// (layers/temporal_smoothing.h; recorded in report.json) and motion.motion stays per frame.
// Degenerate footage goes on, and every output is finite: each frame's "warnings" name what was
// degenerate ("invalid_keypoint:<cam>/landmark <m>" for NaN, infinite or negative values in its
// OpenPose file, "empty_mask:<cam>" (the crop then keeps its background),
// "one_detection:<cam>" (the depth along its ray is unknown), "behind_camera:<cam>/landmark <m>"
// (placed behind the camera by the alignment, as one detection can), "no_detections",
// "non_finite_prediction", "non_finite_deformation"); a frame that could not be captured from its
// own crop holds the prediction of the last frame before it that could (before the first such
// frame, the first): "status" "held" with "held_from" (else "predicted"), and the report's
// "skipped_frames" lists them. A selection where no frame can be captured is an Error.
// This header keeps torch out of its includes.
#pragma once

#include <ostream>
#include <string>

#include "core/temporal_filter.h"

namespace deepcap {

struct PoseNetInferenceOptions {
  std::string run;           // a `deepcap train --net=posenet` run folder
  std::string dataset;       // the sequence to capture
  std::string input_camera;  // its name; empty: the first camera
  std::string frames;        // a selection by frame number (SelectFrameNumbers); empty: all
  std::string out;           // PRED
  std::string defnet;        // a `deepcap train --net=defnet` run; empty: PoseNet alone
  int threads = 0;           // 0: all cores
  std::string device = "cpu";
  bool use_masks = true;  // remove the crop's background with the sequence's masks, if any
  // Frames per forward pass (offline footage: fewer, larger passes); the outputs are those of
  // one frame at a time, to float rounding.
  int batch = 1;
  bool smooth = false;  // filter the output over time with `smoothing`
  TemporalFilterOptions smoothing;
};

void InferPoseNet(const PoseNetInferenceOptions& options, std::ostream& progress);

}  // namespace deepcap
