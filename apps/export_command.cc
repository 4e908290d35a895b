// deepcap export --prediction=DIR --character=PATH --format=bvh|gltf|obj|ply|abc
//                [--frames=a:b[:step]] [--bvh_unit=mm|cm|m] [--frame_rate=FPS]
//                [--gltf_morphs=residual|none] --out=PATH
// Exports a prediction (mvbl, merge, infer) or a sequence's gt/ folder for animation tools, in
// world coordinates (io/prediction_io.h says how each folder places the skeleton):
//   bvh       the skeletal motion (io/bvh_writer.h), --out a file
//   gltf      a .glb with the textured template, skeleton, skin, animation and per-frame residual
//             morph targets (io/gltf_writer.h), --out a file
//   obj, ply  the surface, one mesh per frame (io/mesh_frames.h), --out a folder
//   abc       Alembic: not packaged in Debian 12, an error naming the alternatives
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/frame_selection.h"
#include "io/bvh_writer.h"
#include "io/export_skeleton.h"
#include "io/gltf_writer.h"
#include "io/mesh_frames.h"
#include "io/prediction_io.h"
#include "layers/posed_surface.h"
#include "model/kinematics.h"

DEFINE_string(format, "", "export: bvh, gltf (.glb), obj or ply (a mesh per frame), abc");
DEFINE_string(bvh_unit, "mm", "export: BVH length unit, mm, cm or m");
DEFINE_double(frame_rate, 0.0,
              "export: frames per second (0: the sequence's when the folder names it, else 25)");
DEFINE_string(gltf_morphs, "residual",
              "export: residual (a morph target per frame: the exact predicted surface) or none "
              "(the skinned template only)");
DECLARE_string(prediction);
DECLARE_string(frames);
DECLARE_string(out);

namespace deepcap {
namespace {

// How far (mm) the character's skinned template at a frame's pose lies from the frame's
// predicted surface: the distance of their centroids, and the mean vertex distance. A skeleton
// placed in another frame than its meshes (a missing translation or rotation) moves the centroid
// by about its whole offset; deformation and secondary motion change the shape, hardly the
// centroid.
struct SurfaceDistance {
  double centroid_mm = 0.0;
  double mean_mm = 0.0;
};
SurfaceDistance DistanceToSurface(const Character& character, const Eigen::VectorXd& dofs,
                                  const RigidTransformd& world_from_model,
                                  const std::vector<Eigen::Vector3d>& surface) {
  const std::vector<Eigen::Vector3d> skinned =
      PosedSurface(character, nullptr, dofs, Eigen::Vector3d::Zero(), {}, {});
  SurfaceDistance d;
  if (skinned.empty()) return d;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  for (size_t v = 0; v < skinned.size(); ++v) {
    const Eigen::Vector3d e = world_from_model * skinned[v] - surface[v];
    offset += e;
    d.mean_mm += e.norm();
  }
  d.centroid_mm = offset.norm() / skinned.size();
  d.mean_mm /= skinned.size();
  return d;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

int RunExport() {
  const std::string format = FLAGS_format == "glb" ? "gltf" : FLAGS_format;
  if (format == "abc")
    throw Error(
        "--format=abc: Alembic is not packaged in Debian 12 (no libalembic-dev), so deepcap "
        "cannot write it; use --format=gltf (the surface as per-frame morph targets) or "
        "--format=obj|ply (one mesh per frame)");
  if (format != "bvh" && format != "gltf" && format != "obj" && format != "ply")
    throw Error("--format: expected bvh, gltf, obj, ply or abc, found '" + FLAGS_format + "'");
  if (FLAGS_prediction.empty()) throw Error("--prediction: expected a prediction folder");
  if (FLAGS_out.empty())
    throw Error(std::string("--out: expected ") + (format == "bvh" ? "a .bvh file"
                                                   : format == "gltf"
                                                       ? "a .glb file"
                                                       : "a folder for one mesh per frame"));
  const std::string out_ext = Lower(std::filesystem::path(FLAGS_out).extension().string());
  if (format == "bvh" && out_ext != ".bvh")
    throw Error("--out: expected a .bvh file for --format=bvh, found '" + FLAGS_out + "'");
  if (format == "gltf" && out_ext != ".glb")
    throw Error("--out: expected a .glb file for --format=gltf, found '" + FLAGS_out + "'");
  double mm_per_unit = 1.0;
  if (FLAGS_bvh_unit == "cm") {
    mm_per_unit = 10.0;
  } else if (FLAGS_bvh_unit == "m") {
    mm_per_unit = 1000.0;
  } else if (FLAGS_bvh_unit != "mm") {
    throw Error("--bvh_unit: expected mm, cm or m, found '" + FLAGS_bvh_unit + "'");
  }
  if (FLAGS_gltf_morphs != "residual" && FLAGS_gltf_morphs != "none")
    throw Error("--gltf_morphs: expected residual or none, found '" + FLAGS_gltf_morphs + "'");
  if (FLAGS_frame_rate < 0 || !std::isfinite(FLAGS_frame_rate))
    throw Error("--frame_rate: expected frames per second > 0 (or 0: the sequence's)");
  // The folder that will hold the output: the file's, or the one for a mesh per frame.
  const std::filesystem::path out_folder = format == "bvh" || format == "gltf"
                                               ? std::filesystem::path(FLAGS_out).parent_path()
                                               : std::filesystem::path(FLAGS_out);
  CheckOutputFolder(out_folder.empty() ? "." : out_folder.string());

  const Character character = LoadCharacterFromFlags();
  const PredictionMotion prediction =
      ReadPredictionMotion(FLAGS_prediction, character.skeleton.NumDofs());
  const Motion& motion = prediction.motion;
  if (motion.NumFrames() == 0)
    throw Error(FLAGS_prediction + "/motion.motion: expected at least one frame");
  // Positions in the motion of the frames selected by number.
  const std::vector<int> selected = SelectFramePositions(FLAGS_frames, motion.frame_ids);
  // Meshes: needed by the surface formats; when present they also check the world placement.
  const bool need_meshes =
      format == "obj" || format == "ply" || (format == "gltf" && FLAGS_gltf_morphs == "residual");
  const std::string meshes_path = FLAGS_prediction + "/meshes.meshes";
  MeshSequence meshes;
  if (need_meshes || std::filesystem::exists(meshes_path))
    meshes = ReadPredictionMeshes(FLAGS_prediction, motion, character.mesh.NumVertices());
  const bool have_meshes = !meshes.frames.empty();
  double fps = FLAGS_frame_rate > 0 ? FLAGS_frame_rate : prediction.fps;
  if (!(fps > 0)) {
    fps = 25.0;
    std::printf("export: the frame rate is unknown; 25 fps assumed (--frame_rate sets it)\n");
  }

  if (format == "bvh" || format == "gltf") {
    const std::filesystem::path parent = std::filesystem::path(FLAGS_out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
  }
  const auto start = std::chrono::steady_clock::now();
  const ExportSkeleton skeleton(character.skeleton, character.skin, character.rest_dofs);
  std::vector<std::vector<RigidTransformd>> poses;
  std::vector<std::vector<Eigen::Vector3d>> surfaces;
  std::vector<int> ids;
  std::vector<double> times;
  std::vector<RigidTransformd> world_from_joint;
  SurfaceDistance worst;
  for (int f : selected) {
    const int id = motion.frame_ids[f];
    if (have_meshes) {
      const SurfaceDistance d = DistanceToSurface(character, motion.frames[f],
                                                  prediction.world_from_model[f], meshes.frames[f]);
      worst.centroid_mm = std::max(worst.centroid_mm, d.centroid_mm);
      worst.mean_mm = std::max(worst.mean_mm, d.mean_mm);
      if (d.centroid_mm > 200.0) {
        char text[64];
        std::snprintf(text, sizeof(text), "%.0f", d.centroid_mm);
        throw Error(FLAGS_prediction + ": frame " + std::to_string(id) +
                    ": the skinned character's centroid is " + text +
                    " mm from that of meshes.meshes; expected motion.motion and report.json to "
                    "place the skeleton on the predicted surface (a " +
                    prediction.kind + " folder of another character or a wrong translation?)");
      }
    }
    ComputeWorldFromJoint(character.skeleton, motion.frames[f].data(), &world_from_joint);
    for (RigidTransformd& w : world_from_joint) w = prediction.world_from_model[f] * w;
    poses.push_back(skeleton.Pose(world_from_joint));
    ids.push_back(id);
    times.push_back((id - motion.frame_ids[selected.front()]) / fps);
    if (have_meshes && format != "bvh") surfaces.push_back(meshes.frames[f]);
  }

  std::string summary;
  char text[256];
  if (format == "bvh") {
    BvhWriteOptions options;
    options.mm_per_unit = mm_per_unit;
    // BVH frames are evenly spaced: the frame numbers' smallest step.
    int step = 0;
    bool even = true;
    for (size_t i = 1; i < ids.size(); ++i) {
      const int d = ids[i] - ids[i - 1];
      if (step > 0 && d != step) even = false;
      step = step == 0 ? d : std::min(step, d);
    }
    if (step <= 0) step = 1;
    options.frame_time_s = step / fps;
    if (!even)
      std::printf("export: the frames are not evenly spaced; BVH plays them every %d frames\n",
                  step);
    const BvhWriteReport report = WriteBvh(FLAGS_out, skeleton, poses, options);
    std::snprintf(text, sizeof(text),
                  "%d joints (of %d skeleton joints), Euler ZYX degrees, positions in %s, frame "
                  "time %.6f s",
                  report.joints, character.skeleton.NumJoints(), FLAGS_bvh_unit.c_str(),
                  options.frame_time_s);
    summary = text;
  } else if (format == "gltf") {
    GltfWriteOptions options;
    options.times_s = times;
    options.frame_ids = ids;
    if (FLAGS_gltf_morphs == "residual") options.surfaces = &surfaces;
    const GltfWriteReport report =
        WriteGlb(FLAGS_out, character.mesh, character.skin, skeleton, poses, options);
    std::snprintf(text, sizeof(text),
                  "%d vertices, %d joints, %d morph targets, texture %s, skin weights cut to 4 "
                  "(largest weight dropped %.3f), largest residual %.2f mm",
                  report.vertices, report.joints, report.morph_targets,
                  report.texture ? "embedded" : "none", report.max_dropped_weight,
                  report.max_residual_mm);
    summary = text;
  } else {
    const MeshFrameFormat mesh_format = ParseMeshFrameFormat(format, "--format");
    for (size_t i = 0; i < selected.size(); ++i)
      WriteMeshFrame(FLAGS_out, ids[i], mesh_format, character.mesh, meshes.frames[selected[i]]);
    summary = "one mesh per frame, " + std::to_string(character.mesh.NumVertices()) + " vertices";
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("export: %s, %zu of %d frames (%s) to %s in %.3f s: %s\n", format.c_str(),
              selected.size(), motion.NumFrames(), prediction.kind.c_str(), FLAGS_out.c_str(),
              seconds, summary.c_str());
  if (have_meshes)
    std::printf(
        "export: the skinned character lies on meshes.meshes: centroids at most %.2f mm apart "
        "(mean vertex distance at most %.2f mm)\n",
        worst.centroid_mm, worst.mean_mm);
  return 0;
}

}  // namespace deepcap
