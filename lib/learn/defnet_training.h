// Trains DefNet with weak multi-view supervision (Sec. 3.3) while PoseNet stays frozen: each
// sample is a uniformly drawn training frame f' and camera c' (seeded); DefNet sees c''s crop and
// regresses the graph's A, T; PoseNet's pose of that crop (learn/crop_poses.h) poses the deformed
// template (Eq. 10), and the loss is L_sil over the training cameras' masks (at the reduced
// resolution of learn/silhouette_cache.h), L_kpg over their detections and L_arap, evaluated by
// the Ceres functors MVBL's deformation stage solves with, through the energy bridge (J^T r
// w.r.t. A and T). Options change what each sample's pose is (perturbed) and what the network
// sees (the crop, or the crop and the posed template rendered into it: learn/pose_input.h).
// The run folder RUN_D holds, as a PoseNet run does (learn/posenet_training.h):
//   run.json, crops.bin/.json (linked from the PoseNet run when it holds the same crops),
//   graph.json (the embedded graph the outputs belong to), posenet_poses.bin, log.csv
//   (iteration,loss_total,silhouette,keypoint_graph,arap,lr,seconds,data_s,network_s,bridge_s),
//   loss.png, checkpoint.pt and the final defnet.pt; a killed run resumes exactly.
// DefNet takes PoseNet's backbone, width, crop size and margin (the two share a crop at test
// time), and by default starts its backbone from PoseNet's trained one.
// Data-parallel (`distributed`) as PoseNet's training: each process its slice of the combined
// batch, batch norms and gradients over all processes, rank 0 preparing the run folder (graph,
// crop cache, PoseNet's poses, run.json) and writing the logs and checkpoints; run.json records
// "world_size", timing.csv adds allreduce_s.
// This header keeps torch out of its includes.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

namespace deepcap {

class Distributed;

struct DefNetTrainingOptions {
  std::string posenet;  // RUN_P, a trained PoseNet run (frozen)
  std::string dataset;  // a sequence folder with masks
  std::string out;      // RUN_D
  std::string cameras;  // training cameras, comma-separated; empty: all
  std::string frames;   // a selection by frame number (SelectFrameNumbers); empty: all
  // An embedded graph file (deepcap build-graph); empty: graph_nodes nodes from the template.
  std::string graph;
  int graph_nodes = 500;
  int iterations = 1500;
  int batch = 16;
  double lr = 1e-4;
  std::string lr_schedule = "cosine";
  bool augment = true;
  bool use_masks = true;  // remove the crops' background (the silhouettes always need the masks)
  double crop_scale_jitter = 0.1, crop_shift_jitter = 0.05;
  double silhouette_scale = 0.5;  // resolution of the masks the silhouette term sees
  // Per sample, the silhouettes of a seeded subset of this many cameras, the term scaled by
  // cameras / subset (its expectation is the term over all); 0: all.
  int silhouette_cameras = 4;
  double silhouette_weight = 1.0, keypoint_graph_weight = 1.0;
  // A third of MVBL's (solve/mvbl.h): on the DDC recipe 0.03 gains 0.3 AMVIoU over 0.1 and keeps
  // the surface better than PoseNet's (0.01 gains 0.4 but makes it worse; README).
  double arap_weight = 0.03;
  bool init_from_posenet = true;  // the backbone starts from PoseNet's weights
  // The frozen PoseNet's pose of each sample from the augmented crop DefNet sees (one more
  // forward pass a step), instead of its pose of the un-augmented crop computed once.
  bool posenet_on_augmented_crops = false;
  // Cross-fitted poses: PoseNet runs (comma-separated; `train --net=posenet --frames=...` on
  // this dataset, with the crops of `posenet`) that each left out some training frames; each
  // crop is posed by the first one that did not train on its frame, so DefNet learns under the
  // larger errors PoseNet makes on frames it has not seen. Empty: `posenet`. (On the DDC recipe
  // worse than `posenet`'s own poses: the folds' errors are not the full PoseNet's; README.)
  std::string pose_folds;
  // A pose-conditioned DefNet (learn/pose_input.h): besides the crop, the network sees the
  // undeformed template at its sample's pose rendered into the crop (geometric jitter included).
  bool pose_input = false;
  // A node head (learn/defnet.h): each node's A and T also from the backbone's feature maps
  // sampled where the sample's posed template puts that node in the crop (learn/node_input.h).
  bool node_head = false;
  // The node head's learning rate as a multiple of lr: it starts from scratch (its last layer at
  // zero, so its first layers learn only once that one has), the backbone from PoseNet's.
  double node_head_lr_scale = 10;
  // Where each sample's posed template is put. "detections": t of the global alignment to the
  // training cameras' detections (the paper's). "pelvis": then moved so that its pelvis lands on
  // the one the training cameras' detections triangulate to (frames where it does not keep the
  // first), as AMVIoU's protocol puts the prediction on the true pelvis (eval/evaluation.h):
  // DefNet then learns its deformation for the placement it is judged at (on the DDC recipe
  // +0.6 AMVIoU and a better surface; README). run.json records it unless "detections", the
  // placement of runs made before the option.
  std::string placement = "pelvis";
  // Each sample's pose is its crop's pose with seeded Gaussian noise of this standard deviation
  // (DOF units: rad) on every regressed DOF, kept within the joint limits, and t aligned again:
  // DefNet then trains under pose errors as large as PoseNet's on motion it has not seen, which
  // only a pose-conditioned DefNet can tell apart. 0: off.
  double pose_perturbation = 0;
  // A DefNet run whose weights start this one (fine-tuning; its graph must be this run's).
  std::string init_run;
  uint64_t seed = 1;
  int threads = 0;
  int checkpoint_every = 200;
  std::string device = "cpu";
  int stop_after = -1;  // testing
  // This process's group of a data-parallel run; null: one process.
  const Distributed* distributed = nullptr;
};

// Trains (or resumes) the run; false when stopped by stop_after.
bool TrainDefNet(const DefNetTrainingOptions& options, std::ostream& progress);

}  // namespace deepcap
