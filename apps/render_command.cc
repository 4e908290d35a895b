// deepcap render --dataset=SEQ --prediction=PRED [--camera=NAME] [--side_camera=NAME|none]
//   [--frames=a:b[:step]] [--height=480] --out=FILE.mp4|DIR
// The predicted mesh shaded over the input frames beside a second view (lib/render/
// result_video.h): an MP4, or PNG frames when no codec is available or --out is a folder.
#include <iostream>

#include "apps/commands.h"
#include "render/result_video.h"

DEFINE_string(camera, "", "render: the input view (default: the first camera)");
DEFINE_string(side_camera, "",
              "render: the second view (default: the camera most nearly at right angles to the "
              "input one; none: the input view alone)");
DEFINE_int32(height, 480, "render: height of each panel in pixels");
DECLARE_string(dataset);
DECLARE_string(prediction);
DECLARE_string(frames);
DECLARE_string(out);

namespace deepcap {

int RunRender() {
  ResultVideoOptions options;
  options.dataset = FLAGS_dataset;
  options.prediction = FLAGS_prediction;
  options.camera = FLAGS_camera;
  options.side_camera = FLAGS_side_camera;
  options.frames = FLAGS_frames;
  options.height = FLAGS_height;
  options.out = FLAGS_out;
  const ResultVideoSummary summary = RenderResultVideo(options, std::cerr);
  std::printf("render: %d frames (%s%s) in %s\n", summary.frames,
              summary.side_camera.empty() ? "input view" : "input view | ",
              summary.side_camera.c_str(), summary.destination.c_str());
  if (!summary.video && options.out.size() > 4 &&
      options.out.compare(options.out.size() - 4, 4, ".mp4") == 0)
    std::printf("render: no MP4 codec available; wrote PNG frames instead\n");
  return 0;
}

}  // namespace deepcap
