#include "solve/mvbl.h"

#include <gtest/gtest.h>
#include <omp.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <limits>

#include "eval/surface_metrics.h"
#include "eval/vertex_error.h"
#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/points_json.h"
#include "io/sequence.h"
#include "io/skeletool_meshes.h"
#include "layers/deformation_layer.h"
#include "model/kinematics.h"
#include "render/rasterizer.h"
#include "small_ddc_recipe.h"
#include "solve/frame_observations_io.h"
#include "synth/synthesizer.h"
#include "test_data.h"

namespace deepcap {
namespace {

// As deepcap mvbl does: one OpenMP thread for the sparse Cholesky (SuiteSparse, OpenBLAS).
const bool kOneOpenMpThread = [] {
  omp_set_num_threads(1);
  return true;
}();

// The small synthetic DDC sequence (tests/small_ddc_recipe.h) with what the tests need of it.
struct SmallDdcScene {
  Sequence sequence;
  Character character;
  EmbeddedGraph graph;
  FramePoints truth;  // ground-truth landmarks
};

SmallDdcScene LoadScene(const std::string& seq) {
  Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  EmbeddedGraph graph =
      BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadObj(testing::DdcPath("ddc_graph.obj")),
                                      character.vertex_rigidity, LandmarkRestPositions(character));
  return {Sequence::Open(seq), std::move(character), std::move(graph),
          ReadFramePoints(seq + "/gt/landmarks3d.json")};
}

FrameObservations ReadObservations(const SmallDdcScene& scene, int frame) {
  ObservationRequest request;
  request.silhouettes = true;
  return ReadFrameObservations(scene.sequence, frame, scene.character.landmarks, request);
}

// Mean distance (mm) of a solution's landmarks to the truth.
double MeanLandmarkError(const SmallDdcScene& scene, const std::vector<Eigen::Vector3d>& landmarks,
                         int frame) {
  double error = 0;
  const LandmarkSet& set = scene.character.landmarks;
  for (int m = 0; m < set.Size(); ++m) {
    for (const auto& [name, p] : scene.truth.at(frame))
      if (name == set.landmarks[m].name) error += (landmarks[m] - p).norm();
  }
  return error / set.Size();
}

TEST(Mvbl, RecoversPoseAndImprovesSilhouettesOnASyntheticSequence) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const SmallDdcScene scene =
      LoadScene(testing::SynthesizeSmallDdcSequence(testing::TempDir("mvbl"), 8, 3.0, 0.02, 0.01));
  const Sequence& sequence = scene.sequence;
  const Character& character = scene.character;
  MvblOptions options;
  options.deformation_iterations = 8;
  MvblSolver solver(character, &scene.graph, sequence.rig(), options);
  const DeformationLayer layer(character, scene.graph);
  Rasterizer rasterizer;
  std::unique_ptr<MvblFrameResult> previous;
  for (int frame : sequence.info().frames) {
    const MvblFrameResult result =
        solver.SolveFrame(ReadObservations(scene, frame), previous.get());
    // Pose: landmarks within 15 mm of the truth on average (3 px detection noise).
    const double error = MeanLandmarkError(scene, solver.Landmarks(result), frame);
    EXPECT_LT(error, 15.0) << "frame " << frame;
    // Deformation: the silhouettes fit better than the posed template.
    std::vector<RigidTransformd> world_from_joint;
    ComputeWorldFromJoint(character.skeleton, result.dofs.data(), &world_from_joint);
    DeformationOutput<double> posed, deformed;
    layer.Evaluate(world_from_joint, nullptr, nullptr, nullptr, false, &posed);
    layer.Evaluate(world_from_joint, result.node_euler.data(), result.node_translation.data(),
                   nullptr, false, &deformed);
    double iou_posed = 0, iou_deformed = 0;
    for (int c = 0; c < sequence.rig().Size(); ++c) {
      for (auto* out : {&posed, &deformed}) {
        std::vector<Eigen::Vector3d> vertices = out->vertices;
        for (Eigen::Vector3d& v : vertices) v += result.translation;
        std::vector<Eigen::Vector2d> projected;
        ProjectPoints(sequence.rig().cameras[c], vertices, &projected);
        cv::Mat coverage;
        rasterizer.RenderCoverage(sequence.rig().cameras[c], character.mesh.faces, projected,
                                  &coverage);
        (out == &posed ? iou_posed : iou_deformed) +=
            MaskIoU(coverage, sequence.ReadMask(c, frame)) / sequence.rig().Size();
      }
    }
    EXPECT_GT(iou_deformed, iou_posed + 1.0) << "frame " << frame;
    RecordProperty("frame_" + std::to_string(frame), std::to_string(error) + " mm, IoU " +
                                                         std::to_string(iou_posed) + " -> " +
                                                         std::to_string(iou_deformed));
    std::printf(
        "frame %d: landmark error %.1f mm, IoU %.2f -> %.2f, pose %.3f s (%d it), deform %.3f s "
        "(%d it)\n",
        frame, error, iou_posed, iou_deformed, result.pose_seconds, result.pose_iterations,
        result.deformation_seconds, result.deformation_iterations);
    previous = std::make_unique<MvblFrameResult>(result);
  }
}

// Mean IoU (%) over the cameras of a surface's coverage with the sequence's masks.
double MeanMaskIoU(const SmallDdcScene& scene, const std::vector<Eigen::Vector3d>& vertices,
                   int frame) {
  const Rig& rig = scene.sequence.rig();
  Rasterizer rasterizer;
  std::vector<Eigen::Vector2d> projected;
  cv::Mat coverage;
  double iou = 0;
  for (int c = 0; c < rig.Size(); ++c) {
    ProjectPoints(rig.cameras[c], vertices, &projected);
    rasterizer.RenderCoverage(rig.cameras[c], scene.character.mesh.faces, projected, &coverage);
    iou += MaskIoU(coverage, scene.sequence.ReadMask(c, frame)) / rig.Size();
  }
  return iou;
}

// The joint refinement lowers the joint energy it starts from on every frame (the trust region
// only takes steps that do), moves the pose, and brings the fit closer to the truth than the two
// stages alone: higher IoU with the sequence's masks and a lower landmark error against the
// ground truth.
TEST(Mvbl, JointRefinementLowersTheJointEnergy) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const SmallDdcScene scene =
      LoadScene(testing::SynthesizeSmallDdcSequence(testing::TempDir("mvbl_refine"), 6, 3.0));
  MvblOptions options;
  MvblSolver plain(scene.character, &scene.graph, scene.sequence.rig(), options);
  options.refinement_iterations = 3;
  MvblSolver refined(scene.character, &scene.graph, scene.sequence.rig(), options);
  std::unique_ptr<MvblFrameResult> previous;
  for (int frame : {40, 41}) {
    const FrameObservations observations = ReadObservations(scene, frame);
    const MvblFrameResult stages = plain.SolveFrame(observations, previous.get());
    const MvblFrameResult result = refined.SolveFrame(observations, previous.get());
    EXPECT_EQ(stages.refinement_iterations, 0);
    EXPECT_GT(result.refinement_iterations, 1) << "frame " << frame;
    EXPECT_LT(result.refinement_cost_after, result.refinement_cost_before) << "frame " << frame;
    EXPECT_GT((result.dofs - stages.dofs).norm(), 0.0);
    EXPECT_EQ(result.cost_after.size(), 6u);  // all five terms and the pose prior reported
    const double error_stages = MeanLandmarkError(scene, plain.Landmarks(stages), frame);
    const double error_refined = MeanLandmarkError(scene, refined.Landmarks(result), frame);
    const double iou_stages = MeanMaskIoU(scene, plain.Surface(stages), frame);
    const double iou_refined = MeanMaskIoU(scene, refined.Surface(result), frame);
    std::printf("frame %d: refinement: landmark error %.2f -> %.2f mm, IoU %.2f -> %.2f %%\n",
                frame, error_stages, error_refined, iou_stages, iou_refined);
    EXPECT_LT(error_refined, 15.0) << "frame " << frame;
    // Measured: 4.9 -> 4.2 and 4.6 -> 3.8 mm, 98.4 -> 99.3 and 99.3 -> 99.4 %.
    EXPECT_LT(error_refined, 0.95 * error_stages) << "frame " << frame;
    EXPECT_GT(iou_refined, iou_stages + 0.05) << "frame " << frame;
    previous = std::make_unique<MvblFrameResult>(result);
  }
}

// The hand stage moves only the DOFs no landmark moves, and brings the hands closer to the true
// surface (the pose stage leaves them where the previous frame had them: the rest pose here).
TEST(Mvbl, HandStageFitsTheHandsToTheSilhouettes) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const SmallDdcScene scene =
      LoadScene(testing::SynthesizeSmallDdcSequence(testing::TempDir("mvbl_hands"), 8, 1.0));
  MvblOptions options;
  options.hand_iterations = 0;
  MvblSolver without(scene.character, &scene.graph, scene.sequence.rig(), options);
  options.hand_iterations = MvblOptions().hand_iterations;
  ASSERT_GT(options.hand_iterations, 0);
  MvblSolver with(scene.character, &scene.graph, scene.sequence.rig(), options);
  const MeshSequence truth = ReadSkeletoolMeshes(scene.sequence.GroundTruthMeshesPath());
  ASSERT_EQ(truth.frame_ids.front(), 40);
  const std::vector<int> hands = HandVertices(scene.character);
  ASSERT_GT(hands.size(), 100u);
  const FrameObservations observations = ReadObservations(scene, 40);
  const MvblFrameResult a = without.SolveFrame(observations, nullptr);
  const MvblFrameResult b = with.SolveFrame(observations, nullptr);
  EXPECT_EQ(a.hand_iterations, 0);
  EXPECT_GT(b.hand_iterations, 1);
  int moved = 0;
  for (int d = 0; d < a.dofs.size(); ++d) moved += b.dofs[d] != a.dofs[d];
  EXPECT_GT(moved, 2);
  // The wrists and forearm rolls are the hand stage's: no landmark sees them, so the pose stage
  // holds them at the start.
  for (const char* name : {"left_hand_z", "right_hand_y", "left_forearm_twist"}) {
    const int d = scene.character.skeleton.FindDof(name);
    ASSERT_GE(d, 0) << name;
    EXPECT_EQ(a.dofs[d], scene.character.rest_dofs[d]) << name;
    EXPECT_NE(b.dofs[d], a.dofs[d]) << name;
  }
  // The DOFs it moves drive no landmark: the landmarks are the pose stage's.
  const std::vector<Eigen::Vector3d> la = without.Landmarks(a), lb = with.Landmarks(b);
  for (size_t m = 0; m < la.size(); ++m) EXPECT_LT((la[m] - lb[m]).norm(), 1e-9) << m;
  const auto hand_error = [&](const std::vector<Eigen::Vector3d>& surface) {
    double sum = 0;
    for (int v : hands) sum += (surface[v] - truth.frames[0][v]).norm();
    return sum / hands.size();
  };
  const double error_without = hand_error(without.Surface(a));
  const double error_with = hand_error(with.Surface(b));
  std::printf("hand stage: hand vertices %.1f -> %.1f mm from the truth\n", error_without,
              error_with);
  EXPECT_LT(error_with, 0.8 * error_without);
}

TEST(Mvbl, HandLimitWeightBringsAHandDofBackIntoItsRange) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const SmallDdcScene scene =
      LoadScene(testing::SynthesizeSmallDdcSequence(testing::TempDir("mvbl_hand_limit"), 8, 1.0));
  const FrameObservations observations = ReadObservations(scene, 40);
  MvblOptions options;
  ASSERT_EQ(options.hand_limit_weight, 0.0);
  MvblSolver unlimited(scene.character, &scene.graph, scene.sequence.rig(), options);
  // A start with one finger bent backwards, beyond its upper limit.
  MvblFrameResult start = unlimited.SolveFrame(observations, nullptr);
  const int d = scene.character.skeleton.FindDof("left_index_flex2");
  ASSERT_GE(d, 0);
  const Dof& dof = scene.character.skeleton.dofs[d];
  ASSERT_TRUE(dof.has_limits);
  start.dofs[d] = dof.upper + 0.6;
  options.hand_limit_weight = 1e5;
  MvblSolver limited(scene.character, &scene.graph, scene.sequence.rig(), options);
  const double without = unlimited.SolveFrame(observations, nullptr, &start).dofs[d];
  const double with = limited.SolveFrame(observations, nullptr, &start).dofs[d];
  std::printf(
      "left_index_flex2 started 0.6 beyond its limit ends %.3f beyond it without L_limit, "
      "%.3f with\n",
      without - dof.upper, with - dof.upper);
  EXPECT_LT(with, dof.upper + 0.05);
  EXPECT_GT(without, dof.upper + 0.15);  // the silhouettes pull it part of the way only
}

// Issue 15: degenerate footage. The pose stage alone (no graph) keeps these tests fast.
struct DegenerateScene {
  SmallDdcScene scene;
  MvblOptions options;
};

DegenerateScene PoseStageScene(const std::string& name, int cameras) {
  DegenerateScene d{LoadScene(testing::SynthesizeSmallDdcSequence(testing::TempDir(name), cameras)),
                    MvblOptions()};
  d.options.deformation_stage = false;
  return d;
}

bool AllFinite(const MvblFrameResult& r) {
  bool finite = r.dofs.allFinite() && r.translation.allFinite();
  for (double v : r.node_euler) finite &= std::isfinite(v);
  for (double v : r.node_translation) finite &= std::isfinite(v);
  return finite;
}

bool Has(const std::vector<std::string>& warnings, const std::string& warning) {
  return std::find(warnings.begin(), warnings.end(), warning) != warnings.end();
}

// A frame without detections keeps its start, marked: the initial pose at the first frame, the
// previous solution later. The frame after an initial pose starts as a first frame (global
// alignment, restarts) and is fitted as well as it would be on its own.
TEST(MvblDegenerate, AFrameWithoutDetectionsKeepsItsStartAndIsMarked) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const DegenerateScene d = PoseStageScene("mvbl_no_detections", 3);
  const SmallDdcScene& scene = d.scene;
  MvblSolver solver(scene.character, nullptr, scene.sequence.rig(), d.options);
  FrameObservations empty = ReadObservations(scene, 40);
  for (auto& camera : empty.keypoints)
    for (Eigen::Vector3d& k : camera) k.setZero();
  const MvblFrameResult initial = solver.SolveFrame(empty, nullptr);
  EXPECT_EQ(initial.status, kMvblInitial);
  EXPECT_EQ(initial.warnings, (std::vector<std::string>{"no_detections"}));
  EXPECT_EQ(initial.dofs, scene.character.rest_dofs);
  EXPECT_EQ(initial.translation, Eigen::Vector3d::Zero());

  const MvblFrameResult fitted = solver.SolveFrame(ReadObservations(scene, 41), &initial);
  EXPECT_EQ(fitted.status, kMvblFitted);
  EXPECT_TRUE(fitted.warnings.empty());
  EXPECT_LT(MeanLandmarkError(scene, solver.Landmarks(fitted), 41), 15.0);

  empty.frame = 42;
  const MvblFrameResult held = solver.SolveFrame(empty, &fitted);
  EXPECT_EQ(held.status, kMvblHeld);
  EXPECT_EQ(held.dofs, fitted.dofs);
  EXPECT_EQ(held.translation, fitted.translation);
  EXPECT_TRUE(Has(held.warnings, "no_detections"));
}

// NaN, infinite and negative values among the detections (as a reader other than ours may hand
// them over) count as missing, are named, and leave a finite fit as good as without them.
TEST(MvblDegenerate, NonFiniteAndNegativeDetectionsAreLeftOutAndNamed) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const DegenerateScene d = PoseStageScene("mvbl_nan_detections", 3);
  const SmallDdcScene& scene = d.scene;
  MvblSolver solver(scene.character, nullptr, scene.sequence.rig(), d.options);
  FrameObservations observations = ReadObservations(scene, 40);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  observations.keypoints[0][3] = Eigen::Vector3d(nan, 100, 0.9);
  observations.keypoints[1][5] = Eigen::Vector3d(100, 100, nan);
  observations.keypoints[1][6] = Eigen::Vector3d(inf, 100, 0.9);
  observations.keypoints[2][7] = Eigen::Vector3d(100, 100, -0.9);
  const MvblFrameResult result = solver.SolveFrame(observations, nullptr);
  EXPECT_EQ(result.status, kMvblFitted);
  EXPECT_TRUE(AllFinite(result));
  EXPECT_EQ(result.warnings,
            (std::vector<std::string>{
                "invalid_keypoint:cam00/landmark 3", "invalid_keypoint:cam01/landmark 5",
                "invalid_keypoint:cam01/landmark 6", "invalid_keypoint:cam02/landmark 7"}));
  for (const auto& [term, cost] : result.cost_after) EXPECT_TRUE(std::isfinite(cost)) << term;
  EXPECT_LT(MeanLandmarkError(scene, solver.Landmarks(result), 40), 15.0);
}

// A camera among the person (cam00 moved to the pelvis, as a camera close to a moving person can
// be): the landmarks behind it cannot be detected there, so detections of them are spurious, and
// the keypoint functor cannot evaluate them (the fit ended with "frame energy: the keypoint term
// failed"). They are left out and named; cam00's true detections and the other cameras fit.
TEST(MvblDegenerate, ALandmarkBehindACameraIsLeftOutAndNamed) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const DegenerateScene d = PoseStageScene("mvbl_behind_camera", 4);
  const SmallDdcScene& scene = d.scene;
  const LandmarkSet& set = scene.character.landmarks;
  std::vector<Eigen::Vector3d> truth(set.Size());
  Eigen::Vector3d pelvis = Eigen::Vector3d::Zero();
  for (int m = 0; m < set.Size(); ++m) {
    for (const auto& [name, p] : scene.truth.at(40))
      if (name == set.landmarks[m].name) truth[m] = p;
    pelvis += truth[m] / set.Size();
  }
  Rig rig = scene.sequence.rig();
  Camera& inside = rig.cameras[0];
  inside.cam_from_world.translation = -(inside.cam_from_world.rotation * pelvis);
  FrameObservations observations = ReadObservations(scene, 40);
  std::vector<std::string> expected;
  for (int m = 0; m < set.Size(); ++m) {
    Eigen::Vector3d& k = observations.keypoints[0][m];
    k.setZero();
    if (inside.Depth(truth[m]) <= 0) {
      if (expected.size() < 2) {  // two spurious detections, near the image centre
        k = Eigen::Vector3d(inside.cx + 50.0 * expected.size(), inside.cy, 0.9);
        expected.push_back("behind_camera:cam00/landmark " + std::to_string(m));
      }
    } else if (inside.Depth(truth[m]) > 100) {  // a true one, when it is in the image
      const Eigen::Vector2d p = inside.Project(truth[m]);
      if (p.x() >= 0 && p.y() >= 0 && p.x() < inside.width && p.y() < inside.height)
        k = Eigen::Vector3d(p.x(), p.y(), 0.9);
    }
  }
  ASSERT_EQ(expected.size(), 2u);
  MvblSolver solver(scene.character, nullptr, rig, d.options);
  const MvblFrameResult result = solver.SolveFrame(observations, nullptr);
  EXPECT_EQ(result.status, kMvblFitted);
  EXPECT_TRUE(AllFinite(result));
  EXPECT_EQ(result.warnings, expected);
  EXPECT_LT(MeanLandmarkError(scene, solver.Landmarks(result), 40), 15.0);
}

// An empty mask (the person left cam02's view, or its segmentation failed) leaves that camera out
// of the silhouettes (solve/frame_observations_io.h): the other cameras' silhouettes are fitted
// as well as with every mask. As a silhouette, an empty mask is a constant (w + h) px at every
// boundary vertex: a cost of millions that pulls nowhere.
TEST(MvblDegenerate, AnEmptyMaskLeavesThatCameraOutOfTheSilhouettes) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const SmallDdcScene scene =
      LoadScene(testing::SynthesizeSmallDdcSequence(testing::TempDir("mvbl_empty_mask"), 3));
  const std::string mask = scene.sequence.MaskPath(2, 40);
  const FrameObservations full = ReadObservations(scene, 40);
  ASSERT_TRUE(
      cv::imwrite(mask, cv::Mat(scene.sequence.rig().cameras[2].height,
                                scene.sequence.rig().cameras[2].width, CV_8U, cv::Scalar(0))));
  const FrameObservations empty = ReadObservations(scene, 40);
  EXPECT_EQ(empty.warnings, (std::vector<std::string>{"empty_mask:cam02"}));
  std::map<const FrameObservations*, double> iou;
  for (const FrameObservations* o : {&full, &empty}) {
    MvblSolver solver(scene.character, &scene.graph, scene.sequence.rig(), MvblOptions());
    const MvblFrameResult r = solver.SolveFrame(*o, nullptr);
    EXPECT_EQ(r.status, kMvblFitted);
    EXPECT_EQ(r.warnings, o->warnings);
    // Measured: 720 and 523 px^2; the constant field gave 1.6e9 and 2 iterations.
    EXPECT_LT(r.cost_after.at("silhouette"), 1e5);
    // IoU with the first two cameras' masks (the third's is gone).
    Rasterizer rasterizer;
    std::vector<Eigen::Vector2d> projected;
    cv::Mat coverage;
    const std::vector<Eigen::Vector3d> vertices = solver.Surface(r);
    for (int c = 0; c < 2; ++c) {
      const Camera& camera = scene.sequence.rig().cameras[c];
      ProjectPoints(camera, vertices, &projected);
      rasterizer.RenderCoverage(camera, scene.character.mesh.faces, projected, &coverage);
      iou[o] += MaskIoU(coverage, scene.sequence.ReadMask(c, 40)) / 2;
    }
  }
  // Measured: 98.17 % with every mask, 98.03 % without cam02's (97.66 % with the constant).
  EXPECT_GT(iou[&empty], iou[&full] - 0.3);
}

// One camera: the fit goes on, marked (depth comes from the skeleton's size alone).
TEST(MvblDegenerate, OneCameraIsFittedAndMarked) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  const DegenerateScene d = PoseStageScene("mvbl_one_camera", 1);
  const SmallDdcScene& scene = d.scene;
  MvblSolver solver(scene.character, nullptr, scene.sequence.rig(), d.options);
  std::unique_ptr<MvblFrameResult> previous;
  for (int frame : {40, 41}) {
    const MvblFrameResult result =
        solver.SolveFrame(ReadObservations(scene, frame), previous.get());
    EXPECT_EQ(result.status, kMvblFitted);
    EXPECT_EQ(result.warnings, (std::vector<std::string>{"one_camera"}));
    EXPECT_TRUE(AllFinite(result));
    EXPECT_LT(MeanLandmarkError(scene, solver.Landmarks(result), frame), 150.0) << frame;
    previous = std::make_unique<MvblFrameResult>(result);
  }
}

}  // namespace
}  // namespace deepcap
