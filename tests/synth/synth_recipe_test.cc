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
  EXPECT_TRUE(ddc.pose_augmentation.empty());
  const SynthRecipe bcn = ReadSynthRecipe(testing::SourcePath("datasets/cmu_bcn_studio.json"));
  EXPECT_THAT(bcn.motions.at("train"), HasSubstr("01_01.bvh"));
  EXPECT_THAT(bcn.motions.at("test"), HasSubstr("01_03.bvh"));
  EXPECT_EQ(bcn.retarget_map, "");  // picked from each BVH's joint names
  EXPECT_EQ(bcn.keypoint_noise_px, 3.0);
  EXPECT_EQ(bcn.keypoint_swap_rate, 0.01);
}

TEST(SynthRecipe, PoseAugmentationPerSplit) {
  const std::string path = testing::TempDir("synth_recipe_augmentation") + "/r.json";
  std::ofstream(path) << R"({"character": "c", "splits": {
      "train": {"motion": "m", "pose_augmentation": {"copies": 2, "amplitude": 0.5,
                                                     "max_frequency_hz": 0.3}},
      "test": {"motion": "m"}}})";
  const SynthRecipe r = ReadSynthRecipe(path);
  ASSERT_EQ(r.pose_augmentation.size(), 1u);
  const PoseAugmentationOptions& a = r.pose_augmentation.at("train");
  EXPECT_EQ(a.copies, 2);
  EXPECT_EQ(a.amplitude, 0.5);
  EXPECT_EQ(a.min_frequency_hz, PoseAugmentationOptions().min_frequency_hz);
  EXPECT_EQ(a.max_frequency_hz, 0.3);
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
  EXPECT_THAT(ErrorOf(R"({"character": "c", "splits": {"t": {"motion": "m",
                        "pose_augmentation": {"copies": -1}}}})"),
              HasSubstr("split 't': \"pose_augmentation\": expected copies >= 0"));
  EXPECT_THAT(ErrorOf(R"({"character": "c", "splits": {"t": {"motion": "m",
                        "pose_augmentation": {"amplitude": "x"}}}})"),
              HasSubstr("\"amplitude\": expected a number"));
}

}  // namespace
}  // namespace deepcap
