// The outputs of `deepcap mvbl` in folder OUT, and the merge of several runs' outputs
// (`deepcap merge`, for shards):
//   motion.motion     Skeletool motion, the fitted DOFs per frame (t is in report.json)
//   deformation.json  A (rad) and T (mm) per frame (io/deformation_io.h); only with a graph
//   meshes.meshes     Skeletool meshes, the fitted world surface (mm) per frame
//   landmarks3d.json  the fitted world landmarks (mm) per frame (io/points_json.h)
//   report.json       {"frames": {"<frame>": MvblFrameReport but its "*_seconds"}, "note": ...}
//   timings.json      {"frames": {"<frame>": {"pose_seconds", "deformation_seconds",
//                     "refinement_seconds"}}}: the wall-clock times, apart so that every other
//                     file is the same bytes in every run (a killed and resumed one too)
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/deformation_io.h"
#include "io/points_json.h"
#include "io/skeletool_meshes.h"
#include "model/landmarks.h"
#include "model/motion.h"
#include "solve/mvbl.h"

namespace deepcap {

struct MvblOutputs {
  Motion motion;
  DeformationSequence deformation;  // num_nodes 0: no graph, no deformation.json
  MeshSequence meshes;
  FramePoints landmarks;
  nlohmann::json report = {{"frames", nlohmann::json::object()}};
  nlohmann::json timings = {{"frames", nlohmann::json::object()}};

  // Appends a fitted frame: its DOFs, A and T (when num_nodes > 0), world landmarks (named by
  // `names`, in their order) and surface, and its report entry (its "*_seconds" to `timings`).
  void AddFrame(int frame, const MvblFrameResult& result, const nlohmann::json& frame_report,
                const LandmarkSet& names, const std::vector<Eigen::Vector3d>& landmarks,
                std::vector<Eigen::Vector3d> surface);
};

// A fitted frame's report.json entry: {"status" ("fitted", "held" or "initial"), "warnings" (what
// was degenerate: MvblFrameResult::warnings), "cost_before", "cost_after" (by term name),
// "translation_mm", "pose_iterations", "deformation_iterations", "pose_seconds",
// "deformation_seconds", "refinement_iterations", "refinement_seconds"}.
nlohmann::json MvblFrameReport(const MvblFrameResult& result);

// Creates `out` and writes the files (each atomically).
void WriteMvblOutputs(const std::string& out, const MvblOutputs& outputs);

// The outputs of `dirs` joined in the order given (frames of a later folder replace the same
// frames of an earlier one in deformation, landmarks, report and timings). The report holds
// "frames" only; timings.json is optional. Throws Error naming the file for a missing or malformed
// one.
MvblOutputs MergeMvblOutputs(const std::vector<std::string>& dirs);

}  // namespace deepcap
