// The tiny PoseNet training set-up of the learn tests: the small DDC sequence (3 cameras, 2 px
// detection noise) and a narrow network on small crops, so a run takes seconds.
#pragma once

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

}  // namespace deepcap::testing
