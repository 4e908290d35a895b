#include "io/openpose.h"

#include <cctype>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"

namespace deepcap {
namespace {

using nlohmann::json;

// OpenPose writes person_id as [-1]; older files and other tools write a plain number.
int ParsePersonId(const std::string& name, const json& value, const std::string& where) {
  const json* id = &value;
  if (value.is_array()) {
    if (value.empty()) return -1;
    id = &value[0];
  }
  if (!id->is_number_integer())
    ThrowFileError(name, 0, where + " as an integer or [integer]", DescribeJson(value));
  return id->get<int>();
}

// The text with the bare words that writers emit for non-finite numbers (NaN, Infinity, nan,
// inf, with a sign) replaced by null, which JSON can parse; strings and line breaks are kept, so
// error positions stay right. A word outside strings is a run of letters, digits and + - . ( ).
std::string NonFiniteWordsAsNull(const std::string& contents) {
  std::string out;
  out.reserve(contents.size());
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < contents.size();) {
    const char ch = contents[i];
    if (in_string) {
      in_string = escaped || ch != '"';
      escaped = !escaped && ch == '\\';
      out += ch;
      ++i;
      continue;
    }
    if (ch == '"') in_string = true;
    const auto in_word = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.' ||
             c == '(' || c == ')';
    };
    if (!in_word(ch)) {
      out += ch;
      ++i;
      continue;
    }
    size_t end = i;
    while (end < contents.size() && in_word(contents[end])) ++end;
    std::string word = contents.substr(i, end - i);
    std::string bare = word[0] == '-' || word[0] == '+' ? word.substr(1) : word;
    for (char& c : bare) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool non_finite = bare == "nan" || bare == "inf" || bare == "infinity" ||
                            bare.rfind("nan(", 0) == 0;  // MSVC's -nan(ind)
    out += non_finite ? std::string("null") : word;
    i = end;
  }
  return out;
}

}  // namespace

std::vector<PersonKeypoints> ParseOpenPoseJson(const std::string& name,
                                               const std::string& contents) try {
  const json root = ParseJson(name, NonFiniteWordsAsNull(contents));
  if (!root.is_object() || !root.contains("people") || !root["people"].is_array())
    ThrowFileError(name, 0, "an object with a \"people\" array");
  std::vector<PersonKeypoints> people;
  const json& list = root["people"];
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "people[" + std::to_string(i) + "]";
    const json& entry = list[i];
    if (!entry.is_object()) ThrowFileError(name, 0, where + " as an object", DescribeJson(entry));
    PersonKeypoints person;
    if (entry.contains("person_id"))
      person.person_id = ParsePersonId(name, entry["person_id"], where + ".person_id");
    const std::string key = where + ".pose_keypoints_2d";
    if (!entry.contains("pose_keypoints_2d")) ThrowFileError(name, 0, key);
    const json& flat = entry["pose_keypoints_2d"];
    if (!flat.is_array() || flat.size() != 3 * kBody25Count) {
      ThrowFileError(
          name, 0, key + " with " + std::to_string(3 * kBody25Count) + " numbers",
          flat.is_array() ? std::to_string(flat.size()) + " values" : DescribeJson(flat));
    }
    person.keypoints.resize(kBody25Count);
    for (int k = 0; k < 3 * kBody25Count; ++k) {
      if (flat[k].is_null()) {  // a non-finite value (NonFiniteWordsAsNull)
        person.keypoints[k / 3][k % 3] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (!flat[k].is_number())
        ThrowFileError(name, 0, key + "[" + std::to_string(k) + "] as a number",
                       DescribeJson(flat[k]));
      person.keypoints[k / 3][k % 3] = flat[k].get<double>();
    }
    for (int k = 0; k < kBody25Count; ++k) {
      // Degenerate detector output counts as no detection (see the header), so fits go on.
      Eigen::Vector3d& keypoint = person.keypoints[k];
      if (!(std::abs(keypoint[0]) <= kMaxKeypointPixels &&
            std::abs(keypoint[1]) <= kMaxKeypointPixels)) {
        keypoint = Eigen::Vector3d::Zero();
        person.degenerate.push_back(k);
      } else if (!(keypoint[2] >= 0) || !std::isfinite(keypoint[2])) {
        keypoint[2] = 0;
        person.degenerate.push_back(k);
      }
    }
    people.push_back(std::move(person));
  }
  return people;
} catch (const nlohmann::json::exception& e) {
  ThrowJsonValueError(name, e);
}

std::vector<PersonKeypoints> ReadOpenPoseJson(const std::string& path) {
  return ParseOpenPoseJson(path, ReadFileToString(path));
}

void WriteOpenPoseJson(const std::string& path, const std::vector<PersonKeypoints>& people) {
  // OpenPose 1.3 layout; nlohmann writes doubles with round-trip precision.
  json list = json::array();
  for (size_t i = 0; i < people.size(); ++i) {
    const PersonKeypoints& person = people[i];
    if (person.keypoints.size() != kBody25Count) {
      throw Error(path + ": cannot write people[" + std::to_string(i) + "]: expected " +
                  std::to_string(kBody25Count) + " keypoints, found " +
                  std::to_string(person.keypoints.size()));
    }
    json flat = json::array();
    for (const Eigen::Vector3d& k : person.keypoints) {
      flat.push_back(k[0]);
      flat.push_back(k[1]);
      flat.push_back(k[2]);
    }
    json entry;
    entry["person_id"] = json::array({person.person_id});
    entry["pose_keypoints_2d"] = flat;
    for (const char* empty : {"face_keypoints_2d", "hand_left_keypoints_2d",
                              "hand_right_keypoints_2d", "pose_keypoints_3d", "face_keypoints_3d",
                              "hand_left_keypoints_3d", "hand_right_keypoints_3d"})
      entry[empty] = json::array();
    list.push_back(entry);
  }
  json root;
  root["version"] = 1.3;
  root["people"] = list;
  WriteJsonFile(path, root, -1);
}

int SelectPerson(const std::vector<PersonKeypoints>& people, int person_id) {
  if (person_id >= 0) {
    // An explicit id never falls back to someone else: tracking would silently switch people.
    for (size_t i = 0; i < people.size(); ++i)
      if (people[i].person_id == person_id) return static_cast<int>(i);
    return -1;
  }
  int best = -1;
  double best_area = -1.0;
  for (size_t i = 0; i < people.size(); ++i) {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    bool any = false;
    for (const Eigen::Vector3d& k : people[i].keypoints) {
      if (!(k[2] > 0)) continue;
      any = true;
      lo = lo.cwiseMin(k.head<2>());
      hi = hi.cwiseMax(k.head<2>());
    }
    if (!any) continue;
    const double area = (hi - lo).prod();
    if (area > best_area) {
      best_area = area;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace deepcap
