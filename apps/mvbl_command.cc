// deepcap mvbl --dataset=SEQ [--frames=a:b[:step]] [--cameras=NAME,NAME,...] [--graph=GRAPH]
//              [--stages=pose,deform] [--shard=i/n] [--pose_iterations=N]
//              [--deformation_iterations=N] [--refine_iterations=N] --out=OUT
// Multi-view baseline over a sequence (lib/solve/mvbl.h). Writes OUT/motion.motion,
// OUT/deformation.json, OUT/meshes.meshes, OUT/landmarks3d.json and OUT/report.json.
// --shard=i/n fits the i-th (0-based) of n contiguous chunks of the selected frames, so a
// cluster array job can split a sequence; `deepcap merge --inputs=OUT0,OUT1,... --out=OUT` joins
// the shards' outputs.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/frame_selection.h"
#include "io/deformation_io.h"
#include "io/graph_io.h"
#include "io/json_util.h"
#include "io/mesh_io.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "layers/deformation_layer.h"
#include "model/kinematics.h"
#include "solve/mvbl.h"

DEFINE_string(stages, "pose,deform", "stages to run: pose, deform or both");
DEFINE_string(shard, "", "i/n: fit only the i-th of n contiguous chunks of the frames");
DEFINE_string(inputs, "", "merge: comma-separated mvbl output folders, in frame order");
DEFINE_bool(resume, true,
            "continue from OUT/mvbl_progress.jsonl, the frames a killed run already fitted");
DEFINE_int32(stop_after_frames, -1,
             "testing: stop after fitting this many frames, leaving the progress file");
DEFINE_int32(pose_iterations, deepcap::MvblOptions().pose_iterations,
             "pose stage: solver iterations per reweighting round");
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
DECLARE_string(dataset);
DECLARE_string(cameras);
DECLARE_string(frames);
DECLARE_string(graph);
DECLARE_string(graph_mesh);
DECLARE_string(out);

namespace deepcap {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= text.size() && !text.empty()) {
    const size_t end = text.find(',', start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return parts;
}

struct MvblOutputs {
  Motion motion;
  DeformationSequence deformation;
  MeshSequence meshes;
  FramePoints landmarks;
  nlohmann::json report = nlohmann::json::object();
};

void WriteOutputs(const std::string& out, const MvblOutputs& o) {
  std::filesystem::create_directories(out);
  WriteSkeletoolMotion(out + "/motion.motion", o.motion);
  if (o.deformation.num_nodes > 0) WriteDeformation(out + "/deformation.json", o.deformation);
  WriteSkeletoolMeshes(out + "/meshes.meshes", o.meshes);
  WriteFramePoints(out + "/landmarks3d.json", o.landmarks);
  WriteJsonFile(out + "/report.json", o.report);
}

nlohmann::json CostsToJson(const std::map<std::string, double>& costs) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [term, cost] : costs) json[term] = cost;
  return json;
}

// Progress of a run, one JSON line per fitted frame after a header naming what was asked, so a
// killed run resumes where it stopped (a torn last line is dropped).
constexpr const char* kProgressFormat = "deepcap mvbl progress v1";

nlohmann::json ProgressHeader(const std::vector<int>& frames) {
  return {{"format", kProgressFormat},
          {"dataset", std::filesystem::absolute(FLAGS_dataset).lexically_normal().string()},
          {"frames", frames},
          {"cameras", FLAGS_cameras},
          {"graph", FLAGS_graph},
          {"stages", FLAGS_stages},
          {"pose_iterations", FLAGS_pose_iterations},
          {"deformation_iterations", FLAGS_deformation_iterations},
          {"refine_iterations", FLAGS_refine_iterations},
          {"refine_keypoint_weight", FLAGS_refine_keypoint_weight},
          {"weights",
           {FLAGS_keypoint_weight, FLAGS_silhouette_weight, FLAGS_arap_weight,
            FLAGS_keypoint_graph_weight, FLAGS_data_to_model}}};
}

nlohmann::json ResultToJson(int frame, const MvblFrameResult& r, const nlohmann::json& report) {
  return {{"frame", frame},
          {"dofs", std::vector<double>(r.dofs.data(), r.dofs.data() + r.dofs.size())},
          {"t", {r.translation.x(), r.translation.y(), r.translation.z()}},
          {"A", r.node_euler},
          {"T", r.node_translation},
          {"report", report}};
}

// The frames already fitted: (result, report entry) in order, read from `path` when it was
// written for the same request; the file is rewritten without a torn last line.
std::vector<std::pair<MvblFrameResult, nlohmann::json>> ReadProgress(const std::string& path,
                                                                     const nlohmann::json& header) {
  std::vector<std::pair<MvblFrameResult, nlohmann::json>> done;
  std::ifstream in(path);
  if (!in) return done;
  std::string line;
  std::vector<std::string> kept;
  if (!std::getline(in, line)) return done;
  const nlohmann::json found = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (found != header)
    throw Error(path +
                ":1: expected the progress of this request (same dataset, frames, "
                "cameras, graph, stages and settings); remove it or pass --resume=false");
  kept.push_back(line);
  const std::vector<int> frames = header["frames"];
  while (std::getline(in, line) && done.size() < frames.size()) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("frame") || j["frame"] != frames[done.size()]) break;
    MvblFrameResult r;
    const std::vector<double> dofs = j["dofs"];
    r.dofs = Eigen::Map<const Eigen::VectorXd>(dofs.data(), dofs.size());
    const std::vector<double> t = j["t"];
    r.translation = Eigen::Vector3d(t[0], t[1], t[2]);
    r.node_euler = j["A"].get<std::vector<double>>();
    r.node_translation = j["T"].get<std::vector<double>>();
    done.emplace_back(std::move(r), j["report"]);
    kept.push_back(line);
  }
  WriteFileAtomically(path, [&](std::ostream& os) {
    for (const std::string& k : kept) os << k << "\n";
  });
  return done;
}

}  // namespace

int RunMvbl() {
  UseOneOpenMpThreadUnlessSet();
  if (FLAGS_dataset.empty()) throw Error("--dataset: expected a sequence folder");
  if (FLAGS_out.empty()) throw Error("--out: expected an output folder");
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
  if (FLAGS_refine_iterations < 0) throw Error("--refine_iterations: expected 0 or more");
  options.refinement_iterations = FLAGS_refine_iterations;
  options.refinement_keypoint_weight = FLAGS_refine_keypoint_weight;
  options.weights.data_to_model = FLAGS_data_to_model;
  options.weights.keypoint = FLAGS_keypoint_weight;
  options.weights.silhouette = FLAGS_silhouette_weight;
  options.weights.arap = FLAGS_arap_weight;
  options.weights.keypoint_graph = FLAGS_keypoint_graph_weight;
  if (!options.pose_stage && !options.deformation_stage)
    throw Error("--stages: expected pose, deform or pose,deform, found '" + FLAGS_stages + "'");
  EmbeddedGraph graph;
  if (!FLAGS_graph.empty()) {
    graph = ReadEmbeddedGraphFor(FLAGS_graph, character);
  } else if (options.deformation_stage) {
    graph = BuildEmbeddedGraphFromTemplate(character.mesh, 500, character.vertex_rigidity, 0,
                                           LandmarkRestPositions(character));
  }
  const EmbeddedGraph* graph_ptr = graph.NumNodes() > 0 ? &graph : nullptr;

  // Frames: the selection over the sequence's frames, then this shard's chunk.
  const std::vector<int>& all = sequence.info().frames;
  std::vector<int> frames;
  for (int index : ParseFrameSelection(FLAGS_frames, static_cast<int>(all.size())))
    frames.push_back(all[index]);
  if (!FLAGS_shard.empty()) {
    int i = -1, n = 0;
    if (std::sscanf(FLAGS_shard.c_str(), "%d/%d", &i, &n) != 2 || n <= 0 || i < 0 || i >= n)
      throw Error("--shard: expected i/n with 0 <= i < n, found '" + FLAGS_shard + "'");
    const size_t begin = frames.size() * i / n, end = frames.size() * (i + 1) / n;
    frames = std::vector<int>(frames.begin() + begin, frames.begin() + end);
  }

  MvblSolver solver(character, graph_ptr, sequence.rig(), options);
  MvblOutputs outputs;
  outputs.motion.fps = sequence.info().fps;
  outputs.deformation.num_nodes = graph.NumNodes();
  outputs.report["frames"] = nlohmann::json::object();
  std::unique_ptr<MvblFrameResult> previous;
  // Adds a fitted frame to the outputs: the DOFs, landmarks, surface, deformation, report.
  auto record = [&](int frame, const MvblFrameResult& result, const nlohmann::json& entry) {
    outputs.motion.frame_ids.push_back(frame);
    outputs.motion.frames.push_back(result.dofs);
    const std::vector<Eigen::Vector3d> landmarks = solver.Landmarks(result);
    NamedPoints& named = outputs.landmarks[frame];
    for (int m = 0; m < character.landmarks.Size(); ++m)
      named.emplace_back(character.landmarks.landmarks[m].name, landmarks[m]);
    if (graph_ptr) {
      NodeDeformation d;
      d.euler =
          Eigen::Map<const Eigen::VectorXd>(result.node_euler.data(), result.node_euler.size());
      d.translation = Eigen::Map<const Eigen::VectorXd>(result.node_translation.data(),
                                                        result.node_translation.size());
      outputs.deformation.frames[frame] = d;
    }
    outputs.meshes.frame_ids.push_back(frame);
    outputs.meshes.frames.push_back(solver.Surface(result));
    outputs.report["frames"][std::to_string(frame)] = entry;
    previous = std::make_unique<MvblFrameResult>(result);
  };

  std::filesystem::create_directories(FLAGS_out);
  const std::string progress_path = FLAGS_out + "/mvbl_progress.jsonl";
  const nlohmann::json header = ProgressHeader(frames);
  size_t resumed = 0;
  if (FLAGS_resume) {
    for (const auto& [result, entry] : ReadProgress(progress_path, header))
      record(frames[resumed++], result, entry);
    if (resumed > 0) std::fprintf(stderr, "mvbl: resuming after %zu fitted frames\n", resumed);
  }
  std::ofstream progress;
  if (resumed == 0) {
    progress.open(progress_path, std::ios::trunc);
    progress << header.dump() << "\n";
  } else {
    progress.open(progress_path, std::ios::app);
  }
  if (!progress) throw Error(progress_path + ": cannot write the progress file");

  const auto start = std::chrono::steady_clock::now();
  for (size_t k = resumed; k < frames.size(); ++k) {
    if (FLAGS_stop_after_frames >= 0 &&
        k - resumed == static_cast<size_t>(FLAGS_stop_after_frames)) {
      std::printf("mvbl: stopped after %d frames; rerun to resume\n", FLAGS_stop_after_frames);
      return 0;
    }
    const int frame = frames[k];
    FrameObservations observations;
    for (int c = 0; c < sequence.rig().Size(); ++c) {
      observations.keypoints.push_back(sequence.ReadLandmarkDetections(
          c, frame, character.landmarks, -1, MissingKeypoints::kNoDetection));
      if (options.deformation_stage) {
        const cv::Mat mask = sequence.ReadMask(c, frame);
        observations.distance_fields.emplace_back(mask);
        if (FLAGS_data_to_model) observations.contours.push_back(MaskContourPixels(mask));
      }
    }
    const MvblFrameResult result = solver.SolveFrame(observations, previous.get());
    const nlohmann::json entry = {
        {"cost_before", CostsToJson(result.cost_before)},
        {"cost_after", CostsToJson(result.cost_after)},
        {"translation_mm",
         {result.translation.x(), result.translation.y(), result.translation.z()}},
        {"pose_iterations", result.pose_iterations},
        {"deformation_iterations", result.deformation_iterations},
        {"pose_seconds", result.pose_seconds},
        {"deformation_seconds", result.deformation_seconds},
        {"refinement_iterations", result.refinement_iterations},
        {"refinement_seconds", result.refinement_seconds}};
    progress << ResultToJson(frame, result, entry).dump() << "\n" << std::flush;
    record(frame, result, entry);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const size_t fitted = k + 1 - resumed;
    std::fprintf(stderr, "mvbl: %zu/%zu frames, %.2f s/frame, ETA %.0f s\n", k + 1, frames.size(),
                 seconds / fitted, seconds / fitted * (frames.size() - k - 1));
  }
  outputs.report["note"] =
      "motion.motion holds the DOFs; the global translation t is in translation_mm";
  WriteOutputs(FLAGS_out, outputs);
  progress.close();
  std::filesystem::remove(progress_path);  // the outputs are complete
  std::printf("mvbl: %zu frames written to %s\n", frames.size(), FLAGS_out.c_str());
  return 0;
}

int RunMerge() {
  if (FLAGS_inputs.empty() || FLAGS_out.empty())
    throw Error("merge: expected --inputs=DIR,DIR,... and --out=DIR");
  MvblOutputs merged;
  merged.report["frames"] = nlohmann::json::object();
  for (const std::string& dir : SplitList(FLAGS_inputs)) {
    const Motion motion = ReadSkeletoolMotion(dir + "/motion.motion");
    merged.motion.fps = motion.fps;
    for (int f = 0; f < motion.NumFrames(); ++f) {
      merged.motion.frame_ids.push_back(motion.frame_ids[f]);
      merged.motion.frames.push_back(motion.frames[f]);
    }
    if (std::filesystem::exists(dir + "/deformation.json")) {
      const DeformationSequence d = ReadDeformation(dir + "/deformation.json");
      merged.deformation.num_nodes = d.num_nodes;
      for (const auto& [frame, nodes] : d.frames) merged.deformation.frames[frame] = nodes;
    }
    const MeshSequence meshes = ReadSkeletoolMeshes(dir + "/meshes.meshes");
    for (size_t i = 0; i < meshes.frame_ids.size(); ++i) {
      merged.meshes.frame_ids.push_back(meshes.frame_ids[i]);
      merged.meshes.frames.push_back(meshes.frames[i]);
    }
    for (const auto& [frame, named] : ReadFramePoints(dir + "/landmarks3d.json"))
      merged.landmarks[frame] = named;
    const nlohmann::json report = ReadJsonFile(dir + "/report.json");
    for (const auto& [frame, entry] : report["frames"].items())
      merged.report["frames"][frame] = entry;
  }
  WriteOutputs(FLAGS_out, merged);
  std::printf("merge: %d frames written to %s\n", merged.motion.NumFrames(), FLAGS_out.c_str());
  return 0;
}

}  // namespace deepcap
