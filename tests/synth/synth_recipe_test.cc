#include "synth/synth_recipe.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text) {
  const std::string path = testing::TempDir("synth_recipe") + "/r.json";
  std::ofstream(path) << text;
  try {
    ReadSynthRecipe(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SynthRecipe, ShippedRecipesReadWithPathsResolvedBesideThem) {
  const SynthRecipe ddc = ReadSynthRecipe(testing::SourcePath("datasets/ddc_studio.json"));
  EXPECT_EQ(ddc.name, "ddc_studio");
  EXPECT_EQ(ddc.cameras, 14);
  EXPECT_THAT(ddc.character, HasSubstr("shared/data/ddc/ddc.character"));
  EXPECT_EQ(ddc.frames.at("train"), "0:800");
  EXPECT_EQ(ddc.frames.at("test"), "800:1000");
  const SynthRecipe bcn = ReadSynthRecipe(testing::SourcePath("datasets/cmu_bcn_studio.json"));
  EXPECT_THAT(bcn.motions.at("train"), HasSubstr("01_01.bvh"));
  EXPECT_THAT(bcn.motions.at("test"), HasSubstr("01_03.bvh"));
  EXPECT_EQ(bcn.retarget_map, "");  // picked from each BVH's joint names
  EXPECT_EQ(bcn.keypoint_noise_px, 3.0);
  EXPECT_EQ(bcn.keypoint_swap_rate, 0.01);
}

TEST(SynthRecipe, BadRecipesNameTheProblem) {
  EXPECT_THAT(ErrorOf("{"), HasSubstr("expected valid JSON"));
  EXPECT_THAT(ErrorOf(R"({"splits": {"test": {"motion": "m.motion"}}})"),
              HasSubstr("\"character\""));
  EXPECT_THAT(ErrorOf(R"({"character": "c.character"})"), HasSubstr("\"splits\""));
  EXPECT_THAT(ErrorOf(R"({"character": "c", "splits": {"test": {"frames": "0:2"}}})"),
              HasSubstr("split 'test'"));
  EXPECT_THAT(ErrorOf(R"({"character": "c", "splits": {"t": {"motion": "m"}}, "seed": "x"})"),
              HasSubstr("\"seed\": expected a number"));
  EXPECT_THAT(
      ErrorOf(R"({"character": "c", "splits": {"t": {"motion": "m"}}, "rig": {"cameras": 0}})"),
      HasSubstr("at least 1"));
}

}  // namespace
}  // namespace deepcap
