// deepcap infer --run=RUN --dataset=SEQ [--input_camera=NAME] [--frames=a:b[:step]] --out=PRED
// Monocular capture with a trained PoseNet (lib/learn/posenet_inference.h): writes
// landmarks3d.json, meshes.meshes, motion.motion and report.json, which `deepcap eval` reads.
#include <iostream>

#include "apps/commands.h"
#include "learn/posenet_inference.h"

DEFINE_string(run, "", "a `deepcap train --net=posenet` run folder");
DECLARE_string(dataset);
DECLARE_string(input_camera);
DECLARE_string(frames);
DECLARE_string(out);
DECLARE_int32(threads);
DECLARE_string(device);

namespace deepcap {

int RunInfer() {
  PoseNetInferenceOptions options;
  options.run = FLAGS_run;
  options.dataset = FLAGS_dataset;
  options.input_camera = FLAGS_input_camera;
  options.frames = FLAGS_frames;
  options.out = FLAGS_out;
  options.threads = FLAGS_threads;
  options.device = FLAGS_device;
  InferPoseNet(options, std::cerr);
  std::printf("infer: prediction in %s\n", options.out.c_str());
  return 0;
}

}  // namespace deepcap
