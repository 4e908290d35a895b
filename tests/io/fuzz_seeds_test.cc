// The fuzzers' checked-in seeds (tests/fuzz/corpus/<target>/) are valid inputs of their readers,
// so each fuzz run starts from the reader's accepting paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "core/text_file.h"
#include "fuzz/fuzz_input.h"
#include "io/bvh.h"
#include "io/deformation_io.h"
#include "io/easymocap_annots.h"
#include "io/graph_io.h"
#include "io/landmarks_io.h"
#include "io/mesh_io.h"
#include "io/opencv_cameras.h"
#include "io/openpose.h"
#include "io/points_json.h"
#include "io/retarget.h"
#include "io/sequence.h"
#include "io/skeletool_calibration.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "io/skeletool_skeleton.h"
#include "io/skeletool_skin.h"
#include "io/x_text_check.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

// The camera fuzzer's input: intri.yml, a line "===", extri.yml (no line: both are the input).
std::pair<std::string, std::string> CameraFilesOf(const std::string& path) {
  const std::string input = ReadFileToString(path);
  const size_t split = input.find("\n===\n");
  const std::string dir = testing::TempDir("fuzz_seed_cameras");
  std::ofstream(dir + "/intri.yml")
      << (split == std::string::npos ? input : input.substr(0, split));
  std::ofstream(dir + "/extri.yml")
      << (split == std::string::npos ? input : input.substr(split + 5));
  return {dir + "/intri.yml", dir + "/extri.yml"};
}

void ReadCameraPair(const std::string& path) {
  const auto [intri, extri] = CameraFilesOf(path);
  EXPECT_GT(ReadOpenCvCameras(intri, extri).Size(), 0);
}

TEST(FuzzSeeds, EverySeedIsAcceptedByItsReader) {
  using Reader = std::function<void(const std::string& path)>;
  const auto text = [](const std::string& path) { return ReadFileToString(path); };
  const std::map<std::string, Reader> readers = {
      {"skeletool_calibration", [&](auto p) { ParseSkeletoolCalibration(p, text(p)); }},
      {"skeletool_skeleton", [&](auto p) { ParseSkeletoolSkeleton(p, text(p)); }},
      {"skeletool_motion", [&](auto p) { ParseSkeletoolMotion(p, text(p)); }},
      {"skeletool_skin", [&](auto p) { ParseSkeletoolSkin(p, text(p), fuzz::SmallSkeleton()); }},
      {"skeletool_meshes", [&](auto p) { ParseSkeletoolMeshes(p, text(p)); }},
      {"deformation", [&](auto p) { ParseDeformation(p, text(p)); }},
      {"graph", [&](auto p) { ParseEmbeddedGraph(p, text(p)); }},
      {"landmarks", [&](auto p) { ParseLandmarks(p, text(p), fuzz::SmallSkeleton()); }},
      {"openpose", [&](auto p) { ParseOpenPoseJson(p, text(p)); }},
      {"easymocap_annots", [&](auto p) { ParseEasyMocapAnnots(p, text(p)); }},
      {"points_json", [&](auto p) { ParseFramePoints(p, text(p)); }},
      {"sequence_info", [&](auto p) { ParseSequenceInfo(p, text(p)); }},
      {"bvh", [](auto p) { ReadBvh(p); }},
      {"obj", [](auto p) { ReadObj(p); }},
      {"ply", [](auto p) { ReadPly(p); }},
      {"off", [](auto p) { ReadOff(p); }},
      {"x_text", [&](auto p) { CheckXText(p, text(p)); }},
      {"retarget_map", [](auto p) { ReadRetargetMap(p); }},
      {"opencv_cameras", [](auto p) { ReadCameraPair(p); }},
  };
  const fs::path corpus = testing::SourcePath("tests/fuzz/corpus");
  int seeds = 0;
  for (const fs::directory_entry& dir : fs::directory_iterator(corpus)) {
    const std::string target = dir.path().filename();
    ASSERT_EQ(readers.count(target), 1u) << "no reader for corpus " << target;
    EXPECT_TRUE(fs::exists(testing::SourcePath("tests/fuzz/" + target + "_fuzzer.cc"))) << target;
    for (const fs::directory_entry& seed : fs::directory_iterator(dir.path())) {
      SCOPED_TRACE(seed.path().string());
      EXPECT_NO_THROW(readers.at(target)(seed.path().string()));
      ++seeds;
    }
  }
  EXPECT_GE(seeds, 22);
}

// Inputs the fuzzers found (tests/fuzz/regressions/<target>/): each is now a one-line Error
// (under the fuzz build's sanitizers, without a report).
TEST(FuzzSeeds, FindingsAreErrors) {
  const fs::path regressions = testing::SourcePath("tests/fuzz/regressions");
  int findings = 0;
  for (const fs::directory_entry& input : fs::directory_iterator(regressions / "opencv_cameras")) {
    SCOPED_TRACE(input.path().string());
    const auto [intri, extri] = CameraFilesOf(input.path().string());
    EXPECT_THROW(ReadOpenCvCameras(intri, extri), Error);
    ++findings;
  }
  for (const fs::directory_entry& input : fs::directory_iterator(regressions / "ply")) {
    SCOPED_TRACE(input.path().string());
    EXPECT_THROW(ReadPly(input.path().string()), Error);
    ++findings;
  }
  EXPECT_GE(findings, 5);
}

}  // namespace
}  // namespace deepcap
