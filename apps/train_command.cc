// deepcap train --net=posenet --dataset=SEQ --out=RUN [--backbone=resnet18|resnet34|resnet50]
//   [--input=128] [--iterations=N] [--batch=B] [--lr=X] [--cameras=LIST] [--frames=a:b[:step]]
//   [--init=FILE] [--seed=S] [--threads=N] [--checkpoint_every=N] [--device=cpu]
// Trains PoseNet with weak multi-view supervision (lib/learn/posenet_training.h): progress with
// ETA and the loss per term; RUN/run.json, log.csv, loss.png, checkpoints; started again with the
// same flags, a killed run resumes exactly.
#include <iostream>
#include <stdexcept>

#include "apps/commands.h"
#include "core/string_list.h"
#include "learn/posenet_training.h"

DEFINE_string(net, "posenet", "the network to train: posenet");
DEFINE_string(backbone, "resnet18", "resnet18, resnet34 or resnet50");
DEFINE_int32(width, 64, "the backbone's first channel count (64: the standard networks)");
DEFINE_int32(input, 128, "crop size in pixels (128: the CPU default; 256: the paper's)");
DEFINE_int32(iterations, deepcap::PoseNetTrainingOptions().iterations, "training iterations");
DEFINE_int32(batch, 32, "samples per iteration");
DEFINE_double(lr, 1e-4, "Adam's learning rate");
DEFINE_string(lr_schedule, "cosine", "constant, or cosine (down to 1% of --lr over the run)");
DEFINE_string(landmark_schedule, "0,300,600",
              "iterations from which the torso, limb and extremity landmarks count (lambda_m)");
DEFINE_bool(augment, true, "random brightness, contrast, saturation and hue");
DEFINE_string(crop_jitter, "0.1,0.05",
              "geometric crop augmentation ZOOM,SHIFT: a zoom from [1 - ZOOM, 1 + ZOOM] and a "
              "shift of up to SHIFT of the side per axis (0,0: off)");
DEFINE_int32(checkpoint_every, 200, "iterations between checkpoints");
DEFINE_string(device, "cpu", "torch device (cpu, or cuda with a CUDA build of LibTorch)");
DEFINE_string(init, "",
              "pretrained backbone weights: a TorchScript file or a state dict saved with "
              "torch.save (e.g. torchvision's ImageNet ResNet); empty: from scratch");
DEFINE_int32(mean_pose_frames, deepcap::PoseNetTrainingOptions().mean_pose_frames,
             "training frames whose MVBL pose-stage mean starts the head (0: the rest pose)");
DEFINE_int32(stop_after, -1, "testing: stop after this many iterations, leaving the checkpoint");
DECLARE_string(dataset);
DECLARE_string(out);
DECLARE_string(cameras);
DECLARE_string(frames);
DECLARE_int64(seed);
DECLARE_int32(threads);
DECLARE_bool(use_masks);

namespace deepcap {

int RunTrain() {
  if (FLAGS_net != "posenet")
    throw Error("--net: expected posenet (defnet comes with the deformation network), found '" +
                FLAGS_net + "'");
  PoseNetTrainingOptions options;
  options.dataset = FLAGS_dataset;
  options.out = FLAGS_out;
  options.cameras = FLAGS_cameras;
  options.frames = FLAGS_frames;
  options.backbone = FLAGS_backbone;
  options.width = FLAGS_width;
  options.input = FLAGS_input;
  options.iterations = FLAGS_iterations;
  options.batch = FLAGS_batch;
  options.lr = FLAGS_lr;
  options.lr_schedule = FLAGS_lr_schedule;
  options.landmark_schedule = FLAGS_landmark_schedule;
  options.augment = FLAGS_augment;
  options.use_masks = FLAGS_use_masks;
  const std::vector<std::string> jitter = SplitList(FLAGS_crop_jitter);
  try {
    if (jitter.size() != 2) throw std::invalid_argument("two values");
    options.crop_scale_jitter = std::stod(jitter[0]);
    options.crop_shift_jitter = std::stod(jitter[1]);
  } catch (const std::exception&) {
    throw Error("--crop_jitter: expected ZOOM,SHIFT (e.g. 0.1,0.05), found '" + FLAGS_crop_jitter +
                "'");
  }
  options.seed = FLAGS_seed < 0 ? 1 : static_cast<uint64_t>(FLAGS_seed);
  options.threads = FLAGS_threads;
  options.checkpoint_every = FLAGS_checkpoint_every;
  options.device = FLAGS_device;
  options.stop_after = FLAGS_stop_after;
  options.init = FLAGS_init;
  options.mean_pose_frames = FLAGS_mean_pose_frames;
  if (options.checkpoint_every < 1) throw Error("--checkpoint_every: expected at least 1");
  if (!TrainPoseNet(options, std::cerr)) {
    std::printf("train: stopped after %d iterations; rerun to resume\n", FLAGS_stop_after);
    return 0;
  }
  std::printf("train: %d iterations, model in %s/posenet.pt\n", options.iterations,
              options.out.c_str());
  return 0;
}

}  // namespace deepcap
