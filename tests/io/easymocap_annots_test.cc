#include "io/easymocap_annots.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

std::string Annots(int rows, const std::string& extra_row = "") {
  std::string keypoints;
  for (int k = 0; k < rows; ++k)
    keypoints += (k ? ", " : "") + std::string("[") + std::to_string(k) + ".5, 2, 0.75]";
  if (!extra_row.empty()) keypoints += ", " + extra_row;
  return R"({"filename": "images/01/000000.jpg", "height": 720, "width": 1280, "annots": [
    {"personID": 3, "bbox": [0, 0, 10, 10, 0.9], "keypoints": [)" +
         keypoints + "]}]}";
}

TEST(EasyMocapAnnots, ReadsBody25AndPersonId) {
  const std::vector<PersonKeypoints> people = ParseEasyMocapAnnots("a.json", Annots(25));
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].person_id, 3);
  ASSERT_EQ(people[0].keypoints.size(), 25u);
  EXPECT_EQ(people[0].keypoints[24], Eigen::Vector3d(24.5, 2, 0.75));
  // A whole-body list keeps its body part.
  EXPECT_EQ(ParseEasyMocapAnnots("a.json", Annots(67))[0].keypoints.size(), 25u);
  EXPECT_TRUE(ParseEasyMocapAnnots("a.json", R"({"annots": []})").empty());
}

TEST(EasyMocapAnnots, BadInputIsNamed) {
  const auto error_of = [](const std::string& text) {
    try {
      ParseEasyMocapAnnots("a.json", text);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(Annots(24)),
              HasSubstr("a.json: expected annots[0].keypoints with at least"));
  EXPECT_THAT(error_of(R"({"people": []})"), HasSubstr("a.json: expected an object with an"));
  EXPECT_THAT(error_of(R"({"annots": [)"), HasSubstr("a.json"));
  std::string bad = Annots(25);
  bad.replace(bad.find("[3.5, 2, 0.75]"), 14, "[3.5, \"x\", 1]");
  EXPECT_THAT(error_of(bad), HasSubstr("annots[0].keypoints[3] as [x, y, c]"));
  std::string id = Annots(25);
  id.replace(id.find("\"personID\": 3"), 13, "\"personID\": \"a\"");
  EXPECT_THAT(error_of(id), HasSubstr("annots[0].personID as an integer"));
}

}  // namespace
}  // namespace deepcap
