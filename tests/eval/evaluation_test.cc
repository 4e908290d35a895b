#include "eval/evaluation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "small_ddc_recipe.h"
#include "synth/synthesizer.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A small DDC sequence (3 cameras, frames 40..43) rendered once for all tests.
class EvaluationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(testing::DdcPath("ddc.character"))) return;
    dir_ = new std::string(testing::TempDir("eval_harness"));
    testing::SynthesizeSmallDdcSequence(*dir_, 3);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override { DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character")); }

  static std::string Sequence() { return *dir_ + "/seq"; }
  // A prediction folder holding the ground truth moved by `offset` (mm).
  static std::string GroundTruthPrediction(const std::string& name, const Eigen::Vector3d& offset,
                                           bool meshes = true) {
    const std::string out = *dir_ + "/" + name;
    fs::create_directories(out);
    FramePoints points = ReadFramePoints(Sequence() + "/gt/landmarks3d.json");
    for (auto& [frame, named] : points) {
      for (auto& [landmark, p] : named) p += offset;
    }
    WriteFramePoints(out + "/landmarks3d.json", points);
    if (meshes) {
      MeshSequence m = ReadSkeletoolMeshes(Sequence() + "/gt/meshes.meshes");
      for (auto& frame : m.frames) {
        for (auto& v : frame) v += offset;
      }
      WriteSkeletoolMeshes(out + "/meshes.meshes", m);
    }
    return out;
  }
  EvaluationOptions Options(const std::string& prediction) const {
    EvaluationOptions options;
    options.dataset = Sequence();
    options.prediction = prediction;
    options.pose_every = 1;
    options.surface_every = 2;
    return options;
  }

  static std::string* dir_;
};
std::string* EvaluationTest::dir_ = nullptr;

TEST_F(EvaluationTest, GroundTruthScoresPerfectly) {
  EvaluationOptions options = Options(GroundTruthPrediction("gt_pred", Eigen::Vector3d::Zero()));
  options.joints = JointSet::k17;
  const EvaluationReport report = RunEvaluation(options);
  EXPECT_EQ(report.pose_summary.frames, 4);
  EXPECT_NEAR(report.pose_summary.gle_mm, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(report.pose_summary.pck, 100.0);
  EXPECT_NEAR(report.pose_summary.auc, 100.0 * 30 / 31, 1e-9);  // nothing is below 0 mm
  EXPECT_NEAR(report.pose_summary.mpjpe_pa_mm, 0.0, 1e-6);
  ASSERT_TRUE(report.surface_summary.has_value());
  EXPECT_EQ(report.surface_summary->frames, 2);  // frames 40 and 42
  EXPECT_DOUBLE_EQ(report.surface_summary->amv_iou, 100.0);
  EXPECT_DOUBLE_EQ(report.surface_summary->rv_iou, 100.0);
  EXPECT_DOUBLE_EQ(report.surface_summary->sv_iou, 100.0);
  const nlohmann::json j = ReportToJson(report);
  EXPECT_EQ(j["joint_set"], 17);
  EXPECT_EQ(j["frames_pose"], 4);
  EXPECT_EQ(j["frames_surface"], 2);
  EXPECT_EQ(j["input_camera"], report.input_camera);
  EXPECT_FALSE(report.input_camera.empty());
  EXPECT_DOUBLE_EQ(j["PCK3D"].get<double>(), 100.0);
  // Jitter over frames 41 and 42 (both neighbours present): none against itself.
  ASSERT_TRUE(report.acceleration.has_value());
  EXPECT_EQ(j["frames_accel"], 2);
  EXPECT_NEAR(j["accel_error_mm"].get<double>(), 0.0, 1e-9);
  EXPECT_GT(j["accel_gt_mm"].get<double>(), 0.0);
  // The vertex error over all four frames with true meshes (not only the surface frames).
  ASSERT_TRUE(report.vertex_error.has_value());
  EXPECT_EQ(j["frames_vertex"], 4);
  EXPECT_NEAR(j["vertex_max_mm"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["hand_vertex_p95_mm"].get<double>(), 0.0, 1e-9);  // DDC has hand joints
  EXPECT_GT(report.vertex_error->hand_vertices, 0);

  const std::string csv = *dir_ + "/frames.csv", png = *dir_ + "/pck.png";
  WritePerFrameCsv(csv, report, {"a", "b", "c"});
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "frame,GLE_mm,PCK3D,AUC,MPJPE_PA_mm,AMVIoU,RVIoU,SVIoU,IoU_a,IoU_b,IoU_c");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 4);
  WritePckPlot(png, {report}, {"gt"});
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_THAT(FormatReportTable({report}, {"gt"}), HasSubstr("100.00"));
}

TEST_F(EvaluationTest, GlobalOffsetCountsOnlyInGleAndVertexError) {
  const EvaluationReport report =
      RunEvaluation(Options(GroundTruthPrediction("shifted", Eigen::Vector3d(30, 0, 40))));
  EXPECT_NEAR(report.pose_summary.gle_mm, 50.0, 1e-9);
  ASSERT_TRUE(report.vertex_error.has_value());  // no alignment: every vertex 50 mm off
  EXPECT_NEAR(report.vertex_error->mean_mm, 50.0, 1e-3);
  EXPECT_NEAR(report.vertex_error->median_mm, 50.0, 1e-3);
  EXPECT_NEAR(report.vertex_error->p95_mm, 50.0, 1e-3);
  EXPECT_NEAR(report.vertex_error->max_mm, 50.0, 1e-3);
  EXPECT_NEAR(report.vertex_error->hand_mean_mm, 50.0, 1e-3);
  EXPECT_DOUBLE_EQ(report.pose_summary.pck, 100.0);
  EXPECT_NEAR(report.pose_summary.mpjpe_pa_mm, 0.0, 1e-6);
  ASSERT_TRUE(report.surface_summary.has_value());
  EXPECT_DOUBLE_EQ(report.surface_summary->amv_iou, 100.0);  // the gt translation undoes it
  ASSERT_TRUE(report.acceleration.has_value());
  EXPECT_NEAR(report.acceleration->error_mm, 0.0, 1e-9);  // a constant offset has none
}

TEST_F(EvaluationTest, JitterCountsInTheAccelerationError) {
  // Frame 41 of the truth moved by 2 mm in z: a = +-2 and -4 mm/frame^2 at frames 41, 42.
  const std::string dir = GroundTruthPrediction("jittered", Eigen::Vector3d::Zero());
  MeshSequence m = ReadSkeletoolMeshes(dir + "/meshes.meshes");
  for (auto& v : m.frames[1]) v.z() += 2;
  WriteSkeletoolMeshes(dir + "/meshes.meshes", m);
  const EvaluationReport report = RunEvaluation(Options(dir));
  ASSERT_TRUE(report.acceleration.has_value());
  EXPECT_EQ(report.acceleration->frames, 2);
  EXPECT_NEAR(report.acceleration->error_mm, (4 + 2) / 2.0, 1e-6);
}

TEST_F(EvaluationTest, HandVerticesMovedCountInTheHandFigures) {
  // The character's hand vertices 10 mm off in z on every frame, the rest exact.
  const std::string dir = GroundTruthPrediction("hands_off", Eigen::Vector3d::Zero());
  const std::vector<int> hands =
      HandVertices(LoadCharacter(deepcap::Sequence::Open(Sequence()).CharacterPath()));
  ASSERT_FALSE(hands.empty());
  MeshSequence m = ReadSkeletoolMeshes(dir + "/meshes.meshes");
  for (auto& frame : m.frames) {
    for (int v : hands) frame[v].z() += 10;
  }
  WriteSkeletoolMeshes(dir + "/meshes.meshes", m);
  const EvaluationReport report = RunEvaluation(Options(dir));
  ASSERT_TRUE(report.vertex_error.has_value());
  const VertexErrorSummary& v = *report.vertex_error;
  EXPECT_EQ(v.hand_vertices, static_cast<int>(hands.size()));
  EXPECT_NEAR(v.hand_mean_mm, 10.0, 1e-3);
  EXPECT_NEAR(v.hand_p95_mm, 10.0, 1e-3);
  EXPECT_NEAR(v.max_mm, 10.0, 1e-3);
  EXPECT_NEAR(v.median_mm, 0.0, 1e-3);  // the hands are under 7 % of the vertices
  EXPECT_NEAR(v.mean_mm, 10.0 * hands.size() / v.vertices, 1e-3);
  const nlohmann::json j = ReportToJson(report);
  EXPECT_NEAR(j["hand_vertex_mean_mm"].get<double>(), 10.0, 1e-3);
  EXPECT_THAT(FormatReportTable({report}, {"hands"}), HasSubstr("V95(mm)"));
}

TEST_F(EvaluationTest, MeshFilesInAnotherVertexCountHaveNoVertexError) {
  // Per-frame .ply predictions of frames 40 and 42 (the surface frames): first the true meshes,
  // then with the last vertex and its faces dropped (another topology: no vertex order to trust).
  const std::string dir = GroundTruthPrediction("ply_pred", Eigen::Vector3d::Zero(), false);
  const Character character = LoadCharacter(deepcap::Sequence::Open(Sequence()).CharacterPath());
  const MeshSequence m = ReadSkeletoolMeshes(Sequence() + "/gt/meshes.meshes");
  auto write = [&](bool drop_last) {
    for (size_t i = 0; i < m.frame_ids.size(); ++i) {
      if (m.frame_ids[i] % 2 != 0) continue;
      Mesh mesh;
      mesh.vertices = m.frames[i];
      mesh.faces = character.mesh.faces;
      if (drop_last) {
        const int last = static_cast<int>(mesh.vertices.size()) - 1;
        mesh.vertices.pop_back();
        mesh.faces.erase(
            std::remove_if(mesh.faces.begin(), mesh.faces.end(),
                           [&](const Eigen::Vector3i& f) { return (f.array() == last).any(); }),
            mesh.faces.end());
      }
      char name[32];
      std::snprintf(name, sizeof(name), "/%06d.ply", m.frame_ids[i]);
      WritePly(dir + name, mesh);
    }
  };
  write(false);
  EvaluationReport report = RunEvaluation(Options(dir));
  ASSERT_TRUE(report.vertex_error.has_value());
  EXPECT_EQ(report.vertex_error->frames, 2);
  EXPECT_NEAR(report.vertex_error->max_mm, 0.0, 1e-3);
  write(true);
  report = RunEvaluation(Options(dir));
  ASSERT_TRUE(report.surface_summary.has_value());
  EXPECT_GT(report.surface_summary->amv_iou, 99.0);
  EXPECT_FALSE(report.vertex_error.has_value());
  EXPECT_TRUE(ReportToJson(report)["vertex_p95_mm"].is_null());
}

TEST_F(EvaluationTest, NoMeshesGiveNullSurfaceMetrics) {
  const EvaluationReport report =
      RunEvaluation(Options(GroundTruthPrediction("no_meshes", Eigen::Vector3d::Zero(), false)));
  EXPECT_FALSE(report.surface_summary.has_value());
  const nlohmann::json j = ReportToJson(report);
  EXPECT_TRUE(j["AMVIoU"].is_null());
  EXPECT_TRUE(j["RVIoU"].is_null());
  EXPECT_TRUE(j["SVIoU"].is_null());
  EXPECT_EQ(j["frames_surface"], 0);
  EXPECT_FALSE(report.vertex_error.has_value());
  for (const char* key : {"vertex_mean_mm", "vertex_median_mm", "vertex_p95_mm", "vertex_max_mm",
                          "hand_vertex_mean_mm", "hand_vertex_p95_mm"})
    EXPECT_TRUE(j[key].is_null()) << key;
  EXPECT_EQ(j["frames_vertex"], 0);
  EXPECT_DOUBLE_EQ(j["PCK3D"].get<double>(), 100.0);
}

TEST_F(EvaluationTest, MissingFrameIsNamed) {
  const std::string dir = GroundTruthPrediction("missing_frame", Eigen::Vector3d::Zero());
  FramePoints points = ReadFramePoints(dir + "/landmarks3d.json");
  points.erase(41);
  WriteFramePoints(dir + "/landmarks3d.json", points);
  try {
    RunEvaluation(Options(dir));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("landmarks3d.json"));
    EXPECT_THAT(e.what(), HasSubstr("frame 41"));
  }
}

TEST_F(EvaluationTest, MissingMeshFrameIsNamed) {
  const std::string dir = GroundTruthPrediction("missing_mesh", Eigen::Vector3d::Zero());
  MeshSequence m = ReadSkeletoolMeshes(dir + "/meshes.meshes");
  m.frame_ids.erase(m.frame_ids.begin() + 2);  // frame 42
  m.frames.erase(m.frames.begin() + 2);
  WriteSkeletoolMeshes(dir + "/meshes.meshes", m);
  try {
    RunEvaluation(Options(dir));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("meshes.meshes"));
    EXPECT_THAT(e.what(), HasSubstr("frame 42"));
  }
}

TEST_F(EvaluationTest, MissingAndNonFiniteLandmarksAreNamed) {
  const std::string dir = GroundTruthPrediction("bad_landmark", Eigen::Vector3d::Zero());
  FramePoints points = ReadFramePoints(dir + "/landmarks3d.json");
  auto& named = points.at(42);
  for (auto it = named.begin(); it != named.end(); ++it) {
    if (it->first == "l_elbow") {
      named.erase(it);
      break;
    }
  }
  WriteFramePoints(dir + "/landmarks3d.json", points);
  try {
    RunEvaluation(Options(dir));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 42"));
    EXPECT_THAT(e.what(), HasSubstr("l_elbow"));
  }
  // JSON has no NaN: a NaN written by a predictor arrives as null, which is named too.
  nlohmann::json json = nlohmann::json::parse(std::ifstream(Sequence() + "/gt/landmarks3d.json"));
  json["43"]["r_ankle"][1] = std::numeric_limits<double>::quiet_NaN();
  std::ofstream(dir + "/landmarks3d.json") << json.dump();
  try {
    RunEvaluation(Options(dir));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("43"));
    EXPECT_THAT(e.what(), HasSubstr("r_ankle"));
  }
}

// Issue 15: a predicted landmark of -1e308 (finite, but its squared error is not) made eval print
// "-" and write null metrics with exit 0; it must refuse, naming the file, frame and landmark.
TEST_F(EvaluationTest, AbsurdPredictedLandmarkIsRefusedByName) {
  const std::string dir = GroundTruthPrediction("absurd_landmark", Eigen::Vector3d::Zero());
  nlohmann::json json = nlohmann::json::parse(std::ifstream(dir + "/landmarks3d.json"));
  json["41"]["l_elbow"][0] = -1e308;
  std::ofstream(dir + "/landmarks3d.json") << json.dump();
  try {
    RunEvaluation(Options(dir));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + "/landmarks3d.json: frame 41, 'l_elbow': expected "
                                          "coordinates within +-1e7 mm, found '[-1e+308,"));
  }
}

TEST_F(EvaluationTest, UnknownInputCameraIsAnError) {
  EvaluationOptions options = Options(GroundTruthPrediction("cam", Eigen::Vector3d::Zero()));
  options.input_camera = "no_such_camera";
  EXPECT_THROW(RunEvaluation(options), Error);
}

}  // namespace
}  // namespace deepcap

namespace deepcap {
namespace {

TEST(FrameCoverage, SaysHowManyFramesAndHowToScoreAll) {
  EvaluationReport report;
  report.pose.resize(2);
  report.surface.resize(1);
  report.surface_summary = SurfaceSummary{};
  EvaluationOptions options;  // every 10th, every 100th
  EXPECT_EQ(DescribeFrameCoverage(report, options, 20),
            "eval: scored 2 of 20 frames for pose (every 10) and 1 for the surface (every 100); "
            "to score every frame pass --pose_every=1 --surface_every=1");
  options.pose_every = 1;
  options.surface_every = 1;
  report.pose.resize(20);
  report.surface.resize(20);
  EXPECT_EQ(DescribeFrameCoverage(report, options, 20),
            "eval: scored 20 of 20 frames for pose (every 1) and 20 for the surface (every 1)");
  report.vertex_error = VertexErrorSummary{};
  report.vertex_error->frames = 20;
  EXPECT_EQ(DescribeFrameCoverage(report, options, 20),
            "eval: scored 20 of 20 frames for pose (every 1) and 20 for the surface (every 1); the "
            "vertex error over 20 (every frame with predicted and true meshes)");
  report.vertex_error.reset();
  report.surface_summary.reset();
  EXPECT_EQ(DescribeFrameCoverage(report, options, 20),
            "eval: scored 20 of 20 frames for pose (every 1), none for the surface (the "
            "prediction has no meshes.meshes)");
}

}  // namespace
}  // namespace deepcap
