// deepcap render's library: a prediction's meshes (PRED/meshes.meshes, or a sequence's gt/) shaded
// over the input camera's frames, beside the same frame from a second camera, as the paper's
// figures; to an MP4 or a folder of PNGs (render/overlay.h's FrameSink).
#pragma once

#include <ostream>
#include <string>

namespace deepcap {

struct ResultVideoOptions {
  std::string dataset;     // the sequence (images and calibration)
  std::string prediction;  // a folder with meshes.meshes (mvbl, infer, or SEQ/gt)
  std::string camera;      // the input view; empty: the first camera
  // The second view; empty: the camera viewing most nearly at right angles to the input one
  // ("none": the input view alone).
  std::string side_camera;
  std::string frames;  // a selection by frame number among the prediction's; empty: all
  std::string out;     // FILE.mp4 or a folder
  int height = 480;    // of each panel, px
  double opacity = 0.75;
};

struct ResultVideoSummary {
  int frames = 0;
  std::string destination;  // the .mp4 or the PNG folder
  bool video = false;
  std::string side_camera;  // "" without one
};

// Throws Error naming the file when the prediction or the sequence lacks what it needs.
ResultVideoSummary RenderResultVideo(const ResultVideoOptions& options, std::ostream& progress);

}  // namespace deepcap
