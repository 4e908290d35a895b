// The synthetic multi-view studio: a character moved by a motion, deformed beyond skinning by
// a secondary-motion simulation on its graph nodes, seen by a studio rig. Writes the sequence
// layout of io/sequence.h (datasets/README.md): per frame and camera a textured, Lambert-shaded
// JPEG, the exact foreground mask (PNG) and simulated OpenPose BODY_25 detections (noise,
// confidences, misses of occluded landmarks and at random, left/right swaps), plus ground truth
// and, when the recipe names a graph mesh, the graph it deforms (SEQ/graph.json, named in
// sequence.json).
// Frames render in parallel; every file is written atomically and each finished frame leaves a
// marker, so an interrupted run resumes where it stopped and produces identical files. All
// randomness is seeded per (seed, frame, camera).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "synth/synth_recipe.h"

namespace deepcap {

struct SynthOptions {
  std::string recipe;  // datasets/<name>.json
  std::string split = "test";
  std::string frames;          // overrides the split's frames (core/frame_selection.h)
  std::string character;       // overrides the recipe's character
  std::string motion;          // overrides the split's motion
  std::string retarget_map;    // overrides the recipe's map for a BVH motion
  int cameras = 0;             // 0: the recipe's
  int pose_copies = -1;        // copies of augmented poses (pose_augmentation.h); -1: recipe's
  int64_t seed = -1;           // -1: the recipe's
  std::string out;             // the sequence folder
  int threads = 0;             // 0: hardware concurrency
  int stop_after_frames = -1;  // for tests of resuming: stop after rendering this many frames
};

struct SynthStats {
  int frames = 0;           // selected
  int frames_rendered = 0;  // this run
  int frames_skipped = 0;   // already complete (resumed)
  int camera_frames = 0;    // rendered this run
  double seconds = 0.0;     // rendering wall time of this run
  // Mean over cameras of the IoU (%) lost by the skinned-only surface against the ground truth,
  // at the middle selected frame: how much non-rigid deformation the sequence holds.
  double skinned_iou_loss_percent = 0.0;
  std::string retarget_map;  // the map a BVH motion was retargeted with; empty for .motion files
};

// SEQ/clean_plates/<camera>.png: what a camera sees without the person, written when the recipe's
// background is static (flat green, a green screen, photos per camera), for background
// subtraction (deepcap key --method=background).
std::string CleanPlatePath(const std::string& sequence_dir, const std::string& camera);

SynthStats RunSynth(const SynthOptions& options, std::ostream* progress);

}  // namespace deepcap
