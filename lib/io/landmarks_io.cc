#include "io/landmarks_io.h"

#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"
#include "model/kinematics.h"

namespace deepcap {

namespace {

Eigen::Vector3d ReadVector3(const nlohmann::json& o, const std::string& where, const char* key) {
  if (!o.is_array() || o.size() != 3 || !o[0].is_number() || !o[1].is_number() || !o[2].is_number())
    throw Error(where + ": expected \"" + key + "\": [x, y, z]");
  return Eigen::Vector3d(o[0].get<double>(), o[1].get<double>(), o[2].get<double>());
}

}  // namespace

LandmarkSet ParseLandmarks(const std::string& name, const std::string& contents,
                           const Skeleton& skeleton, const Eigen::VectorXd* rest_dofs) try {
  std::vector<RigidTransformd> rest_pose;
  if (rest_dofs) ComputeWorldFromJoint(skeleton, rest_dofs->data(), &rest_pose);
  const nlohmann::json json = ParseJson(name, contents);
  if (!json.is_object() || !json.contains("landmarks") || !json["landmarks"].is_array())
    throw Error(name + ": expected an object with a \"landmarks\" array");
  LandmarkSet set;
  int index = 0;
  for (const nlohmann::json& entry : json["landmarks"]) {
    const std::string where = name + ": landmark " + std::to_string(index++);
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string())
      throw Error(where + ": expected an object with a \"name\"");
    Landmark landmark;
    landmark.name = entry["name"].get<std::string>();
    // Names from the file go into messages bounded and printable.
    const std::string shown = PrintableExcerpt(landmark.name);
    if (set.Find(landmark.name) >= 0) throw Error(where + ": duplicate name '" + shown + "'");
    if (entry.contains("marker")) {
      const std::string marker = entry["marker"].get<std::string>();
      landmark.marker = skeleton.FindMarker(marker);
      if (landmark.marker < 0)
        throw Error(where + " (" + shown + "): unknown marker '" + PrintableExcerpt(marker) + "'");
      landmark.joint = skeleton.markers[landmark.marker].joint;
    } else if (entry.contains("joint")) {
      const std::string joint = entry["joint"].get<std::string>();
      landmark.joint = skeleton.FindJoint(joint);
      if (landmark.joint < 0)
        throw Error(where + " (" + shown + "): unknown joint '" + PrintableExcerpt(joint) + "'");
    } else {
      throw Error(where + " (" + shown + "): expected \"joint\" or \"marker\"");
    }
    const std::string what = where + " (" + shown + ")";
    if (entry.contains("offset")) landmark.offset = ReadVector3(entry["offset"], what, "offset");
    if (entry.contains("rest_position")) {
      if (!rest_dofs) throw Error(what + ": \"rest_position\" needs the character's rest pose");
      const Eigen::Vector3d world = ReadVector3(entry["rest_position"], what, "rest_position");
      Eigen::Vector3d local = rest_pose[landmark.joint].Inverse() * world;
      if (landmark.marker >= 0) local -= skeleton.markers[landmark.marker].offset;
      landmark.offset = local;
    }
    if (entry.contains("openpose") && !entry["openpose"].is_null()) {
      if (!entry["openpose"].is_number_integer())
        throw Error(what + ": expected \"openpose\": BODY_25 index or null");
      landmark.openpose_index = entry["openpose"].get<int>();
      if (landmark.openpose_index < 0 || landmark.openpose_index >= 25)
        throw Error(what + ": openpose index out of [0, 24]");
    }
    landmark.in_eval14 = entry.value("eval14", false);
    set.landmarks.push_back(landmark);
  }
  return set;
} catch (const nlohmann::json::exception& e) {
  ThrowJsonValueError(name, e);
}

LandmarkSet ReadLandmarks(const std::string& path, const Skeleton& skeleton,
                          const Eigen::VectorXd* rest_dofs) {
  return ParseLandmarks(path, ReadFileToString(path), skeleton, rest_dofs);
}

void WriteLandmarks(const std::string& path, const LandmarkSet& set, const Skeleton& skeleton) {
  nlohmann::json list = nlohmann::json::array();
  for (const Landmark& landmark : set.landmarks) {
    nlohmann::json entry;
    entry["name"] = landmark.name;
    Eigen::Vector3d offset = landmark.offset;
    if (landmark.marker >= 0) {
      entry["marker"] = skeleton.markers[landmark.marker].name;
    } else {
      entry["joint"] = skeleton.joints[landmark.joint].name;
    }
    entry["offset"] = {offset[0], offset[1], offset[2]};
    entry["openpose"] = landmark.openpose_index >= 0 ? nlohmann::json(landmark.openpose_index)
                                                     : nlohmann::json(nullptr);
    entry["eval14"] = landmark.in_eval14;
    list.push_back(entry);
  }
  WriteJsonFile(path, nlohmann::json{{"landmarks", list}});
}

}  // namespace deepcap
