// DefNet's training, inference and adaptation on a tiny synthetic sequence (3 cameras, 4 frames of
// the DDC actor) with a narrow network, small crops and a 40-node graph: the run's files, exact
// resume, the deformed meshes of `infer --defnet`, and DefNet adapted on one view, plain,
// pose-conditioned and with a node head.
#include "learn/defnet_training.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "core/frame_selection.h"
#include "core/text_file.h"
#include "io/deformation_io.h"
#include "io/json_util.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "learn/posenet_adaptation.h"
#include "learn/posenet_inference.h"
#include "tiny_posenet_run.h"

namespace deepcap {
namespace {

// log.csv's lines: the losses and learning rate (the four timing columns are in timing.csv).
std::vector<std::string> LossColumns(const std::string& log_csv) {
  std::ifstream in(log_csv);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

// A tiny DefNet run on the tiny PoseNet run's sequence (40 nodes, batch 3, 2 cameras' silhouettes).
DefNetTrainingOptions TinyDefNetRun(const PoseNetTrainingOptions& posenet, const std::string& out,
                                    int iterations, int checkpoint_every, uint64_t seed) {
  DefNetTrainingOptions options;
  options.posenet = posenet.out;
  options.dataset = posenet.dataset;
  options.out = out;
  options.graph_nodes = 40;
  options.iterations = iterations;
  options.batch = 3;
  options.threads = 2;
  options.checkpoint_every = checkpoint_every;
  options.silhouette_cameras = 2;
  options.seed = seed;
  return options;
}

// The largest distance between the first frames' vertices of two meshes files; -1 when their
// frame counts differ.
double LargestVertexDistance(const std::string& a_path, const std::string& b_path) {
  const MeshSequence a = ReadSkeletoolMeshes(a_path), b = ReadSkeletoolMeshes(b_path);
  if (a.frames.size() != b.frames.size() || a.frames.empty()) return -1;
  double largest = 0;
  for (size_t v = 0; v < a.frames[0].size(); ++v)
    largest = std::max(largest, (a.frames[0][v] - b.frames[0][v]).norm());
  return largest;
}

// Trains `options` again into `out`, stopped after two iterations and resumed: the log and
// model of the uninterrupted run.
void ExpectExactResume(const DefNetTrainingOptions& options, const std::string& out,
                       std::ostream& progress) {
  DefNetTrainingOptions stopped = options;
  stopped.out = out;
  stopped.stop_after = 2;
  EXPECT_FALSE(TrainDefNet(stopped, progress));
  stopped.stop_after = -1;
  ASSERT_TRUE(TrainDefNet(stopped, progress));
  EXPECT_EQ(LossColumns(out + "/log.csv"), LossColumns(options.out + "/log.csv"));
  EXPECT_EQ(ReadFileToString(out + "/defnet.pt"), ReadFileToString(options.out + "/defnet.pt"));
}

// `infer` on cam01 with PoseNet alone (DIR/pose_only) and with `defnet` (DIR/deformed): the
// largest distance between their first frames' vertices.
double InferenceMovesVerticesBy(const PoseNetTrainingOptions& posenet, const std::string& defnet,
                                const std::string& dir, std::ostream& progress) {
  PoseNetInferenceOptions infer{posenet.out, posenet.dataset, "cam01", "", dir + "/pose_only"};
  InferPoseNet(infer, progress);
  infer.out = dir + "/deformed";
  infer.defnet = defnet;
  InferPoseNet(infer, progress);
  return LargestVertexDistance(dir + "/pose_only/meshes.meshes", infer.out + "/meshes.meshes");
}

// Adapts both runs on cam02 alone into OUT.
PoseNetAdaptationOptions AdaptOnOneView(const std::string& posenet, const std::string& defnet,
                                        const std::string& dataset, const std::string& out,
                                        int iterations) {
  PoseNetAdaptationOptions adapt;
  adapt.run = posenet;
  adapt.defnet = defnet;
  adapt.dataset = dataset;
  adapt.input_camera = "cam02";
  adapt.iterations = iterations;
  adapt.batch = 2;
  adapt.threads = 2;
  adapt.out = out;
  return adapt;
}

TEST(DefNetTraining, ResumesExactlyDeformsTheMeshesAndAdaptsOnOneView) {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
    GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  const std::string dir = testing::TempDir("defnet_training");
  PoseNetTrainingOptions posenet;
  std::ostringstream progress;
  ASSERT_TRUE(testing::TrainTinyPoseNet(dir, "posenet", 3, progress, &posenet));

  DefNetTrainingOptions options = TinyDefNetRun(posenet, dir + "/whole", 4, 2, 3);
  ASSERT_TRUE(TrainDefNet(options, progress)) << progress.str();
  for (const char* file : {"run.json", "graph.json", "posenet_poses.bin", "log.csv", "loss.png",
                           "checkpoint.pt", "defnet.pt", "crops.bin"})
    EXPECT_TRUE(std::filesystem::exists(options.out + "/" + file)) << file;
  const std::vector<std::string> whole = LossColumns(options.out + "/log.csv");
  ASSERT_EQ(whole.size(), 5u);
  EXPECT_EQ(whole[0], "iteration,loss_total,silhouette,keypoint_graph,arap,lr");
  EXPECT_EQ(LossColumns(options.out + "/timing.csv")[0],
            "iteration,seconds,data_s,network_s,bridge_s");
  const nlohmann::json run = ReadJsonFile(options.out + "/run.json");
  EXPECT_EQ(run.at("net"), "defnet");
  EXPECT_EQ(run.at("input"), 32);  // PoseNet's crops
  const int nodes = run.at("num_nodes");
  EXPECT_GE(nodes, 40);
  EXPECT_NE(progress.str().find("backbone starts from"), std::string::npos);

  DefNetTrainingOptions stopped = options;
  stopped.out = dir + "/stopped";
  stopped.stop_after = 3;  // killed after iteration 3; the last checkpoint is at 2
  EXPECT_FALSE(TrainDefNet(stopped, progress));
  stopped.stop_after = -1;
  ASSERT_TRUE(TrainDefNet(stopped, progress));
  EXPECT_EQ(LossColumns(stopped.out + "/log.csv"), whole);
  for (const char* file : {"defnet.pt", "checkpoint.pt", "loss.png", "posenet_poses.bin"})
    EXPECT_EQ(ReadFileToString(stopped.out + "/" + file),
              ReadFileToString(options.out + "/" + file))
        << file;
  std::ostringstream again;  // started once more, a finished run returns at once
  ASSERT_TRUE(TrainDefNet(stopped, again));
  EXPECT_NE(again.str().find("is complete"), std::string::npos) << again.str();
  EXPECT_EQ(again.str().find("silhouettes:"), std::string::npos);
  stopped.lr = 1e-3;
  EXPECT_THROW(TrainDefNet(stopped, progress), Error);  // other options, same folder

  // Posed by PoseNet on each augmented crop instead: other poses, so another loss, from the
  // same samples.
  DefNetTrainingOptions augmented = options;
  augmented.out = dir + "/augmented";
  augmented.iterations = 1;
  augmented.posenet_on_augmented_crops = true;
  ASSERT_TRUE(TrainDefNet(augmented, progress));
  const std::vector<std::string> first = LossColumns(augmented.out + "/log.csv");
  ASSERT_EQ(first.size(), 2u);
  EXPECT_NE(first[1].substr(0, first[1].rfind(',')), whole[1].substr(0, whole[1].rfind(',')));
  EXPECT_TRUE(ReadJsonFile(augmented.out + "/run.json")["options"]["posenet_on_augmented_crops"]);

  // Cross-fitted poses: two folds, each trained on two of the four frames, pose the crops of
  // the frames they left out; other poses, so another loss, from the same samples.
  std::vector<std::string> fold_runs;
  const std::vector<int> numbers =
      SelectFrameNumbers("", Sequence::Open(posenet.dataset).info().frames);
  ASSERT_EQ(numbers.size(), 4u);
  for (int k = 0; k < 2; ++k) {
    PoseNetTrainingOptions fold = posenet;
    fold.out = dir + "/fold" + std::to_string(k);
    fold.frames = std::to_string(numbers[2 * k]) + "," + std::to_string(numbers[2 * k + 1]);
    fold.iterations = 2;
    ASSERT_TRUE(TrainPoseNet(fold, progress));
    fold_runs.push_back(fold.out);
  }
  DefNetTrainingOptions folds = options;
  folds.out = dir + "/folds";
  folds.iterations = 1;
  folds.pose_folds = fold_runs[0] + "," + fold_runs[1];
  std::ostringstream fold_progress;
  ASSERT_TRUE(TrainDefNet(folds, fold_progress));
  EXPECT_NE(fold_progress.str().find("cross-fitted poses: " + fold_runs[0] + " poses 6 crops, " +
                                     fold_runs[1] + " poses 6 crops"),
            std::string::npos)
      << fold_progress.str();
  const std::vector<std::string> fold_first = LossColumns(folds.out + "/log.csv");
  ASSERT_EQ(fold_first.size(), 2u);
  EXPECT_NE(fold_first[1].substr(0, fold_first[1].rfind(',')),
            whole[1].substr(0, whole[1].rfind(',')));
  EXPECT_NE(ReadFileToString(folds.out + "/posenet_poses.bin"),
            ReadFileToString(options.out + "/posenet_poses.bin"));
  DefNetTrainingOptions one_fold = folds;  // a fold that trained on every frame poses nothing
  one_fold.out = dir + "/one_fold";
  one_fold.pose_folds = posenet.out;
  EXPECT_THROW(TrainDefNet(one_fold, progress), Error);

  // Inference with both networks: deformation.json per frame, meshes unlike PoseNet's alone.
  PoseNetInferenceOptions infer{posenet.out, posenet.dataset, "cam01", "", dir + "/pose_only"};
  InferPoseNet(infer, progress);
  infer.out = dir + "/deformed";
  infer.defnet = options.out;
  InferPoseNet(infer, progress);
  const DeformationSequence deformation = ReadDeformation(infer.out + "/deformation.json", nodes);
  EXPECT_EQ(deformation.frames.size(), 4u);
  const double moved =
      LargestVertexDistance(dir + "/pose_only/meshes.meshes", infer.out + "/meshes.meshes");
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 200.0);  // the same pose, a deformation of a few steps
  EXPECT_TRUE(ReadJsonFile(infer.out + "/report.json")["frames"].begin()->contains("defnet_ms"));

  // Adaptation of both networks on cam02 alone.
  const PoseNetAdaptationOptions adapt =
      AdaptOnOneView(posenet.out, options.out, posenet.dataset, dir + "/adapted", 2);
  ASSERT_TRUE(AdaptPoseNet(adapt, progress));
  const nlohmann::json adapted = ReadJsonFile(adapt.out + "/defnet/run.json");
  EXPECT_EQ(adapted.at("options").at("init_run"), options.out);
  EXPECT_EQ(adapted.at("options").at("posenet"), adapt.out);
  EXPECT_EQ(adapted.at("options").at("cameras"), "cam02");
  EXPECT_EQ(adapted.at("num_nodes"), nodes);
  EXPECT_TRUE(std::filesystem::exists(adapt.out + "/defnet/defnet.pt"));
}

// A DefNet variant against the plain run: the tiny PoseNet run (DIR/posenet) and a plain DefNet
// run of kIterations on it (DIR/plain, seed 5, a checkpoint every iteration), DIR named after the
// test.
class DefNetVariant : public ::testing::Test {
 protected:
  static constexpr int kIterations = 3;
  void SetUp() override {
    if (!std::filesystem::exists(testing::DdcPath("ddc.character")))
      GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
    dir = testing::TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    ASSERT_TRUE(testing::TrainTinyPoseNet(dir, "posenet", 2, progress, &posenet));
    plain = TinyDefNetRun(posenet, dir + "/plain", kIterations, 1, 5);
    ASSERT_TRUE(TrainDefNet(plain, progress)) << progress.str();
  }
  std::string dir;
  PoseNetTrainingOptions posenet;
  DefNetTrainingOptions plain;
  std::ostringstream progress;
};

TEST_F(DefNetVariant, PoseConditionedResumesExactlyInfersAndAdapts) {
  DefNetTrainingOptions options = plain;
  options.out = dir + "/whole";
  options.pose_input = true;
  options.pose_perturbation = 0.05;
  std::ostringstream whole_progress;
  ASSERT_TRUE(TrainDefNet(options, whole_progress)) << whole_progress.str();
  EXPECT_NE(whole_progress.str().find("the pose perturbation moves the landmarks by"),
            std::string::npos)
      << whole_progress.str();
  const nlohmann::json run = ReadJsonFile(options.out + "/run.json");
  EXPECT_EQ(run.at("pose_channels"), 4);
  EXPECT_TRUE(run.at("options").at("pose_input"));
  EXPECT_EQ(run.at("options").at("pose_perturbation"), 0.05);
  // Perturbed poses: the same samples give another loss than the plain run's.
  const std::vector<std::string> whole = LossColumns(options.out + "/log.csv");
  const std::vector<std::string> unperturbed = LossColumns(plain.out + "/log.csv");
  ASSERT_EQ(whole.size(), 4u);
  EXPECT_NE(whole[1], unperturbed[1]);

  ExpectExactResume(options, dir + "/stopped", progress);

  // Inference renders PoseNet's pose into the crop: meshes unlike PoseNet's alone.
  const double moved = InferenceMovesVerticesBy(posenet, options.out, dir, progress);
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 200.0);

  // Adaptation keeps the conditioning.
  const PoseNetAdaptationOptions adapt =
      AdaptOnOneView(posenet.out, options.out, posenet.dataset, dir + "/adapted", 1);
  ASSERT_TRUE(AdaptPoseNet(adapt, progress));
  const nlohmann::json adapted = ReadJsonFile(adapt.out + "/defnet/run.json");
  EXPECT_EQ(adapted.at("pose_channels"), 4);
  EXPECT_EQ(adapted.at("options").at("pose_perturbation"), 0.05);
}

TEST_F(DefNetVariant, NodeHeadStartsAsThePlainRunResumesExactlyInfersAndAdapts) {
  DefNetTrainingOptions options = plain;
  options.out = dir + "/whole";
  options.node_head = true;
  ASSERT_TRUE(TrainDefNet(options, progress)) << progress.str();
  const nlohmann::json run = ReadJsonFile(options.out + "/run.json");
  EXPECT_EQ(run.at("head"), "nodes");
  EXPECT_TRUE(run.at("options").at("node_head"));
  EXPECT_EQ(run.at("options").at("node_head_lr_scale"), options.node_head_lr_scale);
  // Both heads start at the undeformed template: the same first loss, then the node head's own.
  const std::vector<std::string> whole = LossColumns(options.out + "/log.csv");
  const std::vector<std::string> global = LossColumns(plain.out + "/log.csv");
  ASSERT_EQ(whole.size(), 4u);
  EXPECT_EQ(whole[1], global[1]);
  EXPECT_NE(whole[3], global[3]);

  ExpectExactResume(options, dir + "/stopped", progress);

  // Inference places the nodes by PoseNet's pose: meshes unlike PoseNet's alone.
  const double moved = InferenceMovesVerticesBy(posenet, options.out, dir, progress);
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 200.0);

  // A run.json naming an unknown head is refused, naming the file.
  const std::string unknown = dir + "/unknown";
  std::filesystem::copy(options.out, unknown);
  nlohmann::json edited = run;
  edited["head"] = "spatial";
  WriteJsonFile(unknown + "/run.json", edited);
  PoseNetInferenceOptions infer{posenet.out, posenet.dataset,  "cam01",
                                "",          dir + "/refused", unknown};
  try {
    InferPoseNet(infer, progress);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(unknown + "/run.json"), std::string::npos) << e.what();
  }

  // Adaptation keeps the head.
  const PoseNetAdaptationOptions adapt =
      AdaptOnOneView(posenet.out, options.out, posenet.dataset, dir + "/adapted", 1);
  ASSERT_TRUE(AdaptPoseNet(adapt, progress));
  EXPECT_EQ(ReadJsonFile(adapt.out + "/defnet/run.json").at("head"), "nodes");
}

TEST_F(DefNetVariant, PlacesThePosesOnTheTriangulatedPelvisUnlessAskedOtherwise) {
  // The default, the plain run's: every frame's pelvis triangulates, and the poses move onto it.
  const std::string report = progress.str();
  const Sequence sequence = Sequence::Open(posenet.dataset);
  const std::string frames = std::to_string(sequence.info().frames.size());
  EXPECT_NE(report.find("the pelvis triangulates in " + frames + "/" + frames + " frames"),
            std::string::npos)
      << report;
  const std::string moves = "the pelvis placement moves PoseNet's poses by ";
  const size_t at = report.find(moves);
  ASSERT_NE(at, std::string::npos) << report;
  const double moved = std::stod(report.substr(at + moves.size()));
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 200.0);
  EXPECT_EQ(ReadJsonFile(plain.out + "/run.json").at("options").at("placement"), "pelvis");
  // Placed by the detections alone: other poses, so another first loss on the same samples, and
  // run.json without the key, as runs made before the option.
  DefNetTrainingOptions options = plain;
  options.out = dir + "/detections";
  options.placement = "detections";
  std::ostringstream detections_progress;
  ASSERT_TRUE(TrainDefNet(options, detections_progress)) << detections_progress.str();
  EXPECT_EQ(detections_progress.str().find("pelvis"), std::string::npos);
  EXPECT_FALSE(ReadJsonFile(options.out + "/run.json").at("options").contains("placement"));
  EXPECT_NE(LossColumns(options.out + "/log.csv")[1], LossColumns(plain.out + "/log.csv")[1]);
}

// `options` with `change` applied is refused before any work, by an error naming `flag`.
void ExpectRefused(DefNetTrainingOptions options,
                   const std::function<void(DefNetTrainingOptions*)>& change,
                   const std::string& flag) {
  change(&options);
  try {
    TrainDefNet(options, std::cerr);
    ADD_FAILURE() << "expected an error naming " << flag;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(flag), std::string::npos) << e.what();
  }
}

TEST(DefNetTraining, RefusesBadOptionsBeforeWork) {
  DefNetTrainingOptions options;
  options.dataset = "/nonexistent";
  options.out = testing::TempDir("defnet_refusals") + "/run";
  EXPECT_THROW(TrainDefNet(options, std::cerr), Error);  // no --posenet
  options.posenet = "/nonexistent";
  using O = DefNetTrainingOptions;
  ExpectRefused(
      options, [](O* o) { o->silhouette_scale = 1.5; }, "--silhouette_scale");
  ExpectRefused(
      options, [](O* o) { o->node_head_lr_scale = 0; }, "--node_head_lr_scale");
  ExpectRefused(
      options, [](O* o) { o->placement = "centroid"; }, "--placement");
  ExpectRefused(
      options, [](O* o) { o->pose_perturbation = -0.1; }, "--pose_perturbation");
  // Either needs the poses before the crops.
  for (const bool node_head : {false, true})
    ExpectRefused(
        options,
        [node_head](O* o) {
          o->posenet_on_augmented_crops = true;
          o->pose_input = !node_head;
          o->node_head = node_head;
        },
        "--posenet_on_augmented_crops");
}

}  // namespace
}  // namespace deepcap
