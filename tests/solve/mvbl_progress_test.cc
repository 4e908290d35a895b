#include "solve/mvbl_progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

MvblRequest TestRequest() {
  MvblRequest r;
  r.dataset = "seq";
  r.frames = {10, 20, 30};
  r.stages = "pose,deform";
  r.pose_iterations = 50;
  r.deformation_iterations = 6;
  r.refine_keypoint_weight = 10;
  r.keypoint_weight = r.silhouette_weight = r.keypoint_graph_weight = 1;
  r.arap_weight = 0.1;
  r.hand_iterations = 5;
  r.hand_prior_weight = 1000;
  r.pose_solver = "dense";
  r.deformation_solver = "cg";
  return r;
}

// Values that only survive a round trip when every digit is written.
MvblProgressFrame TestFrame(int frame) {
  MvblProgressFrame f;
  f.frame = frame;
  f.result.dofs = Eigen::Vector3d(0.1 * frame, -1.0 / 3.0, 1e-17);
  f.result.translation = Eigen::Vector3d(1.0 / 7.0, 2500.125, -3.0);
  f.result.node_euler = {0.2, -0.3, 1.0 / frame};
  f.result.node_translation = {4.0, 5.5, -6.0 / 11.0};
  f.report = {{"pose_iterations", frame}, {"cost_after", {{"keypoint", 0.1 + frame}}}};
  return f;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void ExpectSame(const MvblProgressFrame& a, const MvblProgressFrame& b) {
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.result.dofs, b.result.dofs);
  EXPECT_EQ(a.result.translation, b.result.translation);
  EXPECT_EQ(a.result.node_euler, b.result.node_euler);
  EXPECT_EQ(a.result.node_translation, b.result.node_translation);
  EXPECT_EQ(a.report, b.report);
}

TEST(MvblProgress, HeaderNamesTheRequest) {
  const nlohmann::json header = MvblProgressHeader(TestRequest());
  EXPECT_EQ(header["format"], "deepcap mvbl progress v1");
  EXPECT_TRUE(std::filesystem::path(header["dataset"].get<std::string>()).is_absolute());
  EXPECT_EQ(header["frames"], nlohmann::json({10, 20, 30}));
  EXPECT_EQ(header["weights"], nlohmann::json({1.0, 1.0, 0.1, 1.0, false}));
  MvblRequest other = TestRequest();
  other.stages = "pose";
  EXPECT_NE(MvblProgressHeader(other), header);
  // Every option that changes the fit tells requests apart.
  for (const auto& change : std::vector<std::function<void(MvblRequest*)>>{
           [](MvblRequest* r) { r->hand_iterations += 1; },
           [](MvblRequest* r) { r->hand_prior_weight *= 2; },
           [](MvblRequest* r) { r->hand_limit_weight = 1000; },
           [](MvblRequest* r) { r->pose_solver = "ceres"; },
           [](MvblRequest* r) { r->deformation_solver = "cholesky"; },
           [](MvblRequest* r) { r->init = "pred"; }}) {
    MvblRequest changed = TestRequest();
    change(&changed);
    EXPECT_NE(MvblProgressHeader(changed), header);
  }
  EXPECT_FALSE(header.contains("init"));  // only with --init
}

TEST(MvblProgress, RoundTripIsExact) {
  const std::string path = MvblProgressPath(testing::TempDir("mvbl_progress_round_trip"));
  const nlohmann::json header = MvblProgressHeader(TestRequest());
  EXPECT_TRUE(ReadMvblProgress(path, header).empty());  // no file yet
  {
    MvblProgressWriter writer(path, header, /*append=*/false);
    writer.Write(TestFrame(10));
  }
  {
    ASSERT_EQ(ReadMvblProgress(path, header).size(), 1u);
    MvblProgressWriter writer(path, header, /*append=*/true);
    writer.Write(TestFrame(20));
  }
  const std::vector<MvblProgressFrame> read = ReadMvblProgress(path, header);
  ASSERT_EQ(read.size(), 2u);
  ExpectSame(read[0], TestFrame(10));
  ExpectSame(read[1], TestFrame(20));

  MvblProgressWriter writer(path, header, /*append=*/true);
  writer.Remove();
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(MvblProgress, ATornLastLineIsDroppedAndTheFileRewritten) {
  const std::string path = MvblProgressPath(testing::TempDir("mvbl_progress_torn"));
  const nlohmann::json header = MvblProgressHeader(TestRequest());
  {
    MvblProgressWriter writer(path, header, false);
    writer.Write(TestFrame(10));
  }
  const std::string complete = ReadAll(path);
  std::ofstream(path, std::ios::app) << "{\"frame\": 20, \"dofs\": [0.1";  // killed mid-line
  const std::vector<MvblProgressFrame> read = ReadMvblProgress(path, header);
  ASSERT_EQ(read.size(), 1u);
  ExpectSame(read[0], TestFrame(10));
  EXPECT_EQ(ReadAll(path), complete);

  // A line for a frame the request does not expect next ends the progress there too.
  {
    MvblProgressWriter writer(path, header, true);
    writer.Write(TestFrame(30));
  }
  EXPECT_EQ(ReadMvblProgress(path, header).size(), 1u);
  EXPECT_EQ(ReadAll(path), complete);
}

TEST(MvblProgress, ACutHeaderIsNoProgress) {
  const std::string path = MvblProgressPath(testing::TempDir("mvbl_progress_cut_header"));
  const nlohmann::json header = MvblProgressHeader(TestRequest());
  std::ofstream(path) << header.dump().substr(0, 20);
  EXPECT_TRUE(ReadMvblProgress(path, header).empty());
}

// A full disk (RLIMIT_FSIZE in a forked child, SIGXFSZ ignored: writes past the limit fail with
// EFBIG): Write throws naming the file, and what was written whole is read back.
TEST(MvblProgress, AFullDiskIsAnErrorAndTheWholeLinesStay) {
  const std::string path = MvblProgressPath(testing::TempDir("mvbl_progress_full"));
  const nlohmann::json header = MvblProgressHeader(TestRequest());
  {
    MvblProgressWriter writer(path, header, false);
    writer.Write(TestFrame(10));
  }
  const rlim_t limit = std::filesystem::file_size(path) + 40;  // the next line does not fit
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit r = {limit, limit};
    setrlimit(RLIMIT_FSIZE, &r);
    try {
      MvblProgressWriter writer(path, header, true);
      writer.Write(TestFrame(20));
    } catch (const Error& e) {
      _exit(std::string(e.what()) == path + ": cannot write the progress file (File too large)"
                ? 0
                : 2);
    }
    _exit(1);
  }
  int status = -1;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(std::filesystem::file_size(path), limit);  // a torn line
  const std::vector<MvblProgressFrame> read = ReadMvblProgress(path, header);
  ASSERT_EQ(read.size(), 1u);
  ExpectSame(read[0], TestFrame(10));
}

TEST(MvblProgress, AnotherRequestsProgressIsRefused) {
  const std::string path = MvblProgressPath(testing::TempDir("mvbl_progress_foreign"));
  MvblRequest other = TestRequest();
  other.frames = {10, 20};
  {
    MvblProgressWriter writer(path, MvblProgressHeader(other), false);
    writer.Write(TestFrame(10));
  }
  const std::string before = ReadAll(path);
  for (const std::string& contents : {before, std::string("not json\n")}) {
    std::ofstream(path) << contents;
    try {
      ReadMvblProgress(path, MvblProgressHeader(TestRequest()));
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(path + ":1: expected the progress of this request"));
      EXPECT_THAT(e.what(), HasSubstr("--resume=false"));
    }
    EXPECT_EQ(ReadAll(path), contents);  // left alone
  }
}

}  // namespace
}  // namespace deepcap
