// deepcap mvbl --dataset=SEQ [--frames=a:b[:step]] [--cameras=NAME,NAME,...] [--graph=GRAPH]
//              [--stages=pose,deform] [--shard=i/n] [--pose_iterations=N]
//              [--deformation_iterations=N] [--refine_iterations=N] [--init=PRED] --out=OUT
// Multi-view baseline over a sequence (lib/solve/mvbl.h); --frames selects by frame number (as
// sequence.json and the file names number them: 800:810 on a sequence of frames 800..999). Writes
// OUT/motion.motion, OUT/deformation.json, OUT/meshes.meshes, OUT/landmarks3d.json and
// OUT/report.json.
// --init=PRED starts every frame from a prediction folder (solve/mvbl_init.h) instead of the
// previous frame's solution: no restarts, no dependence between frames.
// --shard=i/n fits the i-th (0-based) of n contiguous chunks of the selected frames, so a
// cluster array job can split a sequence; `deepcap merge --inputs=OUT0,OUT1,... --out=OUT` joins
// the shards' outputs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/frame_selection.h"
#include "core/heap_reuse.h"
#include "core/string_list.h"
#include "eval/vertex_error.h"
#include "io/graph_io.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "solve/mvbl.h"
#include "solve/mvbl_init.h"
#include "solve/mvbl_output.h"
#include "solve/mvbl_sequence.h"

DEFINE_string(stages, "pose,deform", "stages to run: pose, deform or both");
DEFINE_string(shard, "", "i/n: fit only the i-th of n contiguous chunks of the frames");
DEFINE_string(inputs, "", "merge: comma-separated mvbl output folders, in frame order");
DEFINE_bool(resume, true,
            "continue from OUT/mvbl_progress.jsonl, the frames a killed run already fitted");
DEFINE_int32(stop_after_frames, -1,
             "testing: stop after fitting this many frames, leaving the progress file");
DEFINE_int32(pose_iterations, deepcap::MvblOptions().pose_iterations,
             "pose stage: solver iterations per reweighting round");
DEFINE_int32(hand_iterations, deepcap::MvblOptions().hand_iterations,
             "hand stage: iterations fitting the DOFs no landmark moves (wrists, fingers) to the "
             "silhouettes, between the pose and deformation stages (0: off)");
DEFINE_double(hand_prior_weight, deepcap::MvblOptions().hand_prior_weight,
              "hand stage: weight of the pull of those DOFs to their start (px^2 per unit^2)");
DEFINE_double(hand_limit_weight, deepcap::MvblOptions().hand_limit_weight,
              "hand stage: L_limit weight on those DOFs (px^2 per unit^2 beyond a limit; 0: off)");
DEFINE_bool(data_to_model, false,
            "deformation stage: add the original's data-to-model silhouette pull (mask contours)");
DEFINE_double(keypoint_weight, deepcap::MvblOptions().weights.keypoint,
              "L_kp weight in the pose stage");
DEFINE_double(silhouette_weight, deepcap::MvblOptions().weights.silhouette,
              "deformation stage: L_sil weight");
DEFINE_double(arap_weight, deepcap::MvblOptions().weights.arap, "deformation stage: L_arap weight");
DEFINE_double(keypoint_graph_weight, deepcap::MvblOptions().weights.keypoint_graph,
              "deformation stage: L_kpg weight");
DEFINE_int32(refine_iterations, 0,
             "joint refinement of DOFs, t, A and T over all five terms after both stages (0: off)");
DEFINE_double(refine_keypoint_weight, deepcap::MvblOptions().refinement_keypoint_weight,
              "L_kp weight in the joint refinement");
DEFINE_int32(deformation_iterations, deepcap::MvblOptions().deformation_iterations,
             "deformation stage: solver iterations per frame");
DEFINE_string(deformation_solver, "cg",
              "deformation stage: cg or cholesky (our Levenberg-Marquardt on 6 x 6 node blocks, "
              "its steps by preconditioned conjugate gradients or CHOLMOD) or ceres (Ceres' "
              "SPARSE_NORMAL_CHOLESKY: the same iteration, 5 times slower)");
DEFINE_string(pose_solver, "dense",
              "pose stage: dense (our Levenberg-Marquardt on the free DOFs' dense normal "
              "equations) or ceres (Ceres' DENSE_QR with the held DOFs in a SubsetManifold)");
DEFINE_bool(log_solver, false, "print Ceres' progress and reports of the sparse stages to stderr");
DECLARE_string(dataset);
DECLARE_string(cameras);
DECLARE_string(frames);
DECLARE_string(graph);
DECLARE_string(graph_mesh);
DECLARE_string(init);
DECLARE_string(out);

namespace deepcap {

namespace {

// With true meshes (synthetic sequences), the fit's per-vertex error against them, over every
// fitted frame (eval/vertex_error.h): printed and written to OUT/vertex_error.json.
void ReportVertexError(const Sequence& sequence, const Character& character,
                       const std::string& out) {
  const std::string truth_path = sequence.GroundTruthMeshesPath();
  if (!std::filesystem::exists(truth_path)) return;
  const MeshSequence fitted = ReadSkeletoolMeshes(out + "/meshes.meshes");
  const MeshSequence truth = ReadSkeletoolMeshes(truth_path);
  std::vector<std::vector<Eigen::Vector3d>> predicted, expected;
  for (size_t f = 0; f < fitted.frame_ids.size(); ++f) {
    const auto it = std::find(truth.frame_ids.begin(), truth.frame_ids.end(), fitted.frame_ids[f]);
    if (it == truth.frame_ids.end()) continue;
    predicted.push_back(fitted.frames[f]);
    expected.push_back(truth.frames[it - truth.frame_ids.begin()]);
  }
  if (predicted.empty()) return;
  const VertexErrorSummary e = SummariseVertexErrors(predicted, expected, HandVertices(character));
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  nlohmann::json j = {{"frames", e.frames},
                      {"vertex_mean_mm", e.mean_mm},
                      {"vertex_median_mm", e.median_mm},
                      {"vertex_p95_mm", e.p95_mm},
                      {"vertex_max_mm", e.max_mm},
                      {"hand_vertices", e.hand_vertices},
                      {"hand_vertex_mean_mm", number(e.hand_mean_mm)},
                      {"hand_vertex_p95_mm", number(e.hand_p95_mm)}};
  WriteStringAtomically(out + "/vertex_error.json", j.dump(1) + "\n");
  std::printf(
      "mvbl: vertex error against %s over %d frames: median %.1f mm, p95 %.1f mm, hands mean "
      "%.1f mm\n",
      truth_path.c_str(), e.frames, e.median_mm, e.p95_mm, e.hand_mean_mm);
}

}  // namespace

int RunMvbl() {
  KeepFreedHeapForReuse();  // each frame's masks and fields are tens of MB freed and taken again
  UseOneOpenMpThreadUnlessSet();
  if (FLAGS_dataset.empty()) throw Error("--dataset: expected a sequence folder");
  if (FLAGS_out.empty()) throw Error("--out: expected an output folder");
  CheckOutputFolder(FLAGS_out);  // before minutes of work, not at the first write
  const Sequence sequence = Sequence::Open(FLAGS_dataset, SplitList(FLAGS_cameras));
  CharacterOptions character_options;
  character_options.landmarks_path = sequence.LandmarksPath();
  const Character character = LoadCharacter(sequence.CharacterPath(), character_options);
  MvblOptions options;
  options.pose_stage = FLAGS_stages.find("pose") != std::string::npos;
  options.deformation_stage = FLAGS_stages.find("deform") != std::string::npos;
  if (FLAGS_pose_iterations < 1 || FLAGS_deformation_iterations < 1)
    throw Error("--pose_iterations, --deformation_iterations: expected at least 1");
  options.pose_iterations = FLAGS_pose_iterations;
  options.deformation_iterations = FLAGS_deformation_iterations;
  if (FLAGS_hand_iterations < 0) throw Error("--hand_iterations: expected 0 or more");
  options.hand_iterations = FLAGS_hand_iterations;
  options.hand_prior_weight = FLAGS_hand_prior_weight;
  if (FLAGS_hand_limit_weight < 0) throw Error("--hand_limit_weight: expected 0 or more");
  options.hand_limit_weight = FLAGS_hand_limit_weight;
  if (FLAGS_refine_iterations < 0) throw Error("--refine_iterations: expected 0 or more");
  options.refinement_iterations = FLAGS_refine_iterations;
  options.refinement_keypoint_weight = FLAGS_refine_keypoint_weight;
  options.layout.data_to_model = FLAGS_data_to_model;
  options.weights.keypoint = FLAGS_keypoint_weight;
  options.weights.silhouette = FLAGS_silhouette_weight;
  options.weights.arap = FLAGS_arap_weight;
  options.weights.keypoint_graph = FLAGS_keypoint_graph_weight;
  options.log_solver = FLAGS_log_solver;
  if (FLAGS_deformation_solver == "cg") {
    options.deformation_solver = MvblDeformationSolver::kConjugateGradients;
  } else if (FLAGS_deformation_solver == "cholesky") {
    options.deformation_solver = MvblDeformationSolver::kCholesky;
  } else if (FLAGS_deformation_solver == "ceres") {
    options.deformation_solver = MvblDeformationSolver::kCeres;
  } else {
    throw Error("--deformation_solver: expected cg, cholesky or ceres, found '" +
                FLAGS_deformation_solver + "'");
  }
  if (FLAGS_pose_solver == "dense") {
    options.pose_solver = MvblPoseSolver::kDense;
  } else if (FLAGS_pose_solver == "ceres") {
    options.pose_solver = MvblPoseSolver::kCeres;
  } else {
    throw Error("--pose_solver: expected dense or ceres, found '" + FLAGS_pose_solver + "'");
  }
  if (!options.pose_stage && !options.deformation_stage)
    throw Error("--stages: expected pose, deform or pose,deform, found '" + FLAGS_stages + "'");
  // The graph: --graph, else the sequence's own (sequence.json "graph"), else one built from the
  // template.
  const std::string graph_path = FLAGS_graph.empty() ? sequence.GraphPath() : FLAGS_graph;
  EmbeddedGraph graph;
  if (!graph_path.empty()) {
    graph = ReadEmbeddedGraphFor(graph_path, character);
    if (FLAGS_graph.empty()) std::cerr << "mvbl: the sequence's graph " << graph_path << "\n";
  } else if (options.deformation_stage) {
    graph = BuildEmbeddedGraphFromTemplate(character.mesh, 500, character.vertex_rigidity, 0,
                                           LandmarkRestPositions(character));
  }

  MvblSequenceRun run;
  run.out = FLAGS_out;
  // Frames: the selection by frame number among the sequence's frames, then this shard's chunk.
  const std::vector<int> frames = SelectFrameNumbers(FLAGS_frames, sequence.info().frames);
  MvblRequest& request = run.request;
  request.frames = ShardFrames(frames, ParseShard(FLAGS_shard));
  request.dataset = FLAGS_dataset;
  request.cameras = FLAGS_cameras;
  request.graph = graph_path;
  request.stages = FLAGS_stages;
  request.pose_iterations = FLAGS_pose_iterations;
  request.deformation_iterations = FLAGS_deformation_iterations;
  request.refine_iterations = FLAGS_refine_iterations;
  request.refine_keypoint_weight = FLAGS_refine_keypoint_weight;
  request.hand_iterations = FLAGS_hand_iterations;
  request.hand_prior_weight = FLAGS_hand_prior_weight;
  request.hand_limit_weight = FLAGS_hand_limit_weight;
  request.pose_solver = FLAGS_pose_solver;
  request.deformation_solver = FLAGS_deformation_solver;
  request.keypoint_weight = FLAGS_keypoint_weight;
  request.silhouette_weight = FLAGS_silhouette_weight;
  request.arap_weight = FLAGS_arap_weight;
  request.keypoint_graph_weight = FLAGS_keypoint_graph_weight;
  request.data_to_model = FLAGS_data_to_model;
  run.observations.silhouettes = options.deformation_stage;
  run.observations.contours = options.deformation_stage && FLAGS_data_to_model;
  run.resume = FLAGS_resume;
  run.stop_after_frames = FLAGS_stop_after_frames;
  MvblStarts starts;
  if (!FLAGS_init.empty()) {
    starts = ReadMvblStarts(FLAGS_init, character, graph.NumNodes() > 0 ? &graph : nullptr);
    std::string missing;
    int num_missing = 0;
    for (int frame : request.frames) {
      if (starts.frames.count(frame)) continue;
      if (++num_missing <= 5) missing += (missing.empty() ? "" : ", ") + std::to_string(frame);
    }
    if (num_missing > 0)
      throw Error("--init=" + FLAGS_init + ": expected every frame to fit; " +
                  std::to_string(num_missing) + " missing (" + missing +
                  (num_missing > 5 ? ", ...)" : ")"));
    request.init = FLAGS_init;
    run.starts = &starts;
    std::cerr << "mvbl: each frame starts from the " << starts.kind << " prediction " << FLAGS_init
              << "\n";
  }
  if (!FitMvblSequence(sequence, character, graph.NumNodes() > 0 ? &graph : nullptr, options, run,
                       &std::cerr)) {
    std::printf("mvbl: stopped after %d frames; rerun to resume\n", FLAGS_stop_after_frames);
    return 0;
  }
  std::printf("mvbl: %zu frames written to %s\n", request.frames.size(), FLAGS_out.c_str());
  ReportVertexError(sequence, character, FLAGS_out);
  return 0;
}

int RunMerge() {
  if (FLAGS_inputs.empty() || FLAGS_out.empty())
    throw Error("merge: expected --inputs=DIR,DIR,... and --out=DIR");
  const MvblOutputs merged = MergeMvblOutputs(SplitList(FLAGS_inputs));
  WriteMvblOutputs(FLAGS_out, merged);
  std::printf("merge: %d frames written to %s\n", merged.motion.NumFrames(), FLAGS_out.c_str());
  return 0;
}

}  // namespace deepcap
