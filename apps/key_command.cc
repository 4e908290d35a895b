// deepcap key --dataset=SEQ [--method=chroma|background] [--frames=...] [--cameras=NAME,...]
//             [--background=DIR] [--model_frames=25] [--overwrite] [--out=DIR] ...
// Foreground masks for a sequence from its images (lib/render/keying.h): chroma keying of
// green-screen footage, or background subtraction for static cameras against clean plates
// (DIR/<cam>.png or .jpg) or, without them, each camera's per-pixel median over the sequence.
// Writes SEQ/masks/<cam>/<frame:06d>.png (or OUT/<cam>/...), each atomically; masks already there
// are kept unless --overwrite, so a killed run resumes. Writing elsewhere than SEQ/masks, it
// scores the new masks against the sequence's own (IoU).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/frame_selection.h"
#include "core/heap_reuse.h"
#include "core/progress_meter.h"
#include "core/stopwatch.h"
#include "core/string_list.h"
#include "io/image_file.h"
#include "io/sequence.h"
#include "render/keying.h"
#include "render/mask_iou.h"

DEFINE_string(method, "chroma",
              "key: chroma (green or blue screen) or background (static cameras: clean plates "
              "or the median of the frames)");
DEFINE_string(background, "",
              "key --method=background: a folder of clean plates <cam>.png or <cam>.jpg (default: "
              "each camera's per-pixel median over --model_frames frames)");
DEFINE_int32(model_frames, 25,
             "key --method=background without --background: frames of the median model, spread "
             "over the sequence");
DEFINE_bool(overwrite, false, "key: replace masks that exist (default: keep them and resume)");
DEFINE_string(screen, "green", "key --method=chroma: the screen's colour, green or blue");
DEFINE_double(screen_level, 0.5,
              "key --method=chroma: a pixel whose screen excess is at least this fraction of the "
              "screen's behind it is screen");
DEFINE_double(spill_level, 0.3,
              "key --method=chroma: below this fraction it is surely the person; in between "
              "(spill, mixed pixels) it is the person where it touches such pixels");
DEFINE_int32(screen_cell, 32, "key --method=chroma: cell size (px) of the screen colour model");
DEFINE_double(threshold_sigmas, 6.0,
              "key --method=background: colour distance (noise sigmas) of sure foreground");
DEFINE_double(low_sigmas, 3.0,
              "key --method=background: colour distance (noise sigmas) of foreground touching "
              "sure foreground");
DEFINE_double(min_difference, 12.0,
              "key --method=background: the least colour distance (8-bit levels) of foreground");
DEFINE_int32(open_radius, -1,
             "key: radius (px) of the opening that removes specks (-1: the method's default, 0 "
             "chroma, 1 background)");
DEFINE_int32(close_radius, -1,
             "key: radius (px) of the closing that bridges cracks (-1: the method's default, 0 "
             "chroma, 2 background)");
DEFINE_double(min_blob, 0.002, "key: blobs smaller than this fraction of the largest are dropped");
DEFINE_int32(max_hole, -1,
             "key: enclosed holes up to this many pixels are filled (-1: the method's default, "
             "64 chroma, 400 background)");
DEFINE_string(despill_out, "",
              "key --method=chroma: also write the images with the screen's spill suppressed on "
              "the person, DIR/<cam>/<frame:06d>.jpg");
DECLARE_string(dataset);
DECLARE_string(cameras);
DECLARE_string(frames);
DECLARE_string(out);
DECLARE_int32(threads);

namespace deepcap {
namespace {

namespace fs = std::filesystem;

std::string FrameFile(const std::string& dir, const std::string& camera, int frame,
                      const char* extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d%s", frame, extension);
  return dir + "/" + camera + "/" + name;
}

void ApplyCleanupFlags(MaskCleanup* cleanup) {
  if (FLAGS_open_radius >= 0) cleanup->open_radius_px = FLAGS_open_radius;
  if (FLAGS_close_radius >= 0) cleanup->close_radius_px = FLAGS_close_radius;
  if (FLAGS_max_hole >= 0) cleanup->max_hole_px = FLAGS_max_hole;
  if (!(FLAGS_min_blob >= 0 && FLAGS_min_blob <= 1))
    throw Error("--min_blob: expected a fraction in [0, 1], found " +
                std::to_string(FLAGS_min_blob));
  cleanup->min_blob_fraction = FLAGS_min_blob;
}

// The clean plate of `camera` in `dir`: <camera>.png or <camera>.jpg.
cv::Mat ReadCleanPlate(const std::string& dir, const Camera& camera) {
  for (const char* extension : {".png", ".jpg", ".jpeg"}) {
    const std::string path = dir + "/" + camera.name + extension;
    if (!fs::exists(path)) continue;
    cv::Mat plate = cv::imread(path, cv::IMREAD_COLOR);
    if (plate.empty()) throw Error(path + ": cannot read the clean plate");
    if (plate.cols != camera.width || plate.rows != camera.height)
      throw Error(path + ": expected a " + std::to_string(camera.width) + "x" +
                  std::to_string(camera.height) + " clean plate, found " +
                  std::to_string(plate.cols) + "x" + std::to_string(plate.rows));
    return plate;
  }
  throw Error("--background: expected " + dir + "/" + camera.name + ".png or .jpg");
}

}  // namespace

int RunKey() {
  KeepFreedHeapForReuse();  // each image's working images are the same sizes as the last's
  if (FLAGS_dataset.empty()) throw Error("--dataset: expected a sequence folder");
  const bool chroma = FLAGS_method == "chroma";
  if (!chroma && FLAGS_method != "background")
    throw Error("--method: expected chroma or background, found '" + FLAGS_method + "'");
  if (chroma && !FLAGS_background.empty())
    throw Error("--background: only for --method=background");
  if (!chroma && !FLAGS_despill_out.empty()) throw Error("--despill_out: only for --method=chroma");
  if (FLAGS_model_frames < 1)
    throw Error("--model_frames: expected at least 1, found " + std::to_string(FLAGS_model_frames));
  if (!FLAGS_background.empty() && !fs::is_directory(FLAGS_background))
    throw Error("--background: expected a folder of clean plates, found '" + FLAGS_background +
                "'");

  ChromaKeyOptions chroma_options;
  if (FLAGS_screen == "blue") {
    chroma_options.screen = ScreenColour::kBlue;
  } else if (FLAGS_screen != "green") {
    throw Error("--screen: expected green or blue, found '" + FLAGS_screen + "'");
  }
  chroma_options.screen_level = FLAGS_screen_level;
  chroma_options.spill_level = FLAGS_spill_level;
  if (!(FLAGS_spill_level >= 0 && FLAGS_spill_level < FLAGS_screen_level &&
        FLAGS_screen_level <= 1))
    throw Error("--spill_level, --screen_level: expected 0 <= spill_level < screen_level <= 1");
  if (FLAGS_screen_cell < 4) throw Error("--screen_cell: expected at least 4 pixels");
  chroma_options.screen_cell_px = FLAGS_screen_cell;
  ApplyCleanupFlags(&chroma_options.cleanup);
  BackgroundKeyOptions background_options;
  background_options.threshold_sigmas = FLAGS_threshold_sigmas;
  background_options.low_sigmas = FLAGS_low_sigmas;
  background_options.min_difference = FLAGS_min_difference;
  if (!(FLAGS_low_sigmas > 0 && FLAGS_low_sigmas <= FLAGS_threshold_sigmas))
    throw Error("--low_sigmas, --threshold_sigmas: expected 0 < low_sigmas <= threshold_sigmas");
  ApplyCleanupFlags(&background_options.cleanup);

  const Sequence sequence = Sequence::Open(FLAGS_dataset, SplitList(FLAGS_cameras));
  const std::vector<int> frames = SelectFrameNumbers(FLAGS_frames, sequence.info().frames);
  const bool to_sequence = FLAGS_out.empty();
  const std::string out_dir = to_sequence ? FLAGS_dataset + "/masks" : FLAGS_out;
  CheckOutputFolder(out_dir);  // before minutes of work, not at the first mask
  if (!FLAGS_despill_out.empty()) CheckOutputFolder(FLAGS_despill_out);

  // The work: every selected (camera, frame) whose mask is not there yet.
  struct Item {
    int camera, frame;
    std::string path;
  };
  std::vector<Item> todo;
  int kept = 0;
  for (int c = 0; c < sequence.NumCameras(); ++c) {
    const std::string& name = sequence.rig().cameras[c].name;
    fs::create_directories(out_dir + "/" + name);
    if (!FLAGS_despill_out.empty()) fs::create_directories(FLAGS_despill_out + "/" + name);
    for (int frame : frames) {
      const std::string path =
          to_sequence ? sequence.MaskPath(c, frame) : FrameFile(out_dir, name, frame, ".png");
      if (!FLAGS_overwrite && fs::exists(path)) {
        ++kept;
        continue;
      }
      todo.push_back({c, frame, path});
    }
  }

  const int threads = std::max(
      1, FLAGS_threads > 0 ? FLAGS_threads : static_cast<int>(std::thread::hardware_concurrency()));
  // Run `work(i)` for i in [0, n) on the worker threads; rethrows the first failure.
  auto parallel = [&](int n, const std::function<void(int)>& work) {
    std::atomic<int> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    auto worker = [&] {
      for (int i = next++; i < n; i = next++) {
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (failure) return;
        }
        try {
          work(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < std::min(threads, n); ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  };

  const auto start = std::chrono::steady_clock::now();
  // Backgrounds of the cameras with work: clean plates, or the median of frames spread evenly
  // over the whole sequence (the person moves through more of it than through a short range).
  std::vector<cv::Mat> backgrounds(sequence.NumCameras());
  std::string background_source = "none";
  if (!chroma) {
    std::vector<char> needed(sequence.NumCameras(), 0);
    for (const Item& item : todo) needed[item.camera] = 1;
    const std::vector<int>& all = sequence.info().frames;
    std::vector<int> model_frames;
    const int count = std::min<int>(FLAGS_model_frames, static_cast<int>(all.size()));
    for (int i = 0; i < count; ++i)
      model_frames.push_back(all[(2 * i + 1) * all.size() / (2 * count)]);
    background_source = FLAGS_background.empty() ? "median of " + std::to_string(count) + " frames"
                                                 : "clean plates " + FLAGS_background;
    if (FLAGS_background.empty() && count < 10) {
      std::fprintf(stderr,
                   "key: warning: the background model is the median of only %d frames; where "
                   "the person stays in half of them it is the person (give clean plates with "
                   "--background)\n",
                   count);
    }
    parallel(sequence.NumCameras(), [&](int c) {
      if (!needed[c]) return;
      if (!FLAGS_background.empty()) {
        backgrounds[c] = ReadCleanPlate(FLAGS_background, sequence.rig().cameras[c]);
        return;
      }
      std::vector<cv::Mat> images;
      for (int frame : model_frames) images.push_back(sequence.ReadImage(c, frame));
      backgrounds[c] = MedianBackground(images);
    });
  }

  ProgressMeter progress(&std::cerr, "key", std::max<long>(1, todo.size()), "camera-frames", 2.0);
  std::atomic<long> done{0};
  std::mutex score_mutex;
  double iou_sum = 0, iou_min = 100;
  int scored = 0;
  std::mutex progress_mutex;
  parallel(static_cast<int>(todo.size()), [&](int i) {
    const Item& item = todo[i];
    cv::Mat image = sequence.ReadImage(item.camera, item.frame);
    const cv::Mat mask = chroma
                             ? ChromaKey(image, chroma_options)
                             : BackgroundKey(image, backgrounds[item.camera], background_options);
    WriteImageAtomically(item.path, mask, {});
    if (!FLAGS_despill_out.empty()) {
      SuppressSpill(mask, chroma_options.screen, &image);
      WriteImageAtomically(FrameFile(FLAGS_despill_out, sequence.rig().cameras[item.camera].name,
                                     item.frame, ".jpg"),
                           image, {cv::IMWRITE_JPEG_QUALITY, 95});
    }
    if (!to_sequence && fs::exists(sequence.MaskPath(item.camera, item.frame))) {
      const double iou = MaskIoU(mask, sequence.ReadMask(item.camera, item.frame));
      std::lock_guard<std::mutex> lock(score_mutex);
      iou_sum += iou;
      iou_min = std::min(iou_min, iou);
      ++scored;
    }
    const long finished = ++done;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.Update(finished);
  });
  const double seconds = SecondsSince(start);

  nlohmann::json report;
  report["method"] = FLAGS_method;
  report["masks"] = out_dir;
  report["background"] = background_source;
  report["camera_frames"] = static_cast<long>(todo.size());
  report["kept"] = kept;
  report["seconds"] = seconds;
  report["camera_frames_per_second"] = seconds > 0 ? todo.size() / seconds : 0.0;
  if (scored > 0) {
    report["iou_percent_mean"] = iou_sum / scored;
    report["iou_percent_min"] = iou_min;
    report["scored"] = scored;
  }
  std::printf("%s\n", report.dump(1).c_str());
  return 0;
}

}  // namespace deepcap
