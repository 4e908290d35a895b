// deepcap adapt --run=RUN_P [--defnet=RUN_D] --dataset=SEQ --input_camera=NAME [--iterations=400]
//   [--lr=2e-5] [--batch=32] [--frames=a:b[:step]] [--seed=S] [--threads=N] --out=RUN_A
// In-the-wild domain adaptation (lib/learn/posenet_adaptation.h): PoseNet fine-tuned on the
// monocular test footage with the single-view keypoint and limit losses; RUN_A is a PoseNet run
// that `deepcap infer --run=RUN_A` uses; with --defnet, DefNet too (L_sil, L_kpg, L_arap in the
// input view), into RUN_A/defnet. Progress, checkpoints and exact resume as `train`.
#include <iostream>

#include "apps/commands.h"
#include "learn/posenet_adaptation.h"

DEFINE_string(defnet, "",
              "adapt: a DefNet run to adapt after PoseNet (into OUT/defnet; needs the footage's "
              "masks); infer: a DefNet run whose deformation the meshes get");
DECLARE_string(run);
DECLARE_bool(use_masks);
DECLARE_string(dataset);
DECLARE_string(input_camera);
DECLARE_string(frames);
DECLARE_string(out);
DECLARE_int32(iterations);
DECLARE_int32(batch);
DECLARE_double(lr);
DECLARE_int32(checkpoint_every);
DECLARE_string(device);
DECLARE_int32(stop_after);
DECLARE_int64(seed);
DECLARE_int32(threads);

namespace deepcap {
namespace {

bool IsDefault(const char* flag) { return gflags::GetCommandLineFlagInfoOrDie(flag).is_default; }

}  // namespace

int RunAdapt() {
  if (FLAGS_out.empty()) throw Error("--out: expected a folder for the adapted run");
  PoseNetAdaptationOptions options;
  options.run = FLAGS_run;
  options.dataset = FLAGS_dataset;
  options.input_camera = FLAGS_input_camera;
  options.frames = FLAGS_frames;
  options.out = FLAGS_out;
  options.defnet = FLAGS_defnet;
  // train's flags with adapt's own defaults unless given.
  if (!IsDefault("iterations")) options.iterations = FLAGS_iterations;
  if (!IsDefault("lr")) options.lr = FLAGS_lr;
  if (!IsDefault("batch")) options.batch = FLAGS_batch;
  if (!IsDefault("checkpoint_every")) options.checkpoint_every = FLAGS_checkpoint_every;
  options.seed = FLAGS_seed < 0 ? 1 : static_cast<uint64_t>(FLAGS_seed);
  options.threads = FLAGS_threads;
  options.device = FLAGS_device;
  options.stop_after = FLAGS_stop_after;
  options.use_masks = !IsDefault("use_masks") && FLAGS_use_masks;  // off unless asked for
  if (!AdaptPoseNet(options, std::cerr)) {
    std::printf("adapt: stopped after %d iterations; rerun to resume\n", FLAGS_stop_after);
    return 0;
  }
  std::printf("adapt: %d iterations, adapted PoseNet in %s/posenet.pt\n", options.iterations,
              options.out.c_str());
  if (!options.defnet.empty())
    std::printf("adapt: adapted DefNet in %s/defnet/defnet.pt\n", options.out.c_str());
  return 0;
}

}  // namespace deepcap
