#include "synth/synthesizer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/character_io.h"
#include "io/deformation_io.h"
#include "io/openpose.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "model/skeleton.h"
#include "render/rasterizer.h"
#include "small_ddc_recipe.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Synthesizer, KeypointsAreProjectionsAndMasksAreTheGroundTruthMesh) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const std::string dir = testing::TempDir("synth_exact");
  SynthOptions options;
  options.recipe = testing::WriteSmallDdcRecipe(dir);
  options.out = dir + "/seq";
  const SynthStats stats = RunSynth(options, nullptr);
  EXPECT_EQ(stats.frames, 4);
  EXPECT_EQ(stats.camera_frames, 12);

  const Sequence sequence = Sequence::Open(options.out);
  const Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  const FramePoints gt = ReadFramePoints(options.out + "/gt/landmarks3d.json");
  const MeshSequence meshes =
      ReadSkeletoolMeshes(options.out + "/gt/meshes.meshes", character.mesh.NumVertices());
  ASSERT_EQ(meshes.frames.size(), 4u);
  Rasterizer rasterizer;
  int detected = 0;
  for (int c = 0; c < sequence.rig().Size(); ++c) {
    const Camera& camera = sequence.rig().cameras[c];
    for (size_t i = 0; i < meshes.frame_ids.size(); ++i) {
      const int frame = meshes.frame_ids[i];
      // Mask = the rasterised ground-truth mesh, pixel for pixel.
      std::vector<Eigen::Vector2d> projected;
      ProjectPoints(camera, meshes.frames[i], &projected);
      cv::Mat coverage;
      rasterizer.RenderCoverage(camera, character.mesh.faces, projected, &coverage);
      const cv::Mat mask = sequence.ReadMask(c, frame);
      EXPECT_EQ(cv::countNonZero(mask != coverage), 0) << camera.name << " frame " << frame;
      // Detections = projections of the ground-truth landmarks (or missing when occluded).
      const std::vector<Eigen::Vector3d> keypoints =
          sequence.ReadLandmarkDetections(c, frame, character.landmarks);
      for (const auto& [name, position] : gt.at(frame)) {
        const int m = character.landmarks.Find(name);
        if (character.landmarks.landmarks[m].openpose_index < 0 || keypoints[m][2] == 0) continue;
        const Eigen::Vector2d p = camera.Project(position);
        EXPECT_LT((keypoints[m].head<2>() - p).norm(), 1e-6) << name;
        ++detected;
      }
    }
  }
  // Landmarks behind the body are missing (depth test); from any view most are visible.
  const int detectable = 3 * 4 * 19;
  EXPECT_GT(detected, detectable * 6 / 10) << detected << " of " << detectable;
  EXPECT_LT(detected, detectable);
}

TEST(Synthesizer, ResumedRunEqualsAnUninterruptedOne) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const std::string dir = testing::TempDir("synth_resume");
  SynthOptions options;
  options.recipe = testing::WriteSmallDdcRecipe(dir, 3.0, 0.02, 0.01);
  options.out = dir + "/whole";
  RunSynth(options, nullptr);
  options.out = dir + "/resumed";
  options.stop_after_frames = 1;
  const SynthStats first = RunSynth(options, nullptr);
  EXPECT_EQ(first.frames_rendered, 1);
  options.stop_after_frames = -1;
  const SynthStats second = RunSynth(options, nullptr);
  EXPECT_EQ(second.frames_skipped, 1);
  EXPECT_EQ(second.frames_rendered, 3);
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir + "/whole")) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), dir + "/whole");
    const std::string other = (fs::path(dir + "/resumed") / relative).string();
    ASSERT_TRUE(fs::exists(other)) << relative;
    EXPECT_EQ(ReadAll(entry.path()), ReadAll(other)) << relative;
    ++compared;
  }
  EXPECT_GT(compared, 3 * 4 * 3);
}

// Augmented copies of the poses are frames of their own (copy c of index i is c * N + i), with
// the original's root and a simulation that starts again at rest, so the copy's first frame
// carries no secondary motion from the original's last.
TEST(Synthesizer, PoseCopiesAreFramesOfTheirOwnWithTheOriginalRoot) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const std::string dir = testing::TempDir("synth_pose_copies");
  SynthOptions options;
  options.recipe = testing::WriteSmallDdcRecipe(dir);
  options.cameras = 1;
  options.frames = "0:400:200";
  options.pose_copies = 1;
  options.out = dir + "/seq";
  EXPECT_EQ(RunSynth(options, nullptr).frames, 4);
  const Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  const Motion source = ReadSkeletoolMotion(testing::DdcPath("skeletoolToGTPose/poseAngles.motion"),
                                            character.skeleton.NumDofs());
  const int n = source.NumFrames();
  const Motion gt = ReadSkeletoolMotion(options.out + "/gt/motion.motion");
  ASSERT_EQ(gt.frame_ids, (std::vector<int>{0, 200, n, n + 200}));
  EXPECT_EQ(Sequence::Open(options.out).info().frames, gt.frame_ids);
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd& original = source.frames[200 * i];
    EXPECT_TRUE(gt.frames[i].isApprox(original, 1e-5));
    EXPECT_GT((gt.frames[2 + i] - original).norm(), 0.05);
    for (int d : RootChainDofs(character.skeleton))
      EXPECT_NEAR(gt.frames[2 + i][d], original[d], 1e-5) << d;
  }
  const DeformationSequence deformation = ReadDeformation(options.out + "/gt/deformation.json");
  EXPECT_EQ(deformation.frames.at(0).translation.norm(), 0);  // at rest on the first frame
  EXPECT_EQ(deformation.frames.at(n).translation.norm(), 0);
  EXPECT_GT(deformation.frames.at(n + 200).translation.norm(), 0);
}

TEST(Synthesizer, DefaultSecondaryMotionCostsTheSkinnedSurfaceThreeIouPoints) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const std::string dir = testing::TempDir("synth_iou");
  SynthOptions options;
  options.recipe = testing::SourcePath("datasets/ddc_studio.json");
  options.frames = "850:851";
  options.out = dir + "/seq";
  const SynthStats stats = RunSynth(options, nullptr);
  EXPECT_GE(stats.skinned_iou_loss_percent, 3.0);
}

// The green-screen recipe: an uneven, noisy screen behind the person, a clean plate per camera,
// no green on the untextured character, spill only near its outline; and a BVH motion whose
// retargeting map comes from its joint names.
TEST(Synthesizer, GreenScreenWithCleanPlatesAndNoGreenOnThePerson) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("BVH/01_03.bvh"));
  const std::string dir = testing::TempDir("synth_green_screen");
  SynthOptions options;
  options.recipe = testing::SourcePath("datasets/cmu_bcn_greenscreen.json");
  options.frames = "100:102";
  options.cameras = 2;
  options.out = dir + "/seq";
  const SynthStats stats = RunSynth(options, nullptr);
  EXPECT_NE(stats.retarget_map.find("cmu_to_bcn_epileptic.json"), std::string::npos);
  const Sequence sequence = Sequence::Open(options.out);
  for (int c = 0; c < 2; ++c) {
    const cv::Mat plate = cv::imread(CleanPlatePath(options.out, sequence.rig().cameras[c].name));
    ASSERT_FALSE(plate.empty());
    const cv::Mat image = sequence.ReadImage(c, 101), mask = sequence.ReadMask(c, 101);
    cv::Mat outside = mask == 0, difference;
    cv::absdiff(image, plate, difference);
    // The plate is the screen the image shows, up to the noise of each (3 levels) and the JPEG.
    EXPECT_LT(cv::mean(difference, outside)[1], 5.0);
    cv::Scalar mean, spread;
    cv::meanStdDev(plate, mean, spread);
    EXPECT_GT(spread[1], 8.0);  // not a flat colour
    // Inside the person, 4 pixels or more from the outline (beyond most of the spill), no pixel
    // is as green as half the screen.
    cv::Mat inner;
    cv::erode(mask, inner, cv::Mat::ones(9, 9, CV_8U));
    int green = 0;
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        if (!inner.at<uchar>(y, x)) continue;
        const cv::Vec3b p = image.at<cv::Vec3b>(y, x), s = plate.at<cv::Vec3b>(y, x);
        green += (p[1] - std::max(p[0], p[2])) > 0.5 * (s[1] - std::max(s[0], s[2]));
      }
    }
    EXPECT_LT(green, 0.002 * cv::countNonZero(inner)) << c;
  }
}

}  // namespace
}  // namespace deepcap
