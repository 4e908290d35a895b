// The MVBL's two stages on the DDC recipe (datasets/ddc_studio.json: 14 cameras, default noise),
// frame after frame as `deepcap mvbl` runs them: each iteration fits the next of 12 consecutive
// test frames from the previous solution (the first frame is solved once before timing). The
// deformation stage uses the original's 852-node graph. One OpenMP thread, as the app sets.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <filesystem>
#include <memory>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/sequence.h"
#include "solve/frame_observations_io.h"
#include "solve/mvbl.h"
#include "synth/synthesizer.h"
#include "test_data.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";
constexpr int kFrames = 12;

struct DdcClip {
  std::unique_ptr<Sequence> sequence;
  std::unique_ptr<Character> character;
  std::unique_ptr<EmbeddedGraph> graph;
  std::vector<FrameObservations> observations;
};

const DdcClip& Clip() {
  static const DdcClip clip = [] {
    DdcClip c;
    SynthOptions options;
    options.recipe = testing::SourcePath("datasets/ddc_studio.json");
    options.frames = "0:" + std::to_string(kFrames);
    options.out = testing::TempDir("mvbl_benchmark") + "/seq";
    RunSynth(options, nullptr);
    c.sequence = std::make_unique<Sequence>(Sequence::Open(options.out));
    CharacterOptions character_options;
    character_options.landmarks_path = c.sequence->LandmarksPath();
    c.character =
        std::make_unique<Character>(LoadCharacter(c.sequence->CharacterPath(), character_options));
    c.graph = std::make_unique<EmbeddedGraph>(BuildEmbeddedGraphFromGraphMesh(
        c.character->mesh, ReadObj(kDdc + "ddc_graph.obj"), c.character->vertex_rigidity,
        LandmarkRestPositions(*c.character)));
    for (int frame : c.sequence->info().frames) {
      FrameObservations o;
      for (int cam = 0; cam < c.sequence->rig().Size(); ++cam) {
        o.keypoints.push_back(c.sequence->ReadLandmarkDetections(
            cam, frame, c.character->landmarks, -1, MissingKeypoints::kNoDetection));
        o.distance_fields.emplace_back(c.sequence->ReadMask(cam, frame));
      }
      c.observations.push_back(std::move(o));
    }
    return c;
  }();
  return clip;
}

// Arg 0: pose stage only; 1: deformation stage only; 2: hand stage only (both from the pose of
// the pose stage and the previous frame's deformation).
void BM_MvblStageDdc14Cameras(benchmark::State& state) {
  if (!std::filesystem::exists(kDdc + "ddc.character")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  omp_set_num_threads(1);
  const DdcClip& clip = Clip();
  const bool deformation = state.range(0) == 1, hands = state.range(0) == 2;
  MvblOptions options;
  MvblSolver poser(*clip.character, nullptr, clip.sequence->rig(), options);
  // Poses of all frames first, so the deformation stage's timing excludes the pose stage.
  std::vector<MvblFrameResult> poses;
  for (const FrameObservations& o : clip.observations)
    poses.push_back(poser.SolveFrame(o, poses.empty() ? nullptr : &poses.back()));
  const bool graph = deformation || hands;
  options.pose_stage = !graph;
  options.deformation_stage = deformation;
  if (!hands) options.hand_iterations = 0;
  MvblSolver solver(*clip.character, graph ? clip.graph.get() : nullptr, clip.sequence->rig(),
                    options);
  MvblFrameResult previous = solver.SolveFrame(clip.observations[0], &poses[0]);
  int f = 1;
  for (auto _ : state) {
    MvblFrameResult start = poses[f];
    start.node_euler = previous.node_euler;
    start.node_translation = previous.node_translation;
    if (!graph) start = previous;
    previous = solver.SolveFrame(clip.observations[f], &start);
    f = f + 1 < kFrames ? f + 1 : 1;
  }
}
BENCHMARK(BM_MvblStageDdc14Cameras)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// What `deepcap mvbl` does per frame besides the stages: one frame's observations read as the
// deformation stage needs them (14 masks decoded, their distance fields, the detections).
void BM_ReadFrameObservationsDdc14Cameras(benchmark::State& state) {
  if (!std::filesystem::exists(kDdc + "ddc.character")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const DdcClip& clip = Clip();
  ObservationRequest request;
  request.silhouettes = true;
  int f = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ReadFrameObservations(*clip.sequence, clip.sequence->info().frames[f],
                                                   clip.character->landmarks, request));
    f = (f + 1) % kFrames;
  }
}
BENCHMARK(BM_ReadFrameObservationsDdc14Cameras)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
