// The tiny PoseNet training set-up of the learn tests: the small DDC sequence (3 cameras, 2 px
// detection noise) and a narrow network on small crops, so a run takes seconds.
#pragma once

#include <ostream>
#include <string>

#include "learn/posenet_training.h"
#include "small_ddc_recipe.h"

namespace deepcap::testing {

// Synthesises DIR/seq and returns options training on it into DIR/OUT_NAME.
inline PoseNetTrainingOptions TinyPoseNetRun(const std::string& dir, const std::string& out_name,
                                             int iterations) {
  PoseNetTrainingOptions options;
  options.dataset = SynthesizeSmallDdcSequence(dir, 3, 2.0);
  options.out = dir + "/" + out_name;
  options.width = 4;
  options.input = 32;
  options.batch = 4;
  options.iterations = iterations;
  options.threads = 2;
  return options;
}

// Trains TinyPoseNetRun(dir, out_name, iterations) with its head starting at the rest pose (no
// mean-pose frames): the frozen PoseNet of the DefNet and inference tests. Its options go to
// `options`; false when training stopped early.
inline bool TrainTinyPoseNet(const std::string& dir, const std::string& out_name, int iterations,
                             std::ostream& progress, PoseNetTrainingOptions* options) {
  *options = TinyPoseNetRun(dir, out_name, iterations);
  options->mean_pose_frames = 0;
  return TrainPoseNet(*options, progress);
}

}  // namespace deepcap::testing
