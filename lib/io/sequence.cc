#include "io/sequence.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/image_file.h"
#include "io/json_util.h"
#include "io/openpose.h"
#include "io/skeletool_calibration.h"
#include "io/skeletool_motion.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "deepcap sequence v1";

std::string Join(const std::string& dir, const std::string& relative) {
  return (fs::path(dir) / relative).string();
}

std::string FramePath(const std::string& dir, const char* folder, const std::string& camera,
                      int frame, const char* suffix) {
  char name[48];
  std::snprintf(name, sizeof(name), "%06d%s", frame, suffix);
  return (fs::path(dir) / folder / camera / name).string();
}

// A name from the file, quoted for an error message (bounded and printable).
std::string Quoted(const std::string& s) { return DescribeJson(nlohmann::json(s)); }

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The checks shared by the reader and the writer; `name` is the file.
void Validate(const std::string& name, const SequenceInfo& info) {
  if (info.character.empty()) throw Error(name + ": expected \"character\": a path");
  if (!(info.fps > 0)) throw Error(name + ": expected \"fps\": a positive number");
  if (info.units != "mm")
    throw Error(name + ": expected \"units\": \"mm\", found " + Quoted(info.units));
  std::set<int> frames;
  for (size_t i = 0; i < info.frames.size(); ++i) {
    const std::string where = name + ": \"frames\"[" + std::to_string(i) + "]: ";
    if (info.frames[i] < 0)
      throw Error(where + "expected a non-negative frame number, found " +
                  std::to_string(info.frames[i]));
    if (!frames.insert(info.frames[i]).second)
      throw Error(where + "expected distinct frame numbers, found " +
                  std::to_string(info.frames[i]) + " twice");
  }
  if (info.cameras.empty()) throw Error(name + ": expected \"cameras\": at least one name");
  std::set<std::string> cameras;
  for (size_t i = 0; i < info.cameras.size(); ++i) {
    const std::string where = name + ": \"cameras\"[" + std::to_string(i) + "]: ";
    const std::string& c = info.cameras[i];
    // Names become folder names.
    if (c.empty() || c == "." || c == ".." || c.find_first_of("/\\") != std::string::npos)
      throw Error(where + "expected a camera name usable as a folder name, found " + Quoted(c));
    if (!cameras.insert(c).second)
      throw Error(where + "expected distinct camera names, found " + Quoted(c) + " twice");
  }
  if (!info.recipe.is_null() && !info.recipe.is_object())
    throw Error(name + ": expected \"recipe\": an object or null");
}

std::vector<std::string> CameraNames(const Rig& rig) {
  std::vector<std::string> names;
  for (const Camera& c : rig.cameras) names.push_back(c.name);
  return names;
}

std::string ResolvePath(const std::string& dir, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return Join(dir, path);
}

}  // namespace

SequenceInfo ParseSequenceInfo(const std::string& name, const std::string& contents) try {
  const nlohmann::json json = ParseJson(name, contents);
  if (!json.is_object()) throw Error(name + ": expected a JSON object (a sequence.json)");
  if (!json.contains("format") || json["format"] != kFormat)
    throw Error(name + ": expected \"format\": \"" + kFormat + "\", found " +
                (json.contains("format") ? DescribeJson(json["format"]) : std::string("none")));
  SequenceInfo info;
  const auto string_key = [&](const char* key, bool nullable) -> std::string {
    if (!json.contains(key) || json[key].is_null()) {
      if (nullable) return "";
      throw Error(name + ": expected \"" + key + "\": a string");
    }
    if (!json[key].is_string())
      throw Error(name + ": expected \"" + key + "\": a string" + (nullable ? " or null" : "") +
                  ", found " + DescribeJson(json[key]));
    return json[key].get<std::string>();
  };
  info.character = string_key("character", false);
  info.landmarks = string_key("landmarks", true);
  info.graph = string_key("graph", true);
  if (!json.contains("fps") || !json["fps"].is_number())
    throw Error(name + ": expected \"fps\": a number");
  info.fps = json["fps"].get<double>();
  if (!json.contains("frames") || !json["frames"].is_array())
    throw Error(name + ": expected \"frames\": [frame numbers]");
  for (size_t i = 0; i < json["frames"].size(); ++i) {
    const nlohmann::json& f = json["frames"][i];
    // is_number_integer also rules out 2.0: frame numbers are written as integers.
    if (!f.is_number_integer() || f.get<std::int64_t>() > INT32_MAX ||
        f.get<std::int64_t>() < INT32_MIN)
      throw Error(name + ": \"frames\"[" + std::to_string(i) + "]: expected an integer, found " +
                  DescribeJson(f));
    info.frames.push_back(f.get<int>());
  }
  if (!json.contains("cameras") || !json["cameras"].is_array())
    throw Error(name + ": expected \"cameras\": [camera names]");
  for (size_t i = 0; i < json["cameras"].size(); ++i) {
    const nlohmann::json& c = json["cameras"][i];
    if (!c.is_string())
      throw Error(name + ": \"cameras\"[" + std::to_string(i) + "]: expected a string, found " +
                  DescribeJson(c));
    info.cameras.push_back(c.get<std::string>());
  }
  if (json.contains("units")) {
    if (!json["units"].is_string())
      throw Error(name + ": expected \"units\": \"mm\", found " + DescribeJson(json["units"]));
    info.units = json["units"].get<std::string>();
  }
  if (json.contains("recipe")) info.recipe = json["recipe"];
  if (json.contains("seed") && !json["seed"].is_null()) {
    if (!json["seed"].is_number_integer())
      throw Error(name + ": expected \"seed\": an integer, found " + DescribeJson(json["seed"]));
    info.seed = json["seed"].get<std::int64_t>();
  }
  Validate(name, info);
  return info;
} catch (const nlohmann::json::exception& e) {
  ThrowJsonValueError(name, e);
}

SequenceInfo ReadSequenceInfo(const std::string& path) {
  if (!fs::exists(path))
    throw Error(path + ": expected a sequence description (sequence.json), file not found");
  return ParseSequenceInfo(path, ReadFileToString(path));
}

void WriteSequenceInfo(const std::string& path, const SequenceInfo& info) {
  Validate(path, info);
  // ordered_json keeps the documented key order.
  nlohmann::ordered_json json;
  json["format"] = kFormat;
  json["character"] = info.character;
  json["landmarks"] =
      info.landmarks.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(info.landmarks);
  if (!info.graph.empty()) json["graph"] = info.graph;
  json["fps"] = info.fps;
  json["frames"] = info.frames;
  json["cameras"] = info.cameras;
  json["units"] = info.units;
  json["recipe"] = nlohmann::ordered_json::parse(info.recipe.dump());
  json["seed"] = info.seed;
  WriteStringAtomically(path, json.dump(1) + "\n");
}

namespace sequence_layout {
std::string InfoPath(const std::string& dir) { return Join(dir, "sequence.json"); }
std::string CalibrationPath(const std::string& dir) { return Join(dir, "calibration.calibration"); }
std::string ImagePath(const std::string& dir, const std::string& camera, int frame) {
  return FramePath(dir, "images", camera, frame, ".jpg");
}
std::string MaskPath(const std::string& dir, const std::string& camera, int frame) {
  return FramePath(dir, "masks", camera, frame, ".png");
}
std::string KeypointsPath(const std::string& dir, const std::string& camera, int frame) {
  return FramePath(dir, "keypoints", camera, frame, "_keypoints.json");
}
std::string GroundTruthDir(const std::string& dir) { return Join(dir, "gt"); }
std::string GroundTruthMotionPath(const std::string& dir) { return Join(dir, "gt/motion.motion"); }
std::string GroundTruthLandmarksPath(const std::string& dir) {
  return Join(dir, "gt/landmarks3d.json");
}
std::string GroundTruthDeformationPath(const std::string& dir) {
  return Join(dir, "gt/deformation.json");
}
std::string GroundTruthMeshesPath(const std::string& dir) { return Join(dir, "gt/meshes.meshes"); }
}  // namespace sequence_layout

Sequence Sequence::Open(const std::string& dir, const std::vector<std::string>& camera_subset) {
  Sequence sequence;
  sequence.dir_ = dir;
  sequence.info_ = ReadSequenceInfo(sequence_layout::InfoPath(dir));
  const std::vector<std::string>& available = sequence.info_.cameras;
  std::set<std::string> selected;
  for (const std::string& name : camera_subset) {
    if (std::find(available.begin(), available.end(), name) == available.end())
      throw Error(sequence_layout::InfoPath(dir) + ": no camera '" + name +
                  "' in the sequence; available: " + JoinNames(available));
    selected.insert(name);
  }
  const std::string calibration_path = sequence_layout::CalibrationPath(dir);
  const Rig calibration = ReadSkeletoolCalibration(calibration_path);
  for (const std::string& name : available) {
    if (!camera_subset.empty() && !selected.count(name)) continue;
    const int index = calibration.Find(name);
    if (index < 0)
      throw Error(calibration_path + ": expected a camera '" + name +
                  "' (listed in sequence.json); the calibration has: " +
                  JoinNames(CameraNames(calibration)));
    sequence.rig_.cameras.push_back(calibration.cameras[index]);
  }
  return sequence;
}

std::string Sequence::CharacterPath() const { return ResolvePath(dir_, info_.character); }
std::string Sequence::LandmarksPath() const { return ResolvePath(dir_, info_.landmarks); }
std::string Sequence::GraphPath() const { return ResolvePath(dir_, info_.graph); }

const std::string& Sequence::CameraName(int camera) const {
  if (camera < 0 || camera >= rig_.Size())
    throw Error(dir_ + ": camera index " + std::to_string(camera) + " out of range (" +
                std::to_string(rig_.Size()) + " cameras selected)");
  return rig_.cameras[camera].name;
}

std::string Sequence::ImagePath(int camera, int frame) const {
  return sequence_layout::ImagePath(dir_, CameraName(camera), frame);
}
std::string Sequence::MaskPath(int camera, int frame) const {
  return sequence_layout::MaskPath(dir_, CameraName(camera), frame);
}
std::string Sequence::KeypointsPath(int camera, int frame) const {
  return sequence_layout::KeypointsPath(dir_, CameraName(camera), frame);
}

cv::Mat Sequence::ReadImage(int camera, int frame) const {
  const std::string path = ImagePath(camera, frame);
  if (!fs::exists(path)) throw Error(path + ": expected an image, file not found");
  cv::Mat image = ReadImageFile(path, cv::IMREAD_COLOR);
  const Camera& c = rig_.cameras[camera];
  // A frame of another size would put every projection at the wrong pixel.
  if (c.width > 0 && c.height > 0 && (image.cols != c.width || image.rows != c.height))
    throw Error(path + ": expected a " + std::to_string(c.width) + " x " +
                std::to_string(c.height) + " image (camera " + c.name + "), found " +
                std::to_string(image.cols) + " x " + std::to_string(image.rows));
  return image;
}

cv::Mat Sequence::ReadMask(int camera, int frame) const {
  const std::string path = MaskPath(camera, frame);
  if (!fs::exists(path)) throw Error(path + ": expected a mask image, file not found");
  const cv::Mat gray = ReadImageFile(path, cv::IMREAD_GRAYSCALE, "a mask image");
  const Camera& c = rig_.cameras[camera];
  if (gray.cols != c.width || gray.rows != c.height)
    throw Error(path + ": expected a " + std::to_string(c.width) + " x " +
                std::to_string(c.height) + " mask (camera " + c.name + "), found " +
                std::to_string(gray.cols) + " x " + std::to_string(gray.rows));
  cv::Mat mask(gray.size(), CV_8U);
  for (int y = 0; y < gray.rows; ++y) {
    const uchar* in = gray.ptr<uchar>(y);
    uchar* out = mask.ptr<uchar>(y);
    for (int x = 0; x < gray.cols; ++x) out[x] = in[x] >= 128 ? 255 : 0;
  }
  return mask;
}

std::vector<Eigen::Vector3d> Sequence::ReadLandmarkDetections(int camera, int frame,
                                                              const LandmarkSet& landmarks,
                                                              int person_id,
                                                              MissingKeypoints missing,
                                                              std::vector<int>* degenerate) const {
  if (degenerate) degenerate->clear();
  std::vector<Eigen::Vector3d> detections(landmarks.Size(), Eigen::Vector3d::Zero());
  const std::string path = KeypointsPath(camera, frame);
  if (!fs::exists(path)) {
    if (missing == MissingKeypoints::kNoDetection) return detections;
    throw Error(path + ": expected an OpenPose keypoints file, file not found");
  }
  const std::vector<PersonKeypoints> people = ReadOpenPoseJson(path);
  const int person = SelectPerson(people, person_id);
  if (person < 0) return detections;
  const std::vector<Eigen::Vector3d>& keypoints = people[person].keypoints;
  const std::vector<int>& bad = people[person].degenerate;
  for (int m = 0; m < landmarks.Size(); ++m) {
    const int index = landmarks.landmarks[m].openpose_index;
    if (index < 0 || index >= static_cast<int>(keypoints.size())) continue;
    detections[m] = keypoints[index];
    if (degenerate && std::binary_search(bad.begin(), bad.end(), index)) degenerate->push_back(m);
  }
  return detections;
}

bool Sequence::HasGroundTruth() const {
  return fs::is_directory(sequence_layout::GroundTruthDir(dir_));
}
std::string Sequence::GroundTruthMotionPath() const {
  return sequence_layout::GroundTruthMotionPath(dir_);
}
std::string Sequence::GroundTruthLandmarksPath() const {
  return sequence_layout::GroundTruthLandmarksPath(dir_);
}
std::string Sequence::GroundTruthDeformationPath() const {
  return sequence_layout::GroundTruthDeformationPath(dir_);
}
std::string Sequence::GroundTruthMeshesPath() const {
  return sequence_layout::GroundTruthMeshesPath(dir_);
}

Motion Sequence::ReadGroundTruthMotion(int expected_dofs) const {
  Motion motion = ReadSkeletoolMotion(GroundTruthMotionPath(), expected_dofs);
  motion.fps = info_.fps;
  return motion;
}
FramePoints Sequence::ReadGroundTruthLandmarks() const {
  return ReadFramePoints(GroundTruthLandmarksPath());
}
DeformationSequence Sequence::ReadGroundTruthDeformation(int expected_nodes) const {
  return ReadDeformation(GroundTruthDeformationPath(), expected_nodes);
}
MeshSequence Sequence::ReadGroundTruthMeshes(int expected_vertices) const {
  return ReadSkeletoolMeshes(GroundTruthMeshesPath(), expected_vertices);
}

std::string PathForSequence(const std::string& dir, const std::string& path) {
  if (path.empty()) return path;
  const fs::path target = fs::absolute(path).lexically_normal();
  const fs::path base = fs::absolute(dir).lexically_normal();
  const auto first = [](const fs::path& p) {
    auto it = p.begin();
    if (it != p.end() && p.has_root_directory()) ++it;
    return it == p.end() ? fs::path() : *it;
  };
  if (first(target).empty() || first(target) != first(base)) return target.string();
  return target.lexically_relative(base).string();
}

void CreateSequenceLayout(const std::string& dir, const SequenceInfo& original, const Rig& rig,
                          bool with_ground_truth) {
  const std::string info_path = sequence_layout::InfoPath(dir);
  SequenceInfo info = original;
  for (std::string* path : {&info.character, &info.landmarks, &info.graph}) {
    if (fs::path(*path).is_absolute()) *path = PathForSequence(dir, *path);
  }
  Validate(info_path, info);
  Rig ordered;
  for (const std::string& name : info.cameras) {
    const int index = rig.Find(name);
    if (index < 0)
      throw Error(info_path + ": cannot write the sequence: camera '" + name +
                  "' is not in the rig");
    ordered.cameras.push_back(rig.cameras[index]);
  }
  std::error_code error;
  const auto make_dir = [&](const std::string& path) {
    fs::create_directories(path, error);
    if (error) throw Error(path + ": cannot create the folder (" + error.message() + ")");
  };
  make_dir(dir);
  for (const char* folder : {"images", "masks", "keypoints"})
    for (const std::string& camera : info.cameras) make_dir(Join(dir, folder) + "/" + camera);
  if (with_ground_truth) make_dir(sequence_layout::GroundTruthDir(dir));
  WriteSkeletoolCalibration(sequence_layout::CalibrationPath(dir), ordered);
  WriteSequenceInfo(info_path, info);
}

}  // namespace deepcap
