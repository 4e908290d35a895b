// deepcap eval --dataset=SEQ --prediction=DIR [--input_camera=NAME] [--joints=14|17]
//              [--pose_every=10] [--surface_every=100] [--csv=FILE] [--plot=FILE.png]
//              [--out=REPORT.json]
// deepcap eval --dataset=SEQ --compare=DIR1,DIR2 [--labels=A,B] [--plot=FILE.png]
// Scores predictions against a sequence's ground truth (lib/eval/evaluation.h, DESIGN.md §5)
// and prints a paper-style table.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/string_list.h"
#include "eval/evaluation.h"
#include "io/sequence.h"

DEFINE_string(dataset, "", "sequence folder with ground truth (gt/)");
DEFINE_string(prediction, "", "prediction folder: landmarks3d.json [+ meshes.meshes or meshes]");
DEFINE_string(compare, "", "comma-separated prediction folders, one table row each");
DEFINE_string(labels, "", "comma-separated method names for --compare (default: folder names)");
DEFINE_string(input_camera, "", "the input view for SVIoU/RVIoU (default: the first camera)");
DEFINE_int32(joints, 14, "joint set: 14 (VNect/MPI-INF-3DHP) or 17 (+ pelvis, spine, head)");
DEFINE_int32(pose_every, 10, "pose metrics on every n-th frame of the sequence");
DEFINE_int32(surface_every, 100, "surface metrics on every n-th frame (0: none)");
DEFINE_string(csv, "", "write per-frame metrics (CSV)");
DEFINE_string(plot, "", "draw the 3DPCK-versus-threshold curve (PNG)");
DECLARE_string(out);

namespace deepcap {
int RunEval() {
  if (FLAGS_dataset.empty()) throw Error("--dataset: expected a sequence folder");
  if (FLAGS_prediction.empty() == FLAGS_compare.empty()) {
    throw Error("--prediction or --compare: expected exactly one of them");
  }
  const std::vector<std::string> dirs =
      FLAGS_compare.empty() ? std::vector<std::string>{FLAGS_prediction} : SplitList(FLAGS_compare);
  std::vector<std::string> labels = SplitList(FLAGS_labels);
  if (!labels.empty() && labels.size() != dirs.size()) {
    throw Error("--labels: expected " + std::to_string(dirs.size()) + " names, found " +
                std::to_string(labels.size()));
  }
  if (labels.empty()) {
    for (const std::string& dir : dirs) {
      const std::filesystem::path p = std::filesystem::path(dir).lexically_normal();
      labels.push_back(p.filename().empty() ? p.parent_path().filename().string()
                                            : p.filename().string());
    }
  }
  EvaluationOptions options;
  options.dataset = FLAGS_dataset;
  options.input_camera = FLAGS_input_camera;
  options.joints = JointSetFromCount(FLAGS_joints);
  options.pose_every = FLAGS_pose_every;
  options.surface_every = FLAGS_surface_every;
  std::vector<EvaluationReport> reports;
  for (const std::string& dir : dirs) {
    options.prediction = dir;
    reports.push_back(RunEvaluation(options));
    const int num_frames = static_cast<int>(Sequence::Open(FLAGS_dataset).info().frames.size());
    std::fprintf(stderr, "%s%s\n", dirs.size() > 1 ? (dir + ": ").c_str() : "",
                 DescribeFrameCoverage(reports.back(), options, num_frames).c_str());
  }
  std::printf("%s", FormatReportTable(reports, labels).c_str());
  if (!FLAGS_csv.empty()) {
    if (reports.size() != 1) throw Error("--csv: expected a single --prediction");
    const Sequence sequence = Sequence::Open(FLAGS_dataset);
    std::vector<std::string> cameras;
    for (const Camera& c : sequence.rig().cameras) cameras.push_back(c.name);
    WritePerFrameCsv(FLAGS_csv, reports[0], cameras);
  }
  if (!FLAGS_plot.empty()) WritePckPlot(FLAGS_plot, reports, labels);
  if (!FLAGS_out.empty()) {
    nlohmann::json json;
    if (reports.size() == 1) {
      json = ReportToJson(reports[0]);
    } else {
      for (size_t i = 0; i < reports.size(); ++i) json[labels[i]] = ReportToJson(reports[i]);
    }
    WriteStringAtomically(FLAGS_out, json.dump(1) + "\n");
  }
  return 0;
}

}  // namespace deepcap
