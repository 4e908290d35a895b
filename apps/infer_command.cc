// deepcap infer --run=RUN [--defnet=RUN_D] --dataset=SEQ [--input_camera=NAME]
// [--frames=a:b[:step]] [--batch=N]
//   --out=PRED
//   [--smooth=N] [--smooth_filter=gaussian|one_euro] [--smooth_online] [--one_euro=F,B,D]
// Monocular capture with a trained PoseNet (lib/learn/posenet_inference.h): writes
// landmarks3d.json, meshes.meshes, motion.motion and report.json, which `deepcap eval` reads; with
// a DefNet run the meshes are deformed and deformation.json holds A, T.
#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/string_list.h"
#include "learn/posenet_inference.h"

DEFINE_string(run, "", "a `deepcap train --net=posenet` run folder");
DEFINE_int32(smooth, 0,
             "temporal smoothing of the output vertices and landmarks: a Gaussian over this many "
             "frames (odd; 5: the paper's; 0: off); with --smooth_filter=one_euro any non-zero "
             "value turns the One Euro filter on");
DEFINE_bool(use_masks, true,
            "remove the crop's background with the sequence's masks when it has them (false: "
            "footage without masks, as in the wild)");
DEFINE_string(smooth_filter, "gaussian", "gaussian or one_euro (causal; see --one_euro)");
DEFINE_bool(smooth_online, false,
            "causal Gaussian (current and past frames only, for live use; lags ~0.8 sigma)");
DEFINE_string(one_euro, "1.0,0.01,1.0",
              "One Euro parameters MIN_CUTOFF_HZ,BETA,DERIVATIVE_CUTOFF_HZ (BETA in Hz per mm/s)");
DECLARE_string(dataset);
DECLARE_string(input_camera);
DECLARE_string(frames);
DECLARE_string(out);
DECLARE_int32(threads);
DECLARE_string(device);
DECLARE_string(defnet);
DECLARE_int32(batch);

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
  options.use_masks = FLAGS_use_masks;
  options.defnet = FLAGS_defnet;
  if (FLAGS_batch < 0) throw Error("--batch: expected 0 (one frame) or a frame count");
  options.batch = std::max(1, FLAGS_batch);
  if (FLAGS_smooth < 0) throw Error("--smooth: expected 0 (off) or a frame count");
  options.smooth = FLAGS_smooth > 0;
  options.smoothing.filter = ParseSmoothingFilter(FLAGS_smooth_filter);
  options.smoothing.window = FLAGS_smooth;
  options.smoothing.online = FLAGS_smooth_online;
  const std::vector<std::string> euro = SplitList(FLAGS_one_euro);
  try {
    if (euro.size() != 3) throw std::invalid_argument("three values");
    options.smoothing.min_cutoff_hz = std::stod(euro[0]);
    options.smoothing.beta = std::stod(euro[1]);
    options.smoothing.derivative_cutoff_hz = std::stod(euro[2]);
  } catch (const std::exception&) {
    throw Error("--one_euro: expected MIN_CUTOFF_HZ,BETA,DERIVATIVE_CUTOFF_HZ, found '" +
                FLAGS_one_euro + "'");
  }
  if (options.smooth && options.smoothing.filter == SmoothingFilter::kGaussian &&
      FLAGS_smooth % 2 == 0)
    throw Error("--smooth: expected an odd number of frames, found " +
                std::to_string(FLAGS_smooth));
  if (!options.out.empty()) CheckOutputFolder(options.out);  // before minutes of work
  InferPoseNet(options, std::cerr);
  std::printf("infer: prediction in %s\n", options.out.c_str());
  return 0;
}

}  // namespace deepcap
