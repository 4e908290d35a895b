// In-the-wild domain adaptation (Sec. 3.4): a trained PoseNet fine-tuned on the monocular test
// footage itself, with the single-view losses only: L_kp over the input camera's detections (its
// global alignment with that one camera's rays) and L_limit. No 3D labels and no other view.
// The result is a PoseNet run (RUN_A, the layout of learn/posenet_training.h) that `deepcap infer`
// uses as any other; run.json records the run it started from (options.init_run).
// The network keeps the original run's backbone, width, input size, crop margin and
// augmentation; all landmarks count from the first iteration (the network is trained already).
// With a DefNet run (options.defnet), DefNet is adapted next, under the adapted PoseNet's poses,
// with the single-view losses of its kind: L_sil over the input camera's masks (the footage
// needs them: a segmentation of the test images) and L_kpg over its detections, with L_arap; the
// result is the DefNet run RUN_A/defnet (learn/defnet_training.h) that `deepcap infer --run=RUN_A
// --defnet=RUN_A/defnet` uses.
// This header keeps torch out of its includes.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

namespace deepcap {

struct PoseNetAdaptationOptions {
  std::string run;           // RUN_P: the trained PoseNet
  std::string dataset;       // the test footage (a sequence)
  std::string input_camera;  // its one camera; empty: the first
  std::string frames;        // a selection by frame number (SelectFrameNumbers); empty: all
  std::string out;           // RUN_A
  std::string defnet;        // RUN_D to adapt too (into RUN_A/defnet); empty: PoseNet alone
  int iterations = 400;
  int batch = 32;
  double lr = 2e-5;  // Adam, cosine decay: a fine-tuning rate
  uint64_t seed = 1;
  int threads = 0;
  int checkpoint_every = 100;
  std::string device = "cpu";
  // Remove the crops' background with the footage's masks; in the wild there are none.
  bool use_masks = false;
  int stop_after = -1;  // testing
};

// Adapts (or resumes adapting); false when stopped by stop_after.
bool AdaptPoseNet(const PoseNetAdaptationOptions& options, std::ostream& progress);

}  // namespace deepcap
