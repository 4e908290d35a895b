#include "io/prediction_io.h"

#include <filesystem>

#include "core/error.h"
#include "io/json_util.h"
#include "io/sequence.h"
#include "io/skeletool_motion.h"

namespace fs = std::filesystem;

namespace deepcap {
namespace {

// json[key] as 3 numbers; Error naming `file` and `what` otherwise.
Eigen::Vector3d ReadVector(const nlohmann::json& json, const std::string& key,
                           const std::string& file, const std::string& what) {
  const auto it = json.find(key);
  if (it == json.end() || !it->is_array() || it->size() != 3 || !(*it)[0].is_number() ||
      !(*it)[1].is_number() || !(*it)[2].is_number())
    throw Error(file + ": expected " + what + " \"" + key + "\" as [x, y, z] (mm)");
  return Eigen::Vector3d((*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>());
}

double SequenceFps(const fs::path& sequence_dir) {
  const std::string info = sequence_layout::InfoPath(sequence_dir.string());
  if (!fs::is_regular_file(info)) return 0.0;
  return ReadSequenceInfo(info).fps;
}

}  // namespace

PredictionMotion ReadPredictionMotion(const std::string& dir, int num_dofs) {
  if (!fs::is_directory(dir)) throw Error(dir + ": expected a prediction folder (not found)");
  PredictionMotion prediction;
  prediction.motion = ReadSkeletoolMotion((fs::path(dir) / "motion.motion").string(), num_dofs);
  const Motion& motion = prediction.motion;
  const std::string report_path = (fs::path(dir) / "report.json").string();
  const fs::path above = fs::absolute(fs::path(dir)).lexically_normal().parent_path();
  if (!fs::exists(report_path)) {
    if (!fs::is_regular_file(sequence_layout::InfoPath(above.string())))
      throw Error(report_path +
                  ": not found; expected a prediction folder of mvbl or infer (with report.json) "
                  "or a sequence's gt/ folder (sequence.json in the folder above)");
    prediction.kind = "ground truth";
    prediction.world_from_model.assign(motion.NumFrames(), RigidTransformd::Identity());
    prediction.fps = SequenceFps(above);
    return prediction;
  }
  const nlohmann::json report = ReadJsonFile(report_path);
  if (!report.is_object() || !report.contains("frames") || !report["frames"].is_object())
    throw Error(report_path + ": expected \"frames\", an object by frame number");
  const nlohmann::json& frames = report["frames"];
  const bool infer = report.value("format", "") == "deepcap infer v1";
  prediction.kind = infer ? "infer" : "mvbl";
  RigidTransformd world_from_model;
  if (infer) {
    const auto it = report.find("world_from_model_rotation");
    bool valid = it != report.end() && it->is_array() && it->size() == 3;
    for (int r = 0; valid && r < 3; ++r) {
      valid = (*it)[r].is_array() && (*it)[r].size() == 3;
      for (int c = 0; valid && c < 3; ++c) {
        valid = (*it)[r][c].is_number();
        if (valid) world_from_model.rotation(r, c) = (*it)[r][c].get<double>();
      }
    }
    const Eigen::Matrix3d& w = world_from_model.rotation;
    if (!valid || (w.transpose() * w - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        w.determinant() < 0)
      throw Error(report_path + ": expected \"world_from_model_rotation\", a 3x3 rotation (rows)");
    if (report.contains("dataset") && report["dataset"].is_string()) {
      const fs::path dataset = report["dataset"].get<std::string>();
      prediction.fps = SequenceFps(dataset);
    }
  }
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const std::string key = std::to_string(motion.frame_ids[f]);
    if (!frames.contains(key) || !frames[key].is_object())
      throw Error(report_path + ": expected an entry for frame " + key +
                  " of motion.motion (its translation)");
    RigidTransformd t = world_from_model;
    t.translation = ReadVector(frames[key], infer ? "translation" : "translation_mm", report_path,
                               "frame " + key + "'s translation");
    prediction.world_from_model.push_back(t);
  }
  return prediction;
}

MeshSequence ReadPredictionMeshes(const std::string& dir, const Motion& motion, int num_vertices) {
  const std::string path = (fs::path(dir) / "meshes.meshes").string();
  MeshSequence meshes = ReadSkeletoolMeshes(path, num_vertices);
  if (meshes.frame_ids != motion.frame_ids)
    throw Error(path + ": expected the frames of motion.motion (" +
                std::to_string(motion.NumFrames()) + " frames) in its order, found " +
                std::to_string(meshes.frame_ids.size()) + " frames");
  return meshes;
}

}  // namespace deepcap
