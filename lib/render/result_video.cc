#include "render/result_video.h"

#include <filesystem>

#include "core/error.h"
#include "core/frame_selection.h"
#include "io/character_io.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "render/overlay.h"

namespace deepcap {
namespace {

int CameraIndex(const Sequence& sequence, const std::string& name, const std::string& flag) {
  const int c = sequence.rig().Find(name);
  if (c < 0) throw Error(flag + ": no camera '" + name + "' in " + sequence.dir());
  return c;
}

// The camera whose optical axis is closest to perpendicular to the input camera's.
int PerpendicularCamera(const Rig& rig, int input) {
  auto axis = [&](int c) { return rig.cameras[c].cam_from_world.rotation.row(2).transpose(); };
  int best = -1;
  double best_cos = 2;
  for (int c = 0; c < rig.Size(); ++c) {
    if (c == input) continue;
    const double cos = std::abs(axis(c).dot(axis(input)));
    if (cos < best_cos) best_cos = cos, best = c;
  }
  return best;
}

}  // namespace

ResultVideoSummary RenderResultVideo(const ResultVideoOptions& options, std::ostream& progress) {
  if (options.dataset.empty() || options.prediction.empty() || options.out.empty())
    throw Error("render: expected --dataset, --prediction and --out");
  if (options.height < 16) throw Error("--height: expected at least 16 px");
  const Sequence sequence = Sequence::Open(options.dataset);
  const std::string meshes_path = options.prediction + "/meshes.meshes";
  if (!std::filesystem::exists(meshes_path))
    throw Error(meshes_path + ": expected the predicted meshes (mvbl and infer write them)");
  const Character character = LoadCharacter(sequence.CharacterPath());
  const MeshSequence meshes = ReadSkeletoolMeshes(meshes_path, character.mesh.NumVertices());
  const int input = options.camera.empty() ? 0 : CameraIndex(sequence, options.camera, "--camera");
  int side = -1;
  if (options.side_camera.empty()) {
    side = PerpendicularCamera(sequence.rig(), input);
  } else if (options.side_camera != "none") {
    side = CameraIndex(sequence, options.side_camera, "--side_camera");
  }

  ResultVideoSummary summary;
  summary.side_camera = side >= 0 ? sequence.rig().cameras[side].name : "";
  const std::vector<int> picked = SelectFramePositions(options.frames, meshes.frame_ids);
  FrameSink sink(options.out, sequence.info().fps);
  MeshOverlay overlay(options.opacity);
  for (size_t k = 0; k < picked.size(); ++k) {
    const int i = picked[k], frame = meshes.frame_ids[i];
    std::vector<cv::Mat> panels;
    for (int c : {input, side}) {
      if (c < 0) continue;
      panels.push_back(overlay.Draw(sequence.rig().cameras[c], character.mesh, meshes.frames[i],
                                    sequence.ReadImage(c, frame)));
    }
    sink.Write(frame, SideBySide(panels, options.height));
    ++summary.frames;
    if ((k + 1) % 20 == 0 || k + 1 == picked.size())
      progress << "render: " << k + 1 << "/" << picked.size() << " frames\n";
  }
  sink.Close();
  summary.destination = sink.destination();
  summary.video = sink.video();
  return summary;
}

}  // namespace deepcap
