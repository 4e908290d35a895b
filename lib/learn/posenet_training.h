// Trains PoseNet with weak multi-view supervision (Sec. 3.2): each sample is a uniformly drawn
// training frame f' and camera c' (seeded); the network sees c''s crop (the crop cache) and its
// loss is L_kp over every training camera's detections of f' in global-alignment mode with
// world_from_model = R_c'^T, plus L_limit, evaluated by the Ceres functors through the energy
// bridge, with the hierarchical landmark weights lambda_m.
// The run folder RUN holds:
//   run.json         everything needed to reproduce the run (dataset, character, options, seed)
//   crops.bin/.json  the crop cache (built once with progress; a killed build resumes)
//   log.csv          iteration,loss_total,keypoint,limit,lr,seconds (one row per iteration)
//   loss.png         the loss curve
//   checkpoint.pt    model, optimiser and random state, written atomically every N iterations
//   posenet.pt       the final model
// run.json also records the head's starting pose ("initial_pose", all DOFs) and the pretrained
// weights loaded.
// Started again with the same options, a killed run resumes from its last checkpoint and
// continues exactly as an uninterrupted run (same samples, same losses).
// Data-parallel (`distributed`, learn/distributed.h): each of N processes takes its slice of the
// combined batch of N * batch samples that one process would draw from the seed, the batch
// norms and the gradients are averaged over the processes, and the run steps as one process
// with batch N * batch. Rank 0 prepares the run folder (crop cache, run.json) and alone writes
// the logs, the plot and the checkpoints; the others read the folder (a file system every
// process shares), load rank 0's checkpoint to resume, and take rank 0's weights at the start.
// run.json records "world_size"; timing.csv then has data_s, network_s, bridge_s, allreduce_s.
// This header keeps torch out of its includes.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace deepcap {

class Distributed;

struct PoseNetTrainingOptions {
  std::string dataset;  // a sequence folder (io/sequence.h)
  std::string out;      // the run folder
  std::string cameras;  // training cameras, comma-separated names; empty: all
  std::string frames;   // a selection by frame number (a:b[:step], SelectFrameNumbers); empty: all
  std::string backbone = "resnet18";
  int width = 64;  // the backbone's first channel count (64: the standard networks)
  int input = 128;
  int iterations = 8000;
  int batch = 32;
  double lr = 1e-4;                    // Adam's base rate
  std::string lr_schedule = "cosine";  // learn/learning_rate.h
  // The iterations from which the torso, limb and extremity landmarks count.
  std::string landmark_schedule = "0,300,600";
  double crop_margin = 0.2;
  bool augment = true;    // colour jitter (learn/crop.h)
  bool use_masks = true;  // remove the crops' background with the sequence's masks
  // Geometric crop jitter (learn/crop.h): zoom and shift ranges; 0, 0 is off.
  double crop_scale_jitter = 0.1, crop_shift_jitter = 0.05;
  uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  int checkpoint_every = 200;
  std::string device = "cpu";
  // Pretrained backbone weights (learn/pretrained_weights.h); empty: trained from scratch.
  std::string init;
  // Training frames whose MVBL pose-stage mean starts the head (learn/mean_training_pose.h);
  // 0: the rest pose.
  int mean_pose_frames = 100;
  // A PoseNet run whose weights (all of them) start this one: fine-tuning, e.g. the domain
  // adaptation of learn/posenet_adaptation.h. Its backbone, width and outputs must match.
  std::string init_run;
  int stop_after = -1;  // testing: stop after this many iterations of this call
  // This process's group of a data-parallel run; null: one process.
  const Distributed* distributed = nullptr;
};

// Trains (or resumes) the run; progress with ETA and the loss per term go to `progress`.
// Returns false when stopped by stop_after.
bool TrainPoseNet(const PoseNetTrainingOptions& options, std::ostream& progress);

}  // namespace deepcap
