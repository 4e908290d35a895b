#include "io/easymocap_annots.h"

#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"

namespace deepcap {

std::vector<PersonKeypoints> ParseEasyMocapAnnots(const std::string& name,
                                                  const std::string& contents) {
  using nlohmann::json;
  const json root = ParseJson(name, contents);
  if (!root.is_object() || !root.contains("annots") || !root["annots"].is_array())
    ThrowFileError(name, 0, "an object with an \"annots\" array");
  std::vector<PersonKeypoints> people;
  const json& list = root["annots"];
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "annots[" + std::to_string(i) + "]";
    const json& entry = list[i];
    if (!entry.is_object()) ThrowFileError(name, 0, where + " as an object");
    PersonKeypoints person;
    if (entry.contains("personID")) {
      if (!entry["personID"].is_number_integer())
        ThrowFileError(name, 0, where + ".personID as an integer");
      person.person_id = entry["personID"].get<int>();
    }
    const std::string key = where + ".keypoints";
    if (!entry.contains("keypoints") || !entry["keypoints"].is_array() ||
        entry["keypoints"].size() < kBody25Count) {
      ThrowFileError(name, 0, key + " with at least 25 rows [x, y, c]");
    }
    const json& rows = entry["keypoints"];
    person.keypoints.resize(kBody25Count);
    for (int k = 0; k < kBody25Count; ++k) {
      const json& row = rows[k];
      if (!row.is_array() || row.size() != 3 || !row[0].is_number() || !row[1].is_number() ||
          !row[2].is_number()) {
        ThrowFileError(name, 0, key + "[" + std::to_string(k) + "] as [x, y, c]");
      }
      for (int c = 0; c < 3; ++c) person.keypoints[k][c] = row[c].get<double>();
    }
    people.push_back(std::move(person));
  }
  return people;
}

std::vector<PersonKeypoints> ReadEasyMocapAnnots(const std::string& path) {
  return ParseEasyMocapAnnots(path, ReadFileToString(path));
}

}  // namespace deepcap
