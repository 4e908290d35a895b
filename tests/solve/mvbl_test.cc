#include "solve/mvbl.h"

#include <gtest/gtest.h>
#include <omp.h>

#include "eval/surface_metrics.h"
#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/points_json.h"
#include "io/sequence.h"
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

}  // namespace
}  // namespace deepcap
