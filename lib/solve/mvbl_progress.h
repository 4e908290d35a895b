// The progress of a `deepcap mvbl` run, OUT/mvbl_progress.jsonl, so that a killed run resumes
// where it stopped. JSON lines ("deepcap mvbl progress v1"):
//   line 1: the header, naming the request:
//     {"format": "deepcap mvbl progress v1", "dataset": absolute path, "frames": [numbers],
//      "cameras": text, "graph": text, "stages": text, "pose_iterations": n,
//      "deformation_iterations": n, "refine_iterations": n, "refine_keypoint_weight": w,
//      "hand_iterations": n, "hand_prior_weight": w, "hand_limit_weight": w,
//      "pose_solver": text,
//      "deformation_solver": text,
//      "weights": [keypoint, silhouette, arap, keypoint_graph, data_to_model],
//      "init": absolute path of --init's prediction folder (only when given)}
//   then one line per fitted frame, in the header's frame order:
//     {"frame": number, "dofs": [..], "t": [x, y, z] (mm), "A": [3K] (rad), "T": [3K] (mm),
//      "radius": the deformation solver's final trust-region radius (the next frame's start),
//      "report": the frame's report.json entry}
// Doubles are written with round-trip precision, so a resumed run produces the same outputs.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "solve/mvbl.h"

namespace deepcap {

constexpr const char* kMvblProgressFormat = "deepcap mvbl progress v1";

// OUT/mvbl_progress.jsonl.
std::string MvblProgressPath(const std::string& out);

// What a run was asked: a run resumes only the progress of an identical request.
struct MvblRequest {
  std::string dataset;                 // as given (the header holds its absolute, normal form)
  std::vector<int> frames;             // frame numbers of this run (after --frames and --shard)
  std::string cameras, graph, stages;  // the flags' text
  int pose_iterations = 0, deformation_iterations = 0, refine_iterations = 0;
  int hand_iterations = 0;
  double refine_keypoint_weight = 0, hand_prior_weight = 0, hand_limit_weight = 0;
  double keypoint_weight = 0, silhouette_weight = 0, arap_weight = 0, keypoint_graph_weight = 0;
  bool data_to_model = false;
  std::string init;                             // --init's folder; in the header only when set
  std::string pose_solver, deformation_solver;  // the flags' text
};

nlohmann::json MvblProgressHeader(const MvblRequest& request);

// A fitted frame as the progress keeps it: the result's dofs, translation, node_euler and
// node_translation (its other fields live in `report`), and the frame's report entry.
struct MvblProgressFrame {
  int frame = 0;
  MvblFrameResult result;
  nlohmann::json report;
};

// The frames already fitted for the request of `header` (its header's "frames" in order), from
// `path`: none when the file is absent, empty or holds a cut header. Reading stops at the first
// line that is torn, not JSON or not the next frame, and the file is rewritten without it and what
// follows. Throws Error "<path>:1: expected the progress of this request ..." when the header
// differs.
std::vector<MvblProgressFrame> ReadMvblProgress(const std::string& path,
                                                const nlohmann::json& header);

// Appends fitted frames to a progress file, one line each, written by a single write(2) in
// append mode: a kill leaves whole lines (only a full disk or a power cut can tear the last one,
// which ReadMvblProgress then drops).
class MvblProgressWriter {
 public:
  // Starts `path` afresh with `header` (written atomically, so the header is never torn), or with
  // `append` continues it after ReadMvblProgress. Throws Error naming the file when it cannot be
  // written.
  MvblProgressWriter(const std::string& path, const nlohmann::json& header, bool append);
  ~MvblProgressWriter();
  MvblProgressWriter(const MvblProgressWriter&) = delete;
  MvblProgressWriter& operator=(const MvblProgressWriter&) = delete;
  // Throws Error "PATH: cannot write the progress file (REASON)".
  void Write(const MvblProgressFrame& frame);
  // Closes and removes the file, once the outputs are complete.
  void Remove();

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace deepcap
