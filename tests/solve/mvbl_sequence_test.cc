#include "solve/mvbl_sequence.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/skeletool_motion.h"
#include "small_ddc_recipe.h"
#include "test_data.h"

namespace deepcap {
namespace {

struct SequenceScene {
  Sequence sequence;
  Character character;
  EmbeddedGraph graph;
};

SequenceScene LoadScene(const std::string& seq) {
  Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  EmbeddedGraph graph =
      BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadObj(testing::DdcPath("ddc_graph.obj")),
                                      character.vertex_rigidity, LandmarkRestPositions(character));
  return {Sequence::Open(seq), std::move(character), std::move(graph)};
}

MvblSequenceRun SequenceRun(const SequenceScene& scene, const std::string& out) {
  MvblSequenceRun run;
  run.out = out;
  run.request.dataset = "seq";
  run.request.frames = scene.sequence.info().frames;
  run.observations.silhouettes = true;
  return run;
}

// A sequence's fit (the next frame's observations read on a second thread) equals the frames
// solved one after the other from the previous solution; with --init's starts every frame starts
// from them instead.
TEST(FitMvblSequence, EqualsFrameByFrameSolvesAndStartsFromAPrediction) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  omp_set_num_threads(1);
  const std::string dir = testing::TempDir("mvbl_sequence");
  const SequenceScene scene = LoadScene(testing::SynthesizeSmallDdcSequence(dir, 3, 2.0));
  MvblOptions options;
  options.deformation_iterations = 2;
  options.hand_iterations = 2;
  ASSERT_TRUE(FitMvblSequence(scene.sequence, scene.character, &scene.graph, options,
                              SequenceRun(scene, dir + "/out"), nullptr));
  const Motion fitted =
      ReadSkeletoolMotion(dir + "/out/motion.motion", scene.character.skeleton.NumDofs());
  MvblSolver solver(scene.character, &scene.graph, scene.sequence.rig(), options);
  ObservationRequest request;
  request.silhouettes = true;
  std::unique_ptr<MvblFrameResult> previous;
  const std::vector<int>& frames = scene.sequence.info().frames;
  ASSERT_EQ(fitted.NumFrames(), static_cast<int>(frames.size()));
  for (size_t f = 0; f < frames.size(); ++f) {
    const MvblFrameResult result = solver.SolveFrame(
        ReadFrameObservations(scene.sequence, frames[f], scene.character.landmarks, request),
        previous.get());
    // The motion file rounds to its text precision.
    EXPECT_LT((fitted.frames[f] - result.dofs).lpNorm<Eigen::Infinity>(), 1e-6) << frames[f];
    previous = std::make_unique<MvblFrameResult>(result);
  }

  // From the ground truth: every frame starts there, so the first fits no worse than from the
  // rest pose and needs no restarts.
  const MvblStarts starts = ReadMvblStarts(dir + "/seq/gt", scene.character, &scene.graph);
  EXPECT_EQ(starts.kind, "ground truth");
  MvblSequenceRun from_truth = SequenceRun(scene, dir + "/from_truth");
  from_truth.starts = &starts;
  ASSERT_TRUE(
      FitMvblSequence(scene.sequence, scene.character, &scene.graph, options, from_truth, nullptr));
  const Motion started =
      ReadSkeletoolMotion(dir + "/from_truth/motion.motion", scene.character.skeleton.NumDofs());
  const Motion truth =
      ReadSkeletoolMotion(dir + "/seq/gt/motion.motion", scene.character.skeleton.NumDofs());
  double from_rest = 0, from_start = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    from_rest += (fitted.frames[f] - truth.frames[f]).norm();
    from_start += (started.frames[f] - truth.frames[f]).norm();
  }
  EXPECT_LT(from_start, from_rest);
}

}  // namespace
}  // namespace deepcap
