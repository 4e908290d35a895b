#include "solve/mvbl_output.h"

#include <filesystem>

#include "core/error.h"
#include "io/json_util.h"
#include "io/skeletool_motion.h"

namespace deepcap {
namespace {

nlohmann::json CostsToJson(const std::map<std::string, double>& costs) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [term, cost] : costs) json[term] = cost;
  return json;
}

}  // namespace

void MvblOutputs::AddFrame(int frame, const MvblFrameResult& result,
                           const nlohmann::json& frame_report, const LandmarkSet& names,
                           const std::vector<Eigen::Vector3d>& landmarks_in_world,
                           std::vector<Eigen::Vector3d> surface) {
  motion.frame_ids.push_back(frame);
  motion.frames.push_back(result.dofs);
  NamedPoints& named = landmarks[frame];
  for (int m = 0; m < names.Size(); ++m)
    named.emplace_back(names.landmarks[m].name, landmarks_in_world[m]);
  if (deformation.num_nodes > 0) {
    NodeDeformation d;
    d.euler = Eigen::Map<const Eigen::VectorXd>(result.node_euler.data(), result.node_euler.size());
    d.translation = Eigen::Map<const Eigen::VectorXd>(result.node_translation.data(),
                                                      result.node_translation.size());
    deformation.frames[frame] = d;
  }
  meshes.frame_ids.push_back(frame);
  meshes.frames.push_back(std::move(surface));
  nlohmann::json entry = nlohmann::json::object(), seconds = nlohmann::json::object();
  for (const auto& [key, value] : frame_report.items()) {
    const bool timing = key.size() > 8 && key.compare(key.size() - 8, 8, "_seconds") == 0;
    (timing ? seconds : entry)[key] = value;
  }
  report["frames"][std::to_string(frame)] = entry;
  if (!seconds.empty()) timings["frames"][std::to_string(frame)] = seconds;
}

nlohmann::json MvblFrameReport(const MvblFrameResult& r) {
  return {{"status", r.status},
          {"warnings", r.warnings},
          {"cost_before", CostsToJson(r.cost_before)},
          {"cost_after", CostsToJson(r.cost_after)},
          {"translation_mm", {r.translation.x(), r.translation.y(), r.translation.z()}},
          {"pose_iterations", r.pose_iterations},
          {"hand_iterations", r.hand_iterations},
          {"deformation_iterations", r.deformation_iterations},
          {"pose_seconds", r.pose_seconds},
          {"hand_seconds", r.hand_seconds},
          {"deformation_seconds", r.deformation_seconds},
          {"refinement_iterations", r.refinement_iterations},
          {"refinement_seconds", r.refinement_seconds}};
}

void WriteMvblOutputs(const std::string& out, const MvblOutputs& o) {
  std::filesystem::create_directories(out);
  WriteSkeletoolMotion(out + "/motion.motion", o.motion);
  if (o.deformation.num_nodes > 0) WriteDeformation(out + "/deformation.json", o.deformation);
  WriteSkeletoolMeshes(out + "/meshes.meshes", o.meshes);
  WriteFramePoints(out + "/landmarks3d.json", o.landmarks);
  WriteJsonFile(out + "/report.json", o.report);
  if (!o.timings["frames"].empty()) WriteJsonFile(out + "/timings.json", o.timings);
}

MvblOutputs MergeMvblOutputs(const std::vector<std::string>& dirs) {
  MvblOutputs merged;
  for (const std::string& dir : dirs) {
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
    if (!report.is_object() || !report.contains("frames") || !report["frames"].is_object())
      throw Error(dir + "/report.json: expected \"frames\", an object by frame number");
    for (const auto& [frame, entry] : report["frames"].items())
      merged.report["frames"][frame] = entry;
    if (std::filesystem::exists(dir + "/timings.json")) {
      const nlohmann::json timings = ReadJsonFile(dir + "/timings.json");
      if (timings.is_object() && timings.contains("frames") && timings["frames"].is_object())
        for (const auto& [frame, entry] : timings["frames"].items())
          merged.timings["frames"][frame] = entry;
    }
  }
  return merged;
}

}  // namespace deepcap
