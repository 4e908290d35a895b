// All five loss terms for one DDC frame in the 14-camera ring: cost and gradient w.r.t. A and T
// (the training consumer), including the re-evaluation of the deformed mesh and the boundary
// sets in every camera at the new point.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/skeletool_motion.h"
#include "losses/frame_energy.h"
#include "render/rasterizer.h"
#include "synthetic_rig.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";

void BM_FrameEnergyAllTermsGradientAT(benchmark::State& state) {
  if (!std::filesystem::exists(kDdc + "ddc.character")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const Character character = LoadCharacter(kDdc + "ddc.character");
  const EmbeddedGraph graph =
      BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadObj(kDdc + "ddc_graph.obj"),
                                      character.vertex_rigidity, LandmarkRestPositions(character));
  const Motion motion = ReadSkeletoolMotion(kDdc + "skeletoolToGTPose/poseAngles.motion",
                                            character.skeleton.NumDofs());
  // Ground truth: a pose with a random deformation; observations from it.
  FrameState probe(character, &graph, Rig());
  probe.dofs = motion.frames[500];
  probe.Update();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : probe.vertices_in_world()) centre += v;
  const Rig rig = testing::MakeRingRig(centre / probe.vertices_in_world().size());
  FrameState truth(character, &graph, rig);
  truth.dofs = motion.frames[500];
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  for (double& t : truth.node_translation) t = 5 * n(rng);
  truth.Update();
  FrameObservations observations;
  Rasterizer rasterizer;
  for (int c = 0; c < rig.Size(); ++c) {
    cv::Mat coverage;
    rasterizer.RenderCoverage(rig.cameras[c], character.mesh.faces, truth.projected(c), &coverage);
    observations.distance_fields.emplace_back(coverage);
    std::vector<Eigen::Vector3d> keypoints;
    for (const Eigen::Vector3d& l : truth.landmarks_in_world()) {
      const Eigen::Vector2d p = rig.cameras[c].Project(l);
      keypoints.emplace_back(p.x(), p.y(), 0.9);
    }
    observations.keypoints.push_back(keypoints);
  }
  const unsigned terms = kPoseTerms | kDeformationTerms;
  FrameEnergy energy(character, &graph, rig, observations, LossWeights(), terms);
  std::copy(motion.frames[500].data(), motion.frames[500].data() + motion.frames[500].size(),
            energy.state().dofs.data());
  const unsigned groups = kNodeEulerGroup | kNodeTranslationGroup;
  Eigen::VectorXd gradient;
  int i = 0;
  for (auto _ : state) {
    // A new point each time, as in training, so nothing is cached.
    energy.state().node_translation[0] = 1e-3 * (i++ % 7);
    benchmark::DoNotOptimize(energy.Evaluate(groups, &gradient));
  }
  int boundary = 0;
  for (int c = 0; c < rig.Size(); ++c) boundary += energy.state().boundary(c).size();
  state.counters["boundary_vertices"] = boundary;
  state.counters["residual_blocks"] = energy.problem().NumResidualBlocks();
}
BENCHMARK(BM_FrameEnergyAllTermsGradientAT)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
