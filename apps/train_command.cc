// deepcap train --net=posenet --dataset=SEQ --out=RUN [--backbone=resnet18|resnet34|resnet50]
//   [--input=128] [--iterations=N] [--batch=B] [--lr=X] [--cameras=LIST] [--frames=a:b[:step]]
//   [--init=FILE] [--seed=S] [--threads=N] [--checkpoint_every=N] [--device=cpu]
// deepcap train --net=defnet --posenet=RUN_P --dataset=SEQ --out=RUN_D [--graph=GRAPH]
//   [--silhouette_scale=0.5] [--silhouette_cameras=4] [--pose_folds=RUN,RUN]
//   [the options above but backbone and input]
// Trains PoseNet (lib/learn/posenet_training.h) or, with PoseNet frozen, DefNet
// (lib/learn/defnet_training.h) with weak multi-view supervision: progress with ETA and the loss
// per term; RUN/run.json, log.csv, loss.png, checkpoints; started again with the same flags, a
// killed run resumes exactly.
// Data-parallel over processes and machines when the environment names a group (torchrun's RANK,
// WORLD_SIZE, MASTER_ADDR, MASTER_PORT, or SLURM's SLURM_PROCID, SLURM_NTASKS; see
// lib/learn/distributed.h): --batch is each process's share.
#include <iostream>
#include <memory>
#include <stdexcept>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/string_list.h"
#include "learn/defnet_training.h"
#include "learn/distributed.h"
#include "learn/posenet_training.h"

DEFINE_string(net, "posenet", "the network to train: posenet, or defnet (with --posenet)");
DEFINE_string(posenet, "", "defnet: the trained PoseNet run (frozen) whose poses DefNet deforms");
DEFINE_int32(graph_nodes, deepcap::DefNetTrainingOptions().graph_nodes,
             "defnet without --graph: nodes of the embedded graph built from the template");
DEFINE_double(silhouette_scale, deepcap::DefNetTrainingOptions().silhouette_scale,
              "defnet: resolution of the masks the silhouette term sees (0.5: half)");
DEFINE_int32(silhouette_cameras, deepcap::DefNetTrainingOptions().silhouette_cameras,
             "defnet: per sample, the silhouettes of a seeded random subset of this many cameras "
             "(0: all)");
DEFINE_bool(init_from_posenet, true, "defnet: start DefNet's backbone from PoseNet's weights");
DEFINE_bool(posenet_on_augmented_crops, false,
            "defnet: pose each sample by PoseNet on the augmented crop DefNet sees (one more "
            "forward pass a step) instead of once per crop without augmentation");
DEFINE_bool(pose_input, false,
            "defnet: pose-conditioned, the network also sees the posed template rendered into its "
            "crop (coverage and rest-frame position per pixel)");
DEFINE_bool(node_head, false,
            "defnet: each node's deformation also from the feature maps sampled where the posed "
            "template puts that node in the crop");
DEFINE_double(node_head_lr_scale, deepcap::DefNetTrainingOptions().node_head_lr_scale,
              "defnet: the node head's learning rate as a multiple of --lr");
DEFINE_string(placement, deepcap::DefNetTrainingOptions().placement,
              "defnet: each sample's template placed by t aligned to the detections, or moved "
              "onto the pelvis they triangulate (pelvis; AMVIoU's protocol)");
DEFINE_double(pose_perturbation, 0,
              "defnet: Gaussian noise (rad) on each sample's regressed DOFs, t aligned again, so "
              "that a pose-conditioned DefNet learns to correct poses as wrong as on new motion");
DEFINE_string(pose_folds, "",
              "defnet: PoseNet runs (comma-separated) trained on parts of the frames; each crop "
              "is posed by one that did not train on its frame (cross-fitted poses)");
DEFINE_string(backbone, "resnet18", "resnet18, resnet34 or resnet50");
DEFINE_int32(width, 64, "the backbone's first channel count (64: the standard networks)");
DEFINE_int32(input, 128, "crop size in pixels (128: the CPU default; 256: the paper's)");
DEFINE_int32(iterations, 0, "training iterations (0: 8000 for posenet, 1500 for defnet)");
DEFINE_int32(batch, 0,
             "train: samples per iteration (0: 32 for posenet, 16 for defnet); infer: frames per "
             "forward pass, for offline footage (0: 1; the same predictions to float rounding)");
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
              "train: pretrained backbone weights, a TorchScript file or a state dict saved with "
              "torch.save (e.g. torchvision's ImageNet ResNet; empty: from scratch); mvbl: a "
              "prediction folder (infer, mvbl, gt/) each frame starts from");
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
DECLARE_string(graph);
DECLARE_double(silhouette_weight);
DECLARE_double(keypoint_graph_weight);
DECLARE_double(arap_weight);

namespace deepcap {

namespace {

void ParseCropJitter(double* zoom, double* shift) {
  const std::vector<std::string> jitter = SplitList(FLAGS_crop_jitter);
  try {
    if (jitter.size() != 2) throw std::invalid_argument("two values");
    *zoom = std::stod(jitter[0]);
    *shift = std::stod(jitter[1]);
  } catch (const std::exception&) {
    throw Error("--crop_jitter: expected ZOOM,SHIFT (e.g. 0.1,0.05), found '" + FLAGS_crop_jitter +
                "'");
  }
}

// This process's group from the environment (one process without the variables); --threads=0
// then means the group's default threads per process.
std::unique_ptr<Distributed> JoinGroup(int* threads) {
  const DistributedEnvironment environment = ReadDistributedEnvironment();
  if (environment.size == 1) return std::make_unique<Distributed>();
  if (*threads == 0) *threads = environment.threads;
  std::cerr << "train: rank " << environment.rank << " of " << environment.size << " (from "
            << environment.source << "), " << *threads << " threads, group at "
            << environment.master_addr << ":" << environment.master_port << "\n";
  return std::make_unique<Distributed>(environment);
}

int RunTrainDefNet() {
  DefNetTrainingOptions options;
  options.posenet = FLAGS_posenet;
  options.dataset = FLAGS_dataset;
  options.out = FLAGS_out;
  options.cameras = FLAGS_cameras;
  options.frames = FLAGS_frames;
  options.graph = FLAGS_graph;
  options.graph_nodes = FLAGS_graph_nodes;
  if (FLAGS_iterations != 0) options.iterations = FLAGS_iterations;
  if (FLAGS_batch != 0) options.batch = FLAGS_batch;
  options.lr = FLAGS_lr;
  options.lr_schedule = FLAGS_lr_schedule;
  options.augment = FLAGS_augment;
  options.use_masks = FLAGS_use_masks;
  ParseCropJitter(&options.crop_scale_jitter, &options.crop_shift_jitter);
  options.silhouette_scale = FLAGS_silhouette_scale;
  options.silhouette_cameras = FLAGS_silhouette_cameras;
  options.silhouette_weight = FLAGS_silhouette_weight;
  options.keypoint_graph_weight = FLAGS_keypoint_graph_weight;
  // --arap_weight is MVBL's flag too (default 0.1): DefNet's own default unless it is given.
  options.arap_weight = gflags::GetCommandLineFlagInfoOrDie("arap_weight").is_default
                            ? DefNetTrainingOptions().arap_weight
                            : FLAGS_arap_weight;
  options.init_from_posenet = FLAGS_init_from_posenet;
  options.posenet_on_augmented_crops = FLAGS_posenet_on_augmented_crops;
  options.pose_folds = FLAGS_pose_folds;
  options.pose_input = FLAGS_pose_input;
  options.node_head = FLAGS_node_head;
  options.placement = FLAGS_placement;
  options.node_head_lr_scale = FLAGS_node_head_lr_scale;
  options.pose_perturbation = FLAGS_pose_perturbation;
  options.seed = FLAGS_seed < 0 ? 1 : static_cast<uint64_t>(FLAGS_seed);
  options.threads = FLAGS_threads;
  options.checkpoint_every = FLAGS_checkpoint_every;
  options.device = FLAGS_device;
  options.stop_after = FLAGS_stop_after;
  if (options.checkpoint_every < 1) throw Error("--checkpoint_every: expected at least 1");
  const std::unique_ptr<Distributed> group = JoinGroup(&options.threads);
  options.distributed = group.get();
  // Before minutes of work; by rank 0 alone, which writes the folder (and whose temporaries the
  // others must not take for stale ones).
  if (!options.out.empty() && group->main()) CheckOutputFolder(options.out);
  if (!TrainDefNet(options, std::cerr)) {
    std::printf("train: stopped after %d iterations; rerun to resume\n", FLAGS_stop_after);
    return 0;
  }
  if (group->main())
    std::printf("train: %d iterations, model in %s/defnet.pt\n", options.iterations,
                options.out.c_str());
  return 0;
}

}  // namespace

int RunTrain() {
  if (FLAGS_net == "defnet") return RunTrainDefNet();
  if (FLAGS_net != "posenet")
    throw Error("--net: expected posenet or defnet, found '" + FLAGS_net + "'");
  if (!FLAGS_posenet.empty()) throw Error("--posenet: only for --net=defnet");
  if (!FLAGS_pose_folds.empty()) throw Error("--pose_folds: only for --net=defnet");
  PoseNetTrainingOptions options;
  options.dataset = FLAGS_dataset;
  options.out = FLAGS_out;
  options.cameras = FLAGS_cameras;
  options.frames = FLAGS_frames;
  options.backbone = FLAGS_backbone;
  options.width = FLAGS_width;
  options.input = FLAGS_input;
  if (FLAGS_iterations != 0) options.iterations = FLAGS_iterations;
  if (FLAGS_batch != 0) options.batch = FLAGS_batch;
  options.lr = FLAGS_lr;
  options.lr_schedule = FLAGS_lr_schedule;
  options.landmark_schedule = FLAGS_landmark_schedule;
  options.augment = FLAGS_augment;
  options.use_masks = FLAGS_use_masks;
  ParseCropJitter(&options.crop_scale_jitter, &options.crop_shift_jitter);
  options.seed = FLAGS_seed < 0 ? 1 : static_cast<uint64_t>(FLAGS_seed);
  options.threads = FLAGS_threads;
  options.checkpoint_every = FLAGS_checkpoint_every;
  options.device = FLAGS_device;
  options.stop_after = FLAGS_stop_after;
  options.init = FLAGS_init;
  options.mean_pose_frames = FLAGS_mean_pose_frames;
  if (options.checkpoint_every < 1) throw Error("--checkpoint_every: expected at least 1");
  const std::unique_ptr<Distributed> group = JoinGroup(&options.threads);
  options.distributed = group.get();
  // Before minutes of work; by rank 0 alone, which writes the folder (and whose temporaries the
  // others must not take for stale ones).
  if (!options.out.empty() && group->main()) CheckOutputFolder(options.out);
  if (!TrainPoseNet(options, std::cerr)) {
    std::printf("train: stopped after %d iterations; rerun to resume\n", FLAGS_stop_after);
    return 0;
  }
  if (group->main())
    std::printf("train: %d iterations, model in %s/posenet.pt\n", options.iterations,
                options.out.c_str());
  return 0;
}

}  // namespace deepcap
