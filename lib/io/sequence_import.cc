#include "io/sequence_import.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/frame_selection.h"
#include "core/progress_meter.h"
#include "core/text_file.h"
#include "io/easymocap_annots.h"
#include "io/image_file.h"
#include "io/json_util.h"
#include "io/opencv_cameras.h"
#include "io/openpose.h"
#include "io/sequence.h"
#include "io/skeletool_calibration.h"
#include "io/video_frames.h"

namespace deepcap {
namespace fs = std::filesystem;
namespace {

const std::vector<std::string> kImageSuffixes = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff"};
const std::vector<std::string> kVideoSuffixes = {".mp4", ".avi", ".mov", ".mkv", ".webm"};

bool IsJpeg(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".jpg" || ext == ".jpeg";
}

Rig ReadCalibration(const SequenceImportOptions& options) {
  const std::vector<std::string>& files = options.calibration;
  if (files.size() == 2) {
    return ReadOpenCvCameras(files[0], files[1], options.calibration_mm_per_unit);
  }
  if (files.size() == 1 && fs::path(files[0]).extension() == ".calibration") {
    return ReadSkeletoolCalibration(files[0]);
  }
  throw Error("--calibration: expected intri.yml,extri.yml or a .calibration file");
}

// The video of each camera folder name: DIR/<cam>.<ext>.
std::map<std::string, std::string> FindVideos(const std::string& dir,
                                              std::vector<UnusableFile>* unusable) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw Error(dir + ": expected a folder of videos");
  std::map<std::string, std::string> videos;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (!entry.is_regular_file() ||
        std::find(kVideoSuffixes.begin(), kVideoSuffixes.end(), ext) == kVideoSuffixes.end()) {
      unusable->push_back({entry.path().string(), "not a video (.mp4 .avi .mov .mkv .webm)"});
      continue;
    }
    videos[entry.path().stem().string()] = entry.path().string();
  }
  return videos;
}

// Places `source` at `target` (symlink or copy for JPEGs, re-encoded otherwise), atomically.
void PlaceImage(const std::string& source, const std::string& target, bool copy) {
  const std::string temporary = TemporaryPathFor(target);
  std::error_code error;
  if (IsJpeg(source) && !copy) {
    fs::create_symlink(fs::absolute(source).lexically_normal(), temporary, error);
  } else if (IsJpeg(source)) {
    // Read and written by our writer, not fs::copy_file: its sendfile reports a full disk as
    // "Input/output error" and leaves the part it copied.
    WriteStringAtomically(target, ReadFileToString(source));
    return;
  } else {
    const cv::Mat image = ReadImageFile(source, cv::IMREAD_COLOR);
    WriteImageAtomically(target, image, {cv::IMWRITE_JPEG_QUALITY, 95});
    return;
  }
  if (error) throw Error(target + ": cannot place " + source + " (" + error.message() + ")");
  RenameFile(temporary, target);
}

// Keypoints of one file: OpenPose for *_keypoints.json or a "people" array, else EasyMocap.
std::vector<PersonKeypoints> ReadDetections(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  const std::string suffix = "_keypoints.json";
  if (name.size() >= suffix.size() &&
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return ReadOpenPoseJson(path);
  }
  const nlohmann::json root = ReadJsonFile(path);
  if (root.is_object() && root.contains("people")) return ReadOpenPoseJson(path);
  return ReadEasyMocapAnnots(path);
}

void WriteMask(const std::string& source, const std::string& target, const Camera& camera) {
  const cv::Mat mask = ReadImageFile(source, cv::IMREAD_GRAYSCALE, "a mask image");
  if (mask.cols != camera.width || mask.rows != camera.height) {
    throw Error(source + ": expected a " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height) + " mask (camera " + camera.name + "), found " +
                std::to_string(mask.cols) + "x" + std::to_string(mask.rows));
  }
  WriteImageAtomically(target, mask >= 128);  // 0 or 255
}

void MakeDir(const std::string& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error) throw Error(path + ": cannot create the folder (" + error.message() + ")");
}

nlohmann::json ReportJson(const SequenceImportReport& report) {
  nlohmann::json unusable = nlohmann::json::array();
  for (const UnusableFile& u : report.unusable)
    unusable.push_back({{"path", u.path}, {"reason", u.reason}});
  return {{"cameras", report.cameras},
          {"frames", report.frames.size()},
          {"dropped_cameras", report.dropped_cameras},
          {"incomplete_frames", report.incomplete_frames},
          {"detections", report.detections},
          {"masks", report.masks},
          {"frames_without_detections", report.frames_without_detections},
          {"unusable", unusable}};
}

}  // namespace

SequenceImportReport ImportSequence(const SequenceImportOptions& options, std::ostream* progress) {
  if (options.out.empty()) throw Error("--out: expected the sequence folder to create");
  if (options.images.empty() == options.videos.empty())
    throw Error("import: expected exactly one of --images=DIR and --videos=DIR");
  if (options.character.empty() || !fs::is_regular_file(options.character))
    throw Error("--character: expected a character file, found '" + options.character + "'");
  SequenceImportReport report;
  Rig rig = ReadCalibration(options);

  // Cameras: the calibration's, in its order, that have footage (and are selected).
  std::map<std::string, std::string> videos;
  std::map<std::string, CameraFrameFiles> images;
  if (!options.videos.empty()) videos = FindVideos(options.videos, &report.unusable);
  for (const std::string& name : options.cameras) {
    if (rig.Find(name) < 0) throw Error("--cameras: '" + name + "' is not in the calibration");
  }
  const auto has_footage = [&](const std::string& name) {
    return videos.count(name) > 0 || images.count(name) > 0;
  };
  if (!options.images.empty())
    images = ScanCameraFolders(options.images, kImageSuffixes, &report.unusable);
  Rig selected;
  for (const Camera& camera : rig.cameras) {
    const bool wanted = options.cameras.empty() ||
                        std::find(options.cameras.begin(), options.cameras.end(), camera.name) !=
                            options.cameras.end();
    if (!wanted) continue;
    if (!has_footage(camera.name)) {
      report.dropped_cameras.push_back(camera.name + ": no footage");
      continue;
    }
    selected.cameras.push_back(camera);
  }
  for (const auto& [name, files] : images) {
    if (rig.Find(name) < 0) report.dropped_cameras.push_back(name + ": not in the calibration");
  }
  for (const auto& [name, path] : videos) {
    if (rig.Find(name) < 0) report.dropped_cameras.push_back(name + ": not in the calibration");
  }
  if (selected.cameras.empty()) {
    throw Error((options.images.empty() ? options.videos : options.images) +
                ": expected footage of at least one calibrated camera (folder names = camera "
                "names)");
  }

  // Videos are decoded into the layout first; they then are the image folders.
  double fps = options.fps;
  if (!videos.empty()) {
    for (const Camera& camera : selected.cameras) {
      const std::string dir = (fs::path(options.out) / "images" / camera.name).string();
      const VideoFramesResult decoded = ExtractVideoFrames(videos[camera.name], dir, 0, progress);
      if (fps <= 0 && decoded.fps > 0) fps = decoded.fps;
    }
    std::vector<UnusableFile> ignored;
    images = ScanCameraFolders((fs::path(options.out) / "images").string(), {".jpg"}, &ignored);
  }
  if (fps <= 0) fps = 25.0;

  // Frames: those with an image in every selected camera.
  std::set<int> all_frames;
  for (const Camera& camera : selected.cameras)
    for (const auto& [frame, path] : images[camera.name].by_frame) all_frames.insert(frame);
  std::vector<int> complete;
  for (int frame : all_frames) {
    bool everywhere = true;
    for (const Camera& camera : selected.cameras)
      everywhere = everywhere && images[camera.name].by_frame.count(frame) > 0;
    (everywhere ? complete : report.incomplete_frames).push_back(frame);
  }
  if (complete.empty())
    throw Error(options.images +
                ": expected frames with an image in every "
                "selected camera, found none");
  report.frames = SelectFrameNumbers(options.frames, complete);

  // Image sizes: the calibration's, or the first image's when it has none.
  for (Camera& camera : selected.cameras) {
    const std::string& first = images[camera.name].by_frame.at(report.frames.front());
    const cv::Mat image = ReadImageFile(first, cv::IMREAD_COLOR);
    if (camera.width == 0 || camera.height == 0) {
      camera.width = image.cols;
      camera.height = image.rows;
    } else if (image.cols != camera.width || image.rows != camera.height) {
      throw Error(first + ": expected " + std::to_string(camera.width) + "x" +
                  std::to_string(camera.height) + " pixels (the calibration of camera " +
                  camera.name + "), found " + std::to_string(image.cols) + "x" +
                  std::to_string(image.rows));
    }
  }

  std::map<std::string, CameraFrameFiles> keypoints, masks;
  if (!options.keypoints.empty())
    keypoints = ScanCameraFolders(options.keypoints, {".json"}, &report.unusable);
  if (!options.masks.empty())
    masks = ScanCameraFolders(options.masks, {".png", ".jpg", ".jpeg", ".bmp"}, &report.unusable);
  for (const Camera& camera : selected.cameras) {
    for (auto* folder : {&images, &keypoints, &masks}) {
      const auto it = folder->find(camera.name);
      if (it == folder->end()) continue;
      report.unusable.insert(report.unusable.end(), it->second.unusable.begin(),
                             it->second.unusable.end());
    }
  }

  for (const Camera& camera : selected.cameras) {
    report.cameras.push_back(camera.name);
    for (const char* folder : {"images", "masks", "keypoints"})
      MakeDir((fs::path(options.out) / folder / camera.name).string());
  }
  const std::string& out = options.out;
  ProgressMeter meter(progress, "import", static_cast<long>(report.frames.size()), "frames");
  long done = 0;
  for (int frame : report.frames) {
    for (const Camera& camera : selected.cameras) {
      const std::string image = sequence_layout::ImagePath(out, camera.name, frame);
      const std::string& source = images[camera.name].by_frame.at(frame);
      if (!fs::exists(image) && fs::absolute(source) != fs::absolute(image))
        PlaceImage(source, image, options.copy_images);

      std::vector<PersonKeypoints> people;
      const auto file = keypoints.find(camera.name);
      if (file != keypoints.end() && file->second.by_frame.count(frame) > 0) {
        const std::string& path = file->second.by_frame.at(frame);
        try {
          people = ReadDetections(path);
          ++report.detections[camera.name];
        } catch (const Error& e) {
          report.unusable.push_back({path, e.what()});
        }
      }
      if (SelectPerson(people) < 0) ++report.frames_without_detections;
      WriteOpenPoseJson(sequence_layout::KeypointsPath(out, camera.name, frame), people);

      const auto m = masks.find(camera.name);
      if (m != masks.end() && m->second.by_frame.count(frame) > 0) {
        WriteMask(m->second.by_frame.at(frame), sequence_layout::MaskPath(out, camera.name, frame),
                  camera);
        ++report.masks[camera.name];
      }
    }
    meter.Update(++done);
  }

  SequenceInfo info;
  info.character = fs::absolute(options.character).lexically_normal().string();
  if (!options.landmarks.empty())
    info.landmarks = fs::absolute(options.landmarks).lexically_normal().string();
  if (!options.graph.empty()) info.graph = fs::absolute(options.graph).lexically_normal().string();
  info.fps = fps;
  info.frames = report.frames;
  info.cameras = report.cameras;
  WriteJsonFile((fs::path(out) / "import_report.json").string(), ReportJson(report));
  CreateSequenceLayout(out, info, selected);
  return report;
}

}  // namespace deepcap
