#include "eval/evaluation.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

std::string FramePath(const std::string& dir, int frame, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.%s", frame, extension);
  return (fs::path(dir) / name).string();
}

bool HasMeshFiles(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".ply" || ext == ".obj")) return true;
  }
  return false;
}

const NamedPoints& FrameOf(const FramePoints& points, int frame, const std::string& source) {
  const auto it = points.find(frame);
  if (it == points.end()) {
    throw Error(source + ": expected frame " + std::to_string(frame) +
                " (needed by the evaluation protocol)");
  }
  return it->second;
}

// Predicted surfaces: a Skeletool meshes file or one mesh file per frame.
class PredictedSurfaces {
 public:
  static std::string MeshesPath(const std::string& dir) {
    return (fs::path(dir) / "meshes.meshes").string();
  }
  // `character` (the sequence's) is needed when `dir` holds meshes.meshes.
  PredictedSurfaces(const std::string& dir, const Character* character) : dir_(dir) {
    meshes_path_ = MeshesPath(dir);
    if (fs::exists(meshes_path_)) {
      if (character == nullptr) throw Error(meshes_path_ + ": expected the sequence's character");
      faces_ = character->mesh.faces;
      meshes_ = ReadSkeletoolMeshes(meshes_path_, character->mesh.NumVertices());
      available_ = true;
    } else {
      available_ = HasMeshFiles(dir);
    }
  }
  bool available() const { return available_; }
  bool Has(int frame) const {
    if (fs::exists(meshes_path_))
      return std::find(meshes_.frame_ids.begin(), meshes_.frame_ids.end(), frame) !=
             meshes_.frame_ids.end();
    return fs::exists(FramePath(dir_, frame, "ply")) || fs::exists(FramePath(dir_, frame, "obj"));
  }

  // Faces and vertices of `frame`; throws Error naming the file and frame when absent.
  void Get(int frame, std::vector<Eigen::Vector3i>* faces, std::vector<Eigen::Vector3d>* vertices) {
    if (!meshes_.frame_ids.empty() || fs::exists(meshes_path_)) {
      for (size_t i = 0; i < meshes_.frame_ids.size(); ++i) {
        if (meshes_.frame_ids[i] != frame) continue;
        *faces = faces_;
        *vertices = meshes_.frames[i];
        Check(*vertices, frame, meshes_path_);
        return;
      }
      throw Error(meshes_path_ + ": expected frame " + std::to_string(frame) +
                  " (needed by the evaluation protocol)");
    }
    for (const char* ext : {"ply", "obj"}) {
      const std::string path = FramePath(dir_, frame, ext);
      if (!fs::exists(path)) continue;
      Mesh mesh = ReadMesh(path);
      *faces = std::move(mesh.faces);
      *vertices = std::move(mesh.vertices);
      Check(*vertices, frame, path);
      return;
    }
    throw Error(FramePath(dir_, frame, "ply") + ": expected the mesh of frame " +
                std::to_string(frame) + " (.ply or .obj; needed by the evaluation protocol)");
  }

 private:
  static void Check(const std::vector<Eigen::Vector3d>& vertices, int frame,
                    const std::string& path) {
    for (size_t v = 0; v < vertices.size(); ++v) {
      if (!vertices[v].allFinite()) {
        throw Error(path + ": frame " + std::to_string(frame) + ": vertex " + std::to_string(v) +
                    " is not finite");
      }
    }
  }

  std::string dir_, meshes_path_;
  bool available_ = false;
  std::vector<Eigen::Vector3i> faces_;
  MeshSequence meshes_;
};

// Every sequence frame with a predicted and a true mesh, in the sequence's frame order.
struct MeshPairs {
  std::vector<int> ids;
  std::vector<std::vector<Eigen::Vector3d>> predicted, truth;
};

MeshPairs PairMeshes(const Sequence& sequence, PredictedSurfaces* surfaces) {
  const MeshSequence truth = sequence.ReadGroundTruthMeshes();
  std::map<int, size_t> truth_index;
  for (size_t i = 0; i < truth.frame_ids.size(); ++i) truth_index[truth.frame_ids[i]] = i;
  MeshPairs pairs;
  std::vector<Eigen::Vector3i> faces;
  for (int frame : sequence.info().frames) {
    const auto t = truth_index.find(frame);
    if (t == truth_index.end() || !surfaces->Has(frame)) continue;
    pairs.ids.push_back(frame);
    pairs.predicted.emplace_back();
    surfaces->Get(frame, &faces, &pairs.predicted.back());
    pairs.truth.push_back(truth.frames[t->second]);
  }
  return pairs;
}

// The acceleration error over every sequence frame with a predicted mesh.
AccelerationSummary EvaluateJitter(const Sequence& sequence, const MeshPairs& pairs) {
  const std::vector<int>& all = sequence.info().frames;
  int step = INT_MAX;
  for (size_t i = 1; i < all.size(); ++i) step = std::min(step, all[i] - all[i - 1]);
  return EvaluateAcceleration(pairs.ids, pairs.predicted, pairs.truth, step == INT_MAX ? 1 : step);
}

// The per-vertex error over the same frames; absent without frames or when a predicted mesh is
// not in the truth's vertex count (so not in the character's vertex order). The hand figures
// need the character to match the truth too.
std::optional<VertexErrorSummary> EvaluateVertexError(const MeshPairs& pairs,
                                                      const Character* character) {
  if (pairs.ids.empty()) return std::nullopt;
  for (size_t i = 0; i < pairs.ids.size(); ++i) {
    if (pairs.predicted[i].size() != pairs.truth[i].size()) return std::nullopt;
  }
  std::vector<int> hands;
  if (character != nullptr &&
      static_cast<size_t>(character->mesh.NumVertices()) == pairs.truth[0].size())
    hands = HandVertices(*character);
  return SummariseVertexErrors(pairs.predicted, pairs.truth, hands);
}

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string Cell(double v, int width) {
  char buffer[32];
  if (std::isfinite(v)) {
    std::snprintf(buffer, sizeof(buffer), "%*.2f", width, v);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%*s", width, "-");
  }
  return buffer;
}

}  // namespace

EvaluationReport RunEvaluation(const EvaluationOptions& options) {
  if (options.pose_every <= 0) throw Error("pose_every: expected a positive frame step");
  if (options.surface_every < 0) throw Error("surface_every: expected 0 (off) or a frame step");
  const Sequence sequence = Sequence::Open(options.dataset);
  const SequenceInfo& info = sequence.info();
  if (info.frames.empty()) throw Error(options.dataset + ": expected at least one frame");
  EvaluationReport report;
  report.joints = options.joints;
  int input_camera = 0;
  if (!options.input_camera.empty()) {
    input_camera = sequence.rig().Find(options.input_camera);
    if (input_camera < 0) {
      throw Error("input_camera: expected a camera of " + options.dataset + ", found '" +
                  options.input_camera + "'");
    }
  }
  report.input_camera = sequence.rig().cameras[input_camera].name;

  const std::string gt_source = sequence.GroundTruthLandmarksPath();
  const FramePoints gt = sequence.ReadGroundTruthLandmarks();
  const std::string pred_source = (fs::path(options.prediction) / "landmarks3d.json").string();
  if (!fs::exists(pred_source)) throw Error(pred_source + ": expected the predicted landmarks");
  const FramePoints predicted = ReadFramePoints(pred_source);

  for (size_t i = 0; i < info.frames.size(); i += options.pose_every) {
    const int frame = info.frames[i];
    const EvalJoints p =
        GatherEvalJoints(FrameOf(predicted, frame, pred_source), frame, pred_source);
    const EvalJoints g = GatherEvalJoints(FrameOf(gt, frame, gt_source), frame, gt_source);
    report.pose.push_back(EvaluatePoseFrame(frame, p, g, options.joints));
  }
  report.pose_summary = SummarizePose(report.pose);

  if (options.surface_every > 0) {
    const std::string character_path = sequence.CharacterPath();
    // The character gives meshes.meshes its vertex count and faces, and the hand vertices.
    std::optional<Character> character;
    if (fs::exists(PredictedSurfaces::MeshesPath(options.prediction)))
      character = LoadCharacter(character_path);
    PredictedSurfaces surfaces(options.prediction, character ? &*character : nullptr);
    if (surfaces.available()) {
      SurfaceEvaluator evaluator;
      std::vector<Eigen::Vector3i> faces;
      std::vector<Eigen::Vector3d> vertices;
      std::vector<cv::Mat> masks(sequence.NumCameras());
      for (size_t i = 0; i < info.frames.size(); i += options.surface_every) {
        const int frame = info.frames[i];
        const EvalJoints p =
            GatherEvalJoints(FrameOf(predicted, frame, pred_source), frame, pred_source);
        const EvalJoints g = GatherEvalJoints(FrameOf(gt, frame, gt_source), frame, gt_source);
        surfaces.Get(frame, &faces, &vertices);
        for (int c = 0; c < sequence.NumCameras(); ++c) masks[c] = sequence.ReadMask(c, frame);
        const Eigen::Vector3d translation = g[kPelvisJoint] - p[kPelvisJoint];
        report.surface.push_back(evaluator.Evaluate(frame, sequence.rig(), input_camera, faces,
                                                    vertices, translation, masks));
      }
      report.surface_summary = SummarizeSurface(report.surface);
      if (fs::exists(sequence.GroundTruthMeshesPath())) {
        if (!character && !character_path.empty() && fs::exists(character_path))
          character = LoadCharacter(character_path);
        const MeshPairs pairs = PairMeshes(sequence, &surfaces);
        report.acceleration = EvaluateJitter(sequence, pairs);
        report.vertex_error = EvaluateVertexError(pairs, character ? &*character : nullptr);
      }
    }
  }
  return report;
}

std::string DescribeFrameCoverage(const EvaluationReport& report, const EvaluationOptions& options,
                                  int num_frames) {
  const int pose = static_cast<int>(report.pose.size());
  const int surface = static_cast<int>(report.surface.size());
  std::string line = "eval: scored " + std::to_string(pose) + " of " + std::to_string(num_frames) +
                     " frames for pose (every " + std::to_string(options.pose_every) + ")";
  if (options.surface_every == 0) {
    line += ", none for the surface (--surface_every=0)";
  } else if (!report.surface_summary) {
    line += ", none for the surface (the prediction has no meshes.meshes)";
  } else {
    line += " and " + std::to_string(surface) + " for the surface (every " +
            std::to_string(options.surface_every) + ")";
  }
  if (report.vertex_error) {
    line += "; the vertex error over " + std::to_string(report.vertex_error->frames) +
            " (every frame with predicted and true meshes)";
  }
  const bool few_pose = options.pose_every > 1 && pose < 10 && pose < num_frames;
  const bool few_surface =
      report.surface_summary && options.surface_every > 1 && surface < 5 && surface < num_frames;
  if (few_pose || few_surface) {
    line += "; to score every frame pass";
    if (few_pose) line += " --pose_every=1";
    if (few_surface) line += " --surface_every=1";
  }
  return line;
}

nlohmann::json ReportToJson(const EvaluationReport& report) {
  nlohmann::json j;
  j["GLE_mm"] = NumberOrNull(report.pose_summary.gle_mm);
  j["PCK3D"] = NumberOrNull(report.pose_summary.pck);
  j["AUC"] = NumberOrNull(report.pose_summary.auc);
  j["MPJPE_PA_mm"] = NumberOrNull(report.pose_summary.mpjpe_pa_mm);
  if (report.surface_summary) {
    j["AMVIoU"] = NumberOrNull(report.surface_summary->amv_iou);
    j["RVIoU"] = NumberOrNull(report.surface_summary->rv_iou);
    j["SVIoU"] = NumberOrNull(report.surface_summary->sv_iou);
  } else {
    j["AMVIoU"] = j["RVIoU"] = j["SVIoU"] = nullptr;
  }
  j["frames_pose"] = report.pose_summary.frames;
  j["frames_surface"] = report.surface_summary ? report.surface_summary->frames : 0;
  j["joint_set"] = NumJoints(report.joints);
  j["input_camera"] = report.input_camera;
  const double nan = std::nan("");
  const AccelerationSummary a = report.acceleration.value_or(AccelerationSummary{0, nan, nan, nan});
  j["accel_error_mm"] = NumberOrNull(a.error_mm);
  j["accel_mm"] = NumberOrNull(a.predicted_mm);
  j["accel_gt_mm"] = NumberOrNull(a.ground_truth_mm);
  j["frames_accel"] = a.frames;
  if (report.vertex_error) {
    const VertexErrorSummary& v = *report.vertex_error;
    j["vertex_mean_mm"] = NumberOrNull(v.mean_mm);
    j["vertex_median_mm"] = NumberOrNull(v.median_mm);
    j["vertex_p95_mm"] = NumberOrNull(v.p95_mm);
    j["vertex_max_mm"] = NumberOrNull(v.max_mm);
    j["hand_vertex_mean_mm"] = NumberOrNull(v.hand_mean_mm);
    j["hand_vertex_p95_mm"] = NumberOrNull(v.hand_p95_mm);
    j["frames_vertex"] = v.frames;
  } else {
    for (const char* key : {"vertex_mean_mm", "vertex_median_mm", "vertex_p95_mm", "vertex_max_mm",
                            "hand_vertex_mean_mm", "hand_vertex_p95_mm"})
      j[key] = nullptr;
    j["frames_vertex"] = 0;
  }
  return j;
}

std::string FormatReportTable(const std::vector<EvaluationReport>& reports,
                              const std::vector<std::string>& labels) {
  size_t label_width = 6;
  for (const std::string& l : labels) label_width = std::max(label_width, l.size());
  std::ostringstream out;
  char header[256];
  std::snprintf(header, sizeof(header), "%-*s %8s %8s %8s %12s %8s %8s %8s %10s %8s %8s\n",
                static_cast<int>(label_width), "Method", "GLE(mm)", "3DPCK", "AUC", "MPJPE-PA(mm)",
                "AMVIoU", "RVIoU", "SVIoU", "Accel(mm)", "V50(mm)", "V95(mm)");
  out << header;
  for (size_t i = 0; i < reports.size(); ++i) {
    const EvaluationReport& r = reports[i];
    const double nan = std::nan("");
    const SurfaceSummary s = r.surface_summary.value_or(SurfaceSummary{0, nan, nan, nan});
    char label[128];
    std::snprintf(label, sizeof(label), "%-*s", static_cast<int>(label_width),
                  i < labels.size() ? labels[i].c_str() : "");
    out << label << ' ' << Cell(r.pose_summary.gle_mm, 8) << ' ' << Cell(r.pose_summary.pck, 8)
        << ' ' << Cell(r.pose_summary.auc, 8) << ' ' << Cell(r.pose_summary.mpjpe_pa_mm, 12) << ' '
        << Cell(s.amv_iou, 8) << ' ' << Cell(s.rv_iou, 8) << ' ' << Cell(s.sv_iou, 8) << ' '
        << Cell(r.acceleration ? r.acceleration->error_mm : nan, 10) << ' '
        << Cell(r.vertex_error ? r.vertex_error->median_mm : nan, 8) << ' '
        << Cell(r.vertex_error ? r.vertex_error->p95_mm : nan, 8) << '\n';
  }
  if (!reports.empty()) {
    out << "(" << NumJoints(reports[0].joints) << " joints, " << reports[0].pose_summary.frames
        << " pose frames, " << (reports[0].surface_summary ? reports[0].surface_summary->frames : 0)
        << " surface frames, input camera " << reports[0].input_camera
        << "; Accel: mean vertex acceleration error, mm/frame^2; V50, V95: median and p95 vertex "
           "error against the true meshes, no alignment, over "
        << (reports[0].vertex_error ? reports[0].vertex_error->frames : 0) << " frames)\n";
  }
  return out.str();
}

void WritePerFrameCsv(const std::string& path, const EvaluationReport& report,
                      const std::vector<std::string>& camera_names) {
  std::map<int, const PoseFrameMetrics*> pose;
  std::map<int, const SurfaceFrameMetrics*> surface;
  std::map<int, bool> frames;
  for (const auto& p : report.pose) pose[p.frame] = &p, frames[p.frame] = true;
  for (const auto& s : report.surface) surface[s.frame] = &s, frames[s.frame] = true;
  auto number = [](double v) {
    if (!std::isfinite(v)) return std::string();
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.6g", v);
    return std::string(buffer);
  };
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "frame,GLE_mm,PCK3D,AUC,MPJPE_PA_mm,AMVIoU,RVIoU,SVIoU";
    for (const std::string& name : camera_names) out << ",IoU_" << name;
    out << '\n';
    for (const auto& [frame, unused] : frames) {
      out << frame;
      const auto p = pose.find(frame);
      if (p != pose.end()) {
        out << ',' << number(p->second->gle_mm) << ',' << number(p->second->pck) << ','
            << number(p->second->auc) << ',' << number(p->second->mpjpe_pa_mm);
      } else {
        out << ",,,,";
      }
      const auto s = surface.find(frame);
      if (s != surface.end()) {
        out << ',' << number(s->second->amv_iou) << ',' << number(s->second->rv_iou) << ','
            << number(s->second->sv_iou);
        for (double iou : s->second->iou_per_camera) out << ',' << number(iou);
      } else {
        out << ",,,";
        for (size_t c = 0; c < camera_names.size(); ++c) out << ',';
      }
      out << '\n';
    }
  });
}

void WritePckPlot(const std::string& path, const std::vector<EvaluationReport>& reports,
                  const std::vector<std::string>& labels) {
  const int width = 640, height = 480, left = 70, right = 20, top = 40, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto& thresholds = PckThresholds();
  auto to_pixel = [&](double threshold, double pck) {
    const double x = left + (width - left - right) * threshold / thresholds.back();
    const double y = height - bottom - (height - top - bottom) * pck / 100.0;
    return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
  };
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200);
  for (int pck = 0; pck <= 100; pck += 20) {
    cv::line(image, to_pixel(0, pck), to_pixel(thresholds.back(), pck), grey, 1);
    cv::putText(image, std::to_string(pck), to_pixel(0, pck) + cv::Point(-40, 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  for (int t = 0; t <= 150; t += 30) {
    cv::line(image, to_pixel(t, 0), to_pixel(t, 100), grey, 1);
    cv::putText(image, std::to_string(t), to_pixel(t, 0) + cv::Point(-10, 20),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  cv::rectangle(image, to_pixel(0, 100), to_pixel(thresholds.back(), 0), black, 1);
  cv::putText(image, "threshold (mm)", cv::Point(width / 2 - 50, height - 15),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  cv::putText(image, "3DPCK (%)", cv::Point(5, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
              cv::LINE_AA);
  const cv::Scalar colours[] = {{200, 60, 30},  {30, 30, 220}, {40, 160, 40},
                                {160, 40, 160}, {0, 140, 220}, {90, 90, 90}};
  for (size_t r = 0; r < reports.size(); ++r) {
    const cv::Scalar colour = colours[r % 6];
    const std::vector<double>& curve = reports[r].pose_summary.pck_curve;
    for (size_t i = 1; i < curve.size() && i < thresholds.size(); ++i) {
      cv::line(image, to_pixel(thresholds[i - 1], curve[i - 1]), to_pixel(thresholds[i], curve[i]),
               colour, 2, cv::LINE_AA);
    }
    const cv::Point legend(left + 300, height - bottom - 20 - 20 * static_cast<int>(r));
    cv::line(image, legend, legend + cv::Point(25, 0), colour, 2, cv::LINE_AA);
    cv::putText(image, r < labels.size() ? labels[r] : "", legend + cv::Point(32, 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw Error(path + ": cannot encode the PNG plot");
  WriteStringAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace deepcap
